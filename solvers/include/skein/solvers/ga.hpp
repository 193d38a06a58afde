#pragma once
// A real-coded genetic algorithm with Table 4's settings: crossover probability 0.3,
// mutation probability 0.008, population 30.
//
// Per generation: the `elites` best individuals pass unchanged; the rest of the new
// population comes in pairs of children of two parents, each parent the best of
// `tournament_size` individuals drawn at random. With probability
// crossover_probability the pair is an arithmetic crossover (a p1 + (1 - a) p2 and
// (1 - a) p1 + a p2, a uniform in [0, 1]; children of in-box parents stay in the box),
// otherwise copies of the parents. Each gene of each child is then reset uniformly in
// its bounds with probability mutation_probability. With constraints c(z) <= 0,
// "best" (elites, tournaments, the best ever seen) follows the feasibility rule
// (feasibility_rule.hpp).
#include "skein/framework/optimization/options.hpp"
#include "skein/framework/optimization/solver.hpp"
#include "skein/solvers/stopping_rule.hpp"

namespace skein::solvers {

struct GaOptions {
  int population = 30;
  double crossover_probability = 0.3;
  double mutation_probability = 0.008;
  int tournament_size = 2;
  int elites = 1;
  StoppingOptions stopping;

  template <class Visitor>
  void visit(Visitor& v) {
    v("population", population, "individuals per generation (>= 2)");
    v("crossover_probability", crossover_probability,
      "probability a pair of parents is recombined, in [0, 1]");
    v("mutation_probability", mutation_probability,
      "per-gene probability of a uniform reset, in [0, 1]");
    v("tournament_size", tournament_size, "individuals drawn per parent selection (>= 1)");
    v("elites", elites, "best individuals kept unchanged each generation, in [0, population)");
    stopping.visit(v);
  }
  void validate() const;
};

class GaSolver final : public Solver {
 public:
  explicit GaSolver(GaOptions options = {});
  std::string name() const override { return "ga"; }
  SolverCapabilities capabilities() const override;

 protected:
  SolveResult do_solve(const LocalProblem& problem, const WarmStart& warm_start,
                       std::uint64_t seed) override;

 private:
  GaOptions options_;
};

}  // namespace skein::solvers
