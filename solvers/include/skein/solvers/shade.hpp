#pragma once
// Success-history based adaptive differential evolution, SHADE (Tanabe & Fukunaga,
// CEC 2013). It stands in for the paper's HHDE, whose internals are unpublished: SHADE
// is a published, well-tested adaptive DE, not a reconstruction of HHDE.
//
// Defaults follow Tanabe & Fukunaga: 30 individuals, a history of H 30 (CR, F) pairs
// initialised to 0.5, p drawn per individual uniformly in [2/NP, 0.2], an external
// archive of 1.0 NP, midpoint repair, a fresh random population every solve.
//
// Per generation, for each target x_i: a random history slot r gives
// CR_i ~ N(M_CR[r], 0.1) clipped to [0, 1] and F_i ~ Cauchy(M_F[r], 0.1), redrawn while
// <= 0 and truncated to 1; the mutant is current-to-pbest/1,
// v = x_i + F_i (x_pbest - x_i) + F_i (x_r1 - x_r2), with x_pbest one of the best
// round(p_i NP) (at least 2), x_r1 from the population and x_r2 from population plus
// archive, all distinct from x_i and each other; binomial crossover with rate CR_i (one
// component always from v) gives the trial; components outside the box are repaired by
// the bounds policy; the trial replaces x_i if it is no worse. A strictly better trial
// sends its parent to the archive (a random member makes room when full) and logs
// (CR_i, F_i, improvement); after the generation, history slot k (advancing
// cyclically) takes the improvement-weighted mean of the logged CR and weighted Lehmer
// mean of the logged F. Generations are synchronous.
//
// With constraints c(z) <= 0 every comparison follows the feasibility rule
// (feasibility_rule.hpp): the ranking that picks x_pbest, "no worse", and "strictly
// better" for the archive and the success log. An improvement between feasible points
// is measured in cost, any other in total violation removed; a generation whose
// successes mix the two units weights them equally.
#include <string>

#include "skein/framework/optimization/options.hpp"
#include "skein/framework/optimization/solver.hpp"
#include "skein/solvers/stopping_rule.hpp"

namespace skein::solvers {

struct ShadeOptions {
  int population = 30;
  int memory_size = 30;  // H
  double p_best_fraction_max = 0.2;
  double archive_rate = 1.0;
  std::string bounds = "midpoint";
  StoppingOptions stopping;

  template <class Visitor>
  void visit(Visitor& v) {
    v("population", population, "individuals per generation (>= 4)");
    v("memory_size", memory_size, "H, (CR, F) pairs in the success history (>= 1)");
    v("p_best_fraction_max", p_best_fraction_max,
      "upper end of p, the share of the best individuals x_pbest comes from, [2/population, 1]");
    v("archive_rate", archive_rate,
      "archive capacity as a multiple of the population (0: no archive), >= 0");
    v("bounds", bounds, "repair of out-of-box components: clip, reflect, midpoint, resample");
    stopping.visit(v);
  }
  void validate() const;
};

class ShadeSolver final : public Solver {
 public:
  explicit ShadeSolver(ShadeOptions options = {});
  std::string name() const override { return "shade"; }
  SolverCapabilities capabilities() const override;
  const ShadeOptions& options() const { return options_; }

 protected:
  SolveResult do_solve(const LocalProblem& problem, const WarmStart& warm_start,
                       std::uint64_t seed) override;

 private:
  ShadeOptions options_;
};

}  // namespace skein::solvers
