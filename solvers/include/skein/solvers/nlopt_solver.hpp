#pragma once
// NLopt backends: `nlopt:<algorithm>` for the NLopt algorithms that suit a
// box-bounded local problem. Local algorithms start from the warm start's shifted
// previous plan (or the middle of the box on the first step), and ISRES, CRS2 and ESCH
// put it in their first population; DIRECT-L divides the box from its centre whatever
// the start, so it declares no warm start. Derivative-based ones
// (LD_*) get exact gradients from the problem (dual.hpp) and refuse a problem that has
// none. SLSQP, MMA, CCSAQ, COBYLA and ISRES take the problem's inequality constraints
// (SLSQP, COBYLA and ISRES its equalities too); the others refuse a problem that has
// any. This header does not need NLopt: a build without it (SKEIN_WITH_NLOPT=OFF)
// still lists every algorithm and answers "not compiled in".
//
// Log format, shared with the other backends: one entry per objective evaluation, the
// best cost so far; entry 0 is the start point, so `iterations` is evaluations - 1 and
// `iterations_to_best` the evaluation (from 0) that found the final best.
#include <memory>
#include <string>
#include <vector>

#include "skein/framework/optimization/options.hpp"
#include "skein/framework/optimization/solver.hpp"

namespace skein::solvers {

struct NloptOptions {
  double ftol_rel = 1e-10;           // stop when one step changes the cost by less (relative)
  double ftol_abs = 0.0;             // ... or by less than this (absolute; 0: off)
  double xtol_rel = 1e-8;            // stop when one step moves the decision by less (relative)
  long long max_evaluations = 2000;  // objective evaluations per solve (0: unlimited)
  double max_time_s = 0.0;           // wall time per solve (0: unlimited)
  int population = 0;                // ISRES, CRS2, ESCH only (0: NLopt's default)

  template <class Visitor>
  void visit(Visitor& v) {
    v("ftol_rel", ftol_rel, "relative change of the cost below which a solve stops, >= 0");
    v("ftol_abs", ftol_abs, "absolute change of the cost below which a solve stops (0: off), >= 0");
    v("xtol_rel", xtol_rel, "relative change of the decision below which a solve stops, >= 0");
    v("max_evaluations", max_evaluations, "objective evaluations per solve (0: unlimited), >= 0");
    v("max_time_s", max_time_s, "wall time per solve in seconds (0: unlimited), >= 0");
    v("population", population,
      "population of the stochastic global algorithms (0: NLopt's default), >= 0");
  }
  void validate(const std::string& owner) const;
};

// One NLopt algorithm as skein offers it.
struct NloptAlgorithm {
  std::string name;        // after "nlopt:", e.g. "slsqp"
  std::string nlopt_name;  // NLopt's, e.g. "LD_SLSQP"
  std::string summary;
  bool needs_gradient = false;
  bool stochastic = false;
  bool inequality_constraints = false;  // NLopt takes c(z) <= 0 with this algorithm
  bool equality_constraints = false;    // ... and h(z) = 0
  // NLopt evaluates the start point it is given (the warm start's plan): false for
  // DIRECT-L, which never looks at it.
  bool uses_start_point = true;
};

// What the backend for `algorithm` declares; it uses the warm start's plan exactly when
// the algorithm uses its start point.
SolverCapabilities nlopt_capabilities(const NloptAlgorithm& algorithm);

// Every algorithm skein offers, in the order `skein solvers` lists them.
const std::vector<NloptAlgorithm>& nlopt_algorithms();

// Whether this build has NLopt (SKEIN_WITH_NLOPT).
bool nlopt_compiled_in();

// The backend for one algorithm; throws Error when NLopt is not compiled in.
std::unique_ptr<Solver> make_nlopt_solver(const NloptAlgorithm& algorithm, NloptOptions options);

}  // namespace skein::solvers
