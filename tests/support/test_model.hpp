#pragma once
// A model for the framework's own tests, so that they need no plugin: a planar double
// integrator, state [x_m, y_m, vx_mps, vy_mps], control [ax_mps2, ay_mps2] in a box.
// Exact zero-order-hold discretisation:
//   p' = p + v dt + a dt^2 / 2,   v' = v + a dt,
// then the speed |v'| is capped at max_speed_mps (direction kept). It stops (each axis
// brakes toward zero velocity), says when it is at rest and bounds its travel, which
// the safety scheme and neighbour culling rest on.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "skein/framework/mpc/differentiable_dynamics.hpp"
#include "skein/framework/error.hpp"

namespace skein::testing {

class PlanarDoubleIntegrator final : public DifferentiableDynamics<PlanarDoubleIntegrator> {
 public:
  PlanarDoubleIntegrator(double max_acceleration_mps2, double max_speed_mps)
      : max_acceleration_mps2_(max_acceleration_mps2), max_speed_mps_(max_speed_mps) {
    SKEIN_ASSERT(max_acceleration_mps2 > 0.0 && max_speed_mps > 0.0,
                 "double integrator limits must be positive");
  }

  int state_dim() const override { return 4; }
  int control_dim() const override { return 2; }
  std::vector<std::string> state_names() const override { return {"x_m", "y_m", "vx_mps", "vy_mps"}; }
  std::vector<std::string> control_names() const override { return {"ax_mps2", "ay_mps2"}; }
  Eigen::VectorXd control_lower() const override {
    return Eigen::VectorXd::Constant(2, -max_acceleration_mps2_);
  }
  Eigen::VectorXd control_upper() const override {
    return Eigen::VectorXd::Constant(2, max_acceleration_mps2_);
  }
  Eigen::Vector3d position_m(const Eigen::Ref<const Eigen::VectorXd>& state) const override {
    return {state[0], state[1], 0.0};
  }
  std::optional<Eigen::VectorXd> stopping_control(const Eigen::Ref<const Eigen::VectorXd>& state,
                                                  double dt_s) const override {
    return Eigen::VectorXd((-state.tail<2>() / dt_s)
                               .cwiseMax(-max_acceleration_mps2_)
                               .cwiseMin(max_acceleration_mps2_));
  }
  // To 1e-12 m/s: the last braking step leaves a rounding residue.
  bool at_rest(const Eigen::Ref<const Eigen::VectorXd>& state) const override {
    return state.tail<2>().cwiseAbs().maxCoeff() <= 1e-12;
  }
  // |v| dt + |a| dt^2 / 2 a step, with |v| at most max_speed_mps after the first step
  // (the cap) and |a| at most the box's diagonal.
  std::optional<double> travel_bound_m(const Eigen::Ref<const Eigen::VectorXd>& state, int steps,
                                       double dt_s) const override {
    if (steps <= 0) return 0.0;
    const double first_mps = state.tail<2>().norm();
    const double accel_mps2 = std::sqrt(2.0) * max_acceleration_mps2_;
    return dt_s * (first_mps + (steps - 1) * max_speed_mps_) +
           steps * 0.5 * accel_mps2 * dt_s * dt_s;
  }

  template <class State, class Control, class Next>
  void advance(const State& state, const Control& control, double dt_s, Next& next) const {
    next.template head<2>() =
        state.template head<2>() + state.template tail<2>() * dt_s + 0.5 * control * dt_s * dt_s;
    next.template tail<2>() = state.template tail<2>() + control * dt_s;
    using T = typename State::Scalar;  // never `auto`: AutoDiff yields expression types
    const T speed = norm_of(next.template tail<2>());
    if (value_of(speed) > max_speed_mps_) next.template tail<2>() *= max_speed_mps_ / speed;
  }

 private:
  double max_acceleration_mps2_;
  double max_speed_mps_;
};

}  // namespace skein::testing
