#pragma once
// pagmo2's single-objective algorithms as backends: `pagmo:<algorithm>`, to compare
// skein's own against. Each runs one generation per call of pagmo's evolve() (with its
// `memory` on where it has one, so the adapted parameters carry over), so that skein's
// stopping rule (stopping_rule.hpp), its log and its evaluation budget apply as to the
// built-in backends. The warm start's shifted previous plan takes the place of the
// first random member. gaco and ihs take the problem's constraints through pagmo's own
// handling (its constraint tolerance set to the problem's); the others refuse a problem
// that has any. This header does not need pagmo: a build without it
// (SKEIN_WITH_PAGMO=OFF) still lists every algorithm and answers "not compiled in".
#include <memory>
#include <string>
#include <vector>

#include "skein/framework/optimization/options.hpp"
#include "skein/framework/optimization/solver.hpp"
#include "skein/solvers/stopping_rule.hpp"

namespace skein::solvers {

struct PagmoOptions {
  int population = 30;
  StoppingOptions stopping;

  template <class Visitor>
  void visit(Visitor& v) {
    v("population", population, "individuals (paper: 30)");
    stopping.visit(v);
  }
  // The population each algorithm needs at least is checked when the backend is made.
  void validate(const std::string& owner) const;
};

// One pagmo algorithm as skein offers it.
struct PagmoAlgorithm {
  std::string name;  // after "pagmo:", e.g. "cmaes"
  std::string summary;
  int least_population = 2;  // what pagmo's algorithm needs
  bool constraints = false;  // pagmo handles inequality and equality constraints
  // Evaluations a skein generation costs, in populations: 2 for bee_colony (employed and
  // onlooker bees), 1 for the others (ihs makes `population` harmonies a generation).
  int populations_per_generation = 1;
};

SolverCapabilities pagmo_capabilities(const PagmoAlgorithm& algorithm);

// Every algorithm skein offers, in the order `skein solvers` lists them.
const std::vector<PagmoAlgorithm>& pagmo_algorithms();

// Whether this build has pagmo (SKEIN_WITH_PAGMO).
bool pagmo_compiled_in();

// The backend for one algorithm; throws InputError when pagmo is not compiled in.
std::unique_ptr<Solver> make_pagmo_solver(const PagmoAlgorithm& algorithm, PagmoOptions options);

}  // namespace skein::solvers
