#pragma once
// Global-best particle swarm optimisation in the constriction form (Clerc & Kennedy
// 2002), with velocity clamping. Table 4's "weight 1, learning factor 0.49445" is read
// as the constriction coefficients w = 0.7298, c1 = c2 = 1.49445 (a reading, SPEC
// section 4). Swarm 30, velocities start at zero.
//
// Per generation, for each particle: v = w v + c1 r1 (pbest - x) + c2 r2 (gbest - x)
// with r1, r2 uniform per component; |v_d| is clamped to max_velocity_fraction of the
// box's width in d; x = x + v; components leaving the box are repaired by the bounds
// policy and their velocity is zeroed (so a particle does not keep pushing at a wall).
// gbest is updated after the whole swarm has moved (synchronous). With constraints
// c(z) <= 0, pbest and gbest are the best under the feasibility rule
// (feasibility_rule.hpp).
#include <string>

#include "skein/framework/optimization/options.hpp"
#include "skein/framework/optimization/solver.hpp"
#include "skein/solvers/stopping_rule.hpp"

namespace skein::solvers {

struct PsoOptions {
  int population = 30;
  double inertia = 0.7298;     // w (constriction coefficient chi)
  double cognitive = 1.49445;  // c1
  double social = 1.49445;     // c2
  double max_velocity_fraction = 0.2;
  std::string bounds = "clip";
  StoppingOptions stopping;

  template <class Visitor>
  void visit(Visitor& v) {
    v("population", population, "particles in the swarm (>= 2)");
    v("inertia", inertia, "w, weight of the previous velocity, in [0, 1]");
    v("cognitive", cognitive, "c1, pull toward the particle's own best, >= 0");
    v("social", social, "c2, pull toward the swarm's best, >= 0");
    v("max_velocity_fraction", max_velocity_fraction,
      "velocity clamp per component, as a fraction of the box width, in (0, 1]");
    v("bounds", bounds, "repair of out-of-box positions: clip, reflect, midpoint, resample");
    stopping.visit(v);
  }
  void validate() const;
};

class PsoSolver final : public Solver {
 public:
  explicit PsoSolver(PsoOptions options = {});
  std::string name() const override { return "pso"; }
  SolverCapabilities capabilities() const override;

 protected:
  SolveResult do_solve(const LocalProblem& problem, const WarmStart& warm_start,
                       std::uint64_t seed) override;

 private:
  PsoOptions options_;
};

}  // namespace skein::solvers
