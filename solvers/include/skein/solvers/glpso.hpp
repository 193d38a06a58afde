#pragma once
// Genetic-learning particle swarm optimisation, GL-PSO (Gong et al. 2016, IEEE Trans.
// Cybernetics, "Genetic Learning Particle Swarm Optimization"), with the paper's
// settings as defaults: 30 particles, inertia w 0.7298, acceleration c 1.49618,
// mutation probability pm 0.01, stagnation limit sg 7, tournaments over 20% of the
// swarm, velocities clamped to 20% of each dimension's range, a fresh random swarm
// every solve (positions uniform in the box, velocities zero).
//
// Each particle i learns from one exemplar e_i instead of the usual pbest/gbest pair.
// Per generation, for each particle, a candidate exemplar o_i is bred dimension by
// dimension: crossover with a random particle k (o_d = r pbest_i,d + (1 - r) gbest_d if
// pbest_i is better than pbest_k, else o_d = pbest_k,d), then mutation (with
// probability pm, o_d uniform in the box). o_i replaces e_i if it is better; an e_i
// that has not improved for more than sg generations is replaced by the best of a
// random tournament among the pbests. The particle then moves: v = w v + c r (e_i - x),
// |v_d| clamped, x += v, components outside the box repaired by the bounds policy with
// their velocity zeroed. Breeding o_i and moving x_i cost one evaluation each, so a
// generation spends two evaluations per particle. With constraints c(z) <= 0, every
// "better" (breeding, exemplars, tournaments, pbest, gbest) follows the feasibility
// rule (feasibility_rule.hpp).
#include <string>

#include "skein/framework/optimization/options.hpp"
#include "skein/framework/optimization/solver.hpp"
#include "skein/solvers/stopping_rule.hpp"

namespace skein::solvers {

struct GlpsoOptions {
  int population = 30;
  double inertia = 0.7298;             // w
  double acceleration = 1.49618;       // c
  double mutation_probability = 0.01;  // pm
  int stagnation_generations = 7;      // sg
  double tournament_fraction = 0.2;
  double max_velocity_fraction = 0.2;
  std::string bounds = "clip";
  StoppingOptions stopping;

  template <class Visitor>
  void visit(Visitor& v) {
    v("population", population, "particles in the swarm (>= 2)");
    v("inertia", inertia, "w, weight of the previous velocity, [0, 1]");
    v("acceleration", acceleration, "c, pull towards the exemplar, > 0");
    v("mutation_probability", mutation_probability,
      "pm, probability an exemplar component is redrawn uniformly in the box, [0, 1]");
    v("stagnation_generations", stagnation_generations,
      "sg, generations an exemplar may fail to improve before tournament reselection (>= 0)");
    v("tournament_fraction", tournament_fraction,
      "share of the swarm drawn into a reselection tournament (at least 2), (0, 1]");
    v("max_velocity_fraction", max_velocity_fraction,
      "velocity clamp as a share of each dimension's range, (0, 1]");
    v("bounds", bounds, "repair of out-of-box components: clip, reflect, midpoint, resample");
    stopping.visit(v);
  }
  void validate() const;
};

class GlpsoSolver final : public Solver {
 public:
  explicit GlpsoSolver(GlpsoOptions options = {});
  std::string name() const override { return "glpso"; }
  SolverCapabilities capabilities() const override;
  const GlpsoOptions& options() const { return options_; }

 protected:
  SolveResult do_solve(const LocalProblem& problem, const WarmStart& warm_start,
                       std::uint64_t seed) override;

 private:
  GlpsoOptions options_;
};

}  // namespace skein::solvers
