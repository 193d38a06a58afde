// The pagmo algorithms skein offers, and what each declares: known without pagmo, so
// that a build without it lists them all.
#include "skein/solvers/initial_population.hpp"
#include "skein/solvers/pagmo_solver.hpp"

namespace skein::solvers {

void PagmoOptions::validate(const std::string& owner) const {
  check_population(owner, population, 1);
  stopping.validate(owner);
}

SolverCapabilities pagmo_capabilities(const PagmoAlgorithm& algorithm) {
  SolverCapabilities capabilities;
  capabilities.stochastic = true;
  capabilities.uses_previous_best = true;
  capabilities.handles_constraints = algorithm.constraints;
  // Equalities stay refused: pagmo's handling of them left HS071 infeasible within the
  // default budget (tests/solvers/constrained_test.cpp).
  capabilities.handles_equality_constraints = false;
  return capabilities;
}

const std::vector<PagmoAlgorithm>& pagmo_algorithms() {
  static const std::vector<PagmoAlgorithm> algorithms = {
      {"cmaes", "pagmo's CMA-ES, covariance matrix adaptation evolution strategy", 5},
      {"xnes", "pagmo's exponential natural evolution strategies", 4},
      {"sade", "pagmo's self-adaptive DE, jDE adaptation of F and CR", 7},
      {"sade-ide", "pagmo's self-adaptive DE, iDE adaptation of F and CR", 7},
      {"de1220", "pagmo's DE 1220: self-adaptive F, CR and mutation variant", 7},
      {"pso_gen", "pagmo's generational particle swarm", 2},
      {"sga", "pagmo's simple genetic algorithm (exponential crossover, polynomial mutation)", 2},
      {"gaco", "pagmo's extended ant colony; takes constraints (pagmo's own handling)", 2, true},
      {"bee_colony", "pagmo's artificial bee colony; two evaluations a bee a generation", 2, false,
       2},
      {"ihs", "pagmo's improved harmony search; takes constraints (pagmo's own handling)", 1, true},
  };
  return algorithms;
}

}  // namespace skein::solvers
