#pragma once
// Classic differential evolution, DE/rand/1/bin (Storn & Price 1997), with the paper's
// Table 4 settings as defaults: F 0.6, CR 0.6, 30 individuals, at most 300 generations,
// a fresh random population every solve.
//
// `pre-dmpc-de`, the paper's method, is the same algorithm warm-started (eq. 3-11): its
// initial population holds the previous step's best sequence shifted by one step
// (g_best * A), in place of one random individual, so the population stays at 30
// (a reading, SPEC section 4).
//
// Per generation, for each target x_i: three distinct others r1, r2, r3 give the
// mutant v = x_r1 + F (x_r2 - x_r3); binomial crossover with rate CR (one component
// always from v) gives the trial; components outside the box are repaired by the
// bounds policy; the trial replaces x_i if it is no worse. Generations are synchronous.
// With constraints c(z) <= 0, "no worse" and "best" follow the feasibility rule
// (feasibility_rule.hpp); equality constraints are refused.
#include <string>

#include "skein/framework/optimization/options.hpp"
#include "skein/framework/optimization/solver.hpp"
#include "skein/solvers/stopping_rule.hpp"

namespace skein::solvers {

struct DeOptions {
  int population = 30;
  double differential_weight = 0.6;  // F
  double crossover_rate = 0.6;       // CR
  std::string bounds = "midpoint";
  StoppingOptions stopping;

  template <class Visitor>
  void visit(Visitor& v) {
    v("population", population, "individuals per generation (>= 4)");
    v("differential_weight", differential_weight, "F, scale of the difference vector, in (0, 2]");
    v("crossover_rate", crossover_rate,
      "CR, probability a component comes from the mutant, [0, 1]");
    v("bounds", bounds, "repair of out-of-box components: clip, reflect, midpoint, resample");
    stopping.visit(v);
  }
  void validate(const std::string& owner = "solver 'de'") const;
};

class DeSolver final : public Solver {
 public:
  enum class Start { fresh, warm };  // de | pre-dmpc-de
  explicit DeSolver(DeOptions options = {}, Start start = Start::fresh);
  std::string name() const override { return start_ == Start::warm ? "pre-dmpc-de" : "de"; }
  SolverCapabilities capabilities() const override;
  const DeOptions& options() const { return options_; }

 protected:
  SolveResult do_solve(const LocalProblem& problem, const WarmStart& warm_start,
                       std::uint64_t seed) override;

 private:
  DeOptions options_;
  Start start_;
};

}  // namespace skein::solvers
