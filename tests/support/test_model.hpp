#pragma once
// The model the framework's own tests fly, so that they need no plugin: the core's
// planar double integrator (state [x_m, y_m, vx_mps, vy_mps], control [ax_mps2,
// ay_mps2] in a box, speed capped), which stops, says when it is at rest and bounds its
// travel, as the safety scheme and neighbour culling need.
#include "skein/framework/mpc/models/planar_double_integrator.hpp"
#include "skein/framework/mpc/prediction.hpp"

namespace skein::testing {

using PlanarDoubleIntegrator = skein::PlanarDoubleIntegrator;

// The plan of a test controller that holds one acceleration: `steps` + 1 steps of dt_s
// from `state` at `time_s` (a broadcast one held step longer than its horizon).
inline Prediction held_acceleration_plan(const Dynamics& dynamics, const Eigen::VectorXd& state,
                                         const Eigen::Vector2d& control, double time_s, int steps,
                                         double dt_s) {
  Prediction p;
  p.start_time_s = time_s;
  p.dt_s = dt_s;
  p.states.resize(4, steps + 2);
  p.states.col(0) = state;
  Eigen::VectorXd next(4);
  for (int q = 1; q < steps + 2; ++q) {
    dynamics.step(p.states.col(q - 1), control, dt_s, next);
    p.states.col(q) = next;
  }
  p.controls = ControlSequence(Eigen::MatrixXd(control.replicate(1, steps + 1)));
  return p;
}

}  // namespace skein::testing
