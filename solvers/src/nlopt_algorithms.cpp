#include "skein/solvers/nlopt_solver.hpp"

#include <cmath>

#include "skein/solvers/initial_population.hpp"

namespace skein::solvers {

void NloptOptions::validate(const std::string& owner) const {
  const auto non_negative = [&](double value, const char* name) {
    if (!(value >= 0.0 && std::isfinite(value))) {
      reject_option(owner, name, "finite and >= 0", format_option_value(value));
    }
  };
  non_negative(ftol_rel, "ftol_rel");
  non_negative(ftol_abs, "ftol_abs");
  non_negative(xtol_rel, "xtol_rel");
  non_negative(max_time_s, "max_time_s");
  if (max_evaluations < 0) {
    reject_option(owner, "max_evaluations", ">= 0", std::to_string(max_evaluations));
  }
  check_population(owner, population, 1, true);
  if (max_evaluations == 0 && max_time_s == 0.0 && ftol_rel == 0.0 && ftol_abs == 0.0 &&
      xtol_rel == 0.0) {
    reject_option(owner, "max_evaluations", "> 0 when no other stopping rule is set", "0");
  }
}

// LN_NEWUOA_BOUND is left out: on paper-sim2 it took 1.3 s per local solve and never
// formed the formation. LN_PRAXIS ignores the box.
SolverCapabilities nlopt_capabilities(const NloptAlgorithm& algorithm) {
  SolverCapabilities c;
  c.needs_gradient = algorithm.needs_gradient;
  c.stochastic = algorithm.stochastic;
  c.handles_constraints = algorithm.inequality_constraints;
  c.handles_equality_constraints = algorithm.equality_constraints;
  c.uses_previous_best = algorithm.uses_start_point;
  return c;
}

// Which algorithms take which constraints: NLopt's algorithm reference.
const std::vector<NloptAlgorithm>& nlopt_algorithms() {
  static const std::vector<NloptAlgorithm> algorithms = {
      {"slsqp", "LD_SLSQP", "NLopt SLSQP: sequential quadratic programming, exact gradients", true,
       false, true, true},
      {"lbfgs", "LD_LBFGS", "NLopt L-BFGS: limited-memory quasi-Newton, exact gradients", true,
       false},
      {"mma", "LD_MMA", "NLopt MMA: method of moving asymptotes, exact gradients", true, false,
       true, false},
      {"ccsaq", "LD_CCSAQ", "NLopt CCSA with quadratic approximations, exact gradients", true,
       false, true, false},
      {"tnewton", "LD_TNEWTON_PRECOND_RESTART",
       "NLopt preconditioned truncated Newton with restarts, exact gradients", true, false},
      {"var2", "LD_VAR2", "NLopt shifted limited-memory variable metric (rank 2), exact gradients",
       true, false},
      {"cobyla", "LN_COBYLA", "NLopt COBYLA: linear approximations, derivative-free", false, false,
       true, true},
      {"bobyqa", "LN_BOBYQA", "NLopt BOBYQA: quadratic models, derivative-free", false, false},
      {"sbplx", "LN_SBPLX", "NLopt Subplex: Nelder-Mead on subspaces, derivative-free", false,
       false},
      {"neldermead", "LN_NELDERMEAD", "NLopt Nelder-Mead simplex, derivative-free", false, false},
      {"isres", "GN_ISRES", "NLopt ISRES: improved stochastic ranking evolution strategy (global)",
       false, true, true, true},
      {"crs2", "GN_CRS2_LM", "NLopt CRS2 with local mutation: controlled random search (global)",
       false, true},
      {"esch", "GN_ESCH", "NLopt ESCH: evolutionary algorithm (global)", false, true},
      // DIRECT-L samples the box from its centre and never evaluates the start point.
      {"direct", "GN_DIRECT_L", "NLopt DIRECT-L: deterministic division of the box (global)", false,
       false, false, false, false},
  };
  return algorithms;
}

}  // namespace skein::solvers
