#pragma once
// A ground robot as a unicycle: state [x_m, y_m, heading_rad], control
// [speed_mps, turn_rate_rps] in a box (forward only: 0 <= speed <= max_speed_mps,
// |turn rate| <= max_turn_rate_rps). Exact zero-order-hold discretisation, the arc
// driven at constant speed and turn rate during dt:
//
//   theta' = theta + w dt
//   x'     = x + v dt sinc(w dt / 2) cos(theta + w dt / 2)
//   y'     = y + v dt sinc(w dt / 2) sin(theta + w dt / 2)
//
// (sinc(a) = sin(a) / a: the chord of the arc; at w = 0 the straight line).
#include <cmath>

#include <skein/framework/lanes/lane_math.hpp>
#include <skein/framework/mpc/differentiable_dynamics.hpp>

namespace unicycle {

class Unicycle final : public skein::DifferentiableDynamics<Unicycle> {
 public:
  enum StateIndex { x = 0, y = 1, heading = 2 };
  enum ControlIndex { speed = 0, turn_rate = 1 };

  Unicycle(double max_speed_mps, double max_turn_rate_rps);

  int state_dim() const override { return 3; }
  int control_dim() const override { return 2; }
  std::vector<std::string> state_names() const override;
  std::vector<std::string> control_names() const override;
  Eigen::VectorXd control_lower() const override;
  Eigen::VectorXd control_upper() const override;
  Eigen::Vector3d position_m(const Eigen::Ref<const Eigen::VectorXd>& state) const override;

  // One step on any scalar: double for the evolutionary solvers, skein::Dual and
  // skein::Dual2 for the gradient ones (DifferentiableDynamics makes step() and
  // step_dual() of it), so the derivatives are those of this very code.
  // skein::lanes::sin_cos and sin are SLEEF's on double (lane_math.hpp), so that this
  // step and roll_out_lanes below give the same bits; on dual numbers, Eigen's.
  template <class State, class Control, class Next>
  void advance(const State& s, const Control& u, double dt_s, Next& next) const {
    using T = typename State::Scalar;  // never `auto`: AutoDiff yields expression types
    const T half_turn = 0.5 * dt_s * u[turn_rate];
    const T chord = dt_s * u[speed] * sinc(half_turn);
    const T middle_heading = s[heading] + half_turn;
    T sine, cosine;
    skein::lanes::sin_cos(middle_heading, sine, cosine);
    next[x] = s[x] + chord * cosine;
    next[y] = s[y] + chord * sine;
    next[heading] = s[heading] + 2.0 * half_turn;
  }
  // advance() for a block of candidates in SIMD lanes (unicycle_lanes.cpp).
  bool roll_out_lanes(const Eigen::Ref<const Eigen::VectorXd>& start, double dt_s,
                      const skein::LaneBlock& block) const override;

 private:
  // sin(a) / a, and its Taylor series near 0, where the quotient loses its digits
  // (and its derivatives divide by zero); the branch is on the value only.
  template <class T>
  static T sinc(const T& a) {
    if (std::abs(skein::value_of(a)) < 1e-4) return T(1.0 - a * a / 6.0);
    return T(skein::lanes::sin(a) / a);
  }

  double max_speed_mps_;
  double max_turn_rate_rps_;
};

}  // namespace unicycle
