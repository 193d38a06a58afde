#pragma once
// A planar double integrator: state [x_m, y_m, vx_mps, vy_mps], control
// [ax_mps2, ay_mps2] in a box. Exact zero-order-hold discretisation:
//   p' = p + v dt + a dt^2 / 2,   v' = v + a dt,
// then the speed |v'| is capped at max_speed_mps (direction kept). The first model of
// the core's model library: the rendezvous plugin flies it, and the framework's own
// tests run the loop on it without any plugin.
#include <cmath>

#include "skein/framework/mpc/differentiable_dynamics.hpp"

namespace skein {

class PlanarDoubleIntegrator final : public DifferentiableDynamics<PlanarDoubleIntegrator> {
 public:
  PlanarDoubleIntegrator(double max_acceleration_mps2, double max_speed_mps);

  int state_dim() const override { return 4; }
  int control_dim() const override { return 2; }
  std::vector<std::string> state_names() const override;
  std::vector<std::string> control_names() const override;
  Eigen::VectorXd control_lower() const override;
  Eigen::VectorXd control_upper() const override;
  Eigen::Vector3d position_m(const Eigen::Ref<const Eigen::VectorXd>& state) const override;
  // The tail is the stop: each axis decelerates at up to max_acceleration_mps2 toward
  // zero velocity, and the vehicle rests where it stops: at rest to 1e-12 m/s, since the
  // last braking step leaves a rounding residue, which moves it by less than 1e-12 m.
  std::optional<Eigen::VectorXd> holding_control(const Eigen::Ref<const Eigen::VectorXd>& state,
                                                 double dt_s) const override;
  std::optional<HoldingPattern> holding_pattern(const Eigen::Ref<const Eigen::VectorXd>& state,
                                                double dt_s) const override;

  // |v| dt + |a| dt^2 / 2 a step, with |v| at most max_speed_mps after the first step
  // (the cap) and |a| at most the box's diagonal.
  std::optional<double> travel_bound_m(const Eigen::Ref<const Eigen::VectorXd>& state, int steps,
                                       double dt_s) const override;
  // The velocity changes by at most the box's diagonal a second; the speed cap only
  // shortens a change (it projects onto a ball that holds the old velocity). Between
  // ticks it flies a parabola, up to that diagonal times dt^2 / 8 off the chord.
  std::optional<ReachBound> reach_bound() const override {
    return ReachBound{max_speed_mps_, std::sqrt(2.0) * max_acceleration_mps2_};
  }
  // advance() in SIMD lanes (model_lanes.cpp), the same bits in every lane.
  bool roll_out_lanes(const Eigen::Ref<const Eigen::VectorXd>& start, double dt_s,
                      const LaneBlock& block) const override;
  double max_acceleration_mps2() const { return max_acceleration_mps2_; }
  double max_speed_mps() const { return max_speed_mps_; }

  // One step on any scalar (DifferentiableDynamics makes step() and step_dual() of it).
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

}  // namespace skein
