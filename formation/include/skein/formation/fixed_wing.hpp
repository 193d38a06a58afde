#pragma once
// The fixed-wing kinematic model of the paper (eq. 2-1, 2-2; SPEC section 1).
//
// State  [x_m, y_m, h_m, speed_mps, heading_rad, flight_path_rad]: east, north, altitude
//        (up), speed V, heading chi (0 = east, counter-clockwise), flight-path angle gamma
//        (> 0 climbs).
// Control [accel_mps2, heading_rate_radps, flight_path_rate_radps]: a, chi_dot, gamma_dot.
//
// One step of dt: positions advance with the current speed and angles, then speed and
// angles advance with the control:
//   x' = x + V cos(gamma) cos(chi) dt     V'     = clamp(V + a dt, V_min, V_max)
//   y' = y + V cos(gamma) sin(chi) dt     chi'   = wrap(chi + chi_dot dt)
//   h' = h + V sin(gamma) dt              gamma' = clamp(gamma + gamma_dot dt, +-gamma_max)
// (reading: altitude up, so gamma > 0 climbs; the paper's minus sign is a down axis.)
#include <cmath>
#include <numbers>

#include "skein/framework/lanes/lane_math.hpp"
#include "skein/framework/mpc/differentiable_dynamics.hpp"

namespace skein::formation {

// Per-vehicle limits; defaults are Table 1's evident intent (SPEC section 1, a reading).
struct VehicleLimits {
  double min_speed_mps = 0.0;                                       // V_min (a stall speed if set)
  double max_speed_mps = 80.0;                                      // V_max_i
  double max_acceleration_mps2 = 5.0;                               // |a|
  double max_heading_rate_radps = 36.0 * std::numbers::pi / 180.0;  // |chi_dot|
  double max_flight_path_rate_radps = 15.0 * std::numbers::pi / 180.0;  // |gamma_dot|
  double max_flight_path_angle_rad = 45.0 * std::numbers::pi / 180.0;   // |gamma|

  // Throws InputError naming the limit unless all are positive and V_min < V_max.
  void validate() const;
};

// Wraps an angle to [-pi, pi). On dual numbers the shift by whole turns is found from
// the value and the derivative passes through unchanged.
double wrap_angle(double angle_rad);
inline Dual wrap_angle(const Dual& angle_rad) {
  return angle_rad - (angle_rad.value() - wrap_angle(angle_rad.value()));
}
inline Dual2 wrap_angle(const Dual2& angle_rad) {
  const double plain = value_of(angle_rad);
  return angle_rad - (plain - wrap_angle(plain));
}

class FixedWing final : public DifferentiableDynamics<FixedWing> {
 public:
  enum State { x, y, h, speed, heading, flight_path };
  enum Control { accel, heading_rate, flight_path_rate };

  explicit FixedWing(VehicleLimits limits);

  int state_dim() const override { return 6; }
  int control_dim() const override { return 3; }
  std::vector<std::string> state_names() const override;
  std::vector<std::string> control_names() const override;
  Eigen::VectorXd control_lower() const override;
  Eigen::VectorXd control_upper() const override;
  Eigen::Vector3d position_m(const Eigen::Ref<const Eigen::VectorXd>& state) const override;
  // The tail (Dynamics::holding_control). Without a stall speed (min_speed_mps = 0,
  // Table 1) it is the stop: full deceleration to rest, wings level (no turn, the
  // flight-path angle brought to 0 at its rate limit). With one the vehicle cannot stop,
  // and the tail is a loiter instead: the speed held, the flight path levelled at its rate
  // limit, and a left turn at the full heading rate; once level it flies a circle of
  // radius about V / chi_dot_max for ever (a regular polygon of chords V dt, one a tick).
  std::optional<Eigen::VectorXd> holding_control(const Eigen::Ref<const Eigen::VectorXd>& state,
                                                 double dt_s) const override;
  std::optional<HoldingPattern> holding_pattern(const Eigen::Ref<const Eigen::VectorXd>& state,
                                                double dt_s) const override;
  // In the loiter, in closed form: the circle's position, the heading turned on.
  Eigen::VectorXd holding_state(const Eigen::Ref<const Eigen::VectorXd>& state, long ticks,
                                double dt_s) const override;
  bool loiters() const { return limits_.min_speed_mps > 0.0; }

  // Each step moves the position by V dt along the flight path, with the speed of the
  // step's start: V(k) first, then at most V_max (the clamp), whatever the controls.
  std::optional<double> travel_bound_m(const Eigen::Ref<const Eigen::VectorXd>& state, int steps,
                                       double dt_s) const override;
  // The velocity V (cos gamma cos chi, cos gamma sin chi, sin gamma) changes a second by
  // at most |a| in length and V_max |(chi_dot cos gamma, gamma_dot)| in direction; the
  // clamps on V and gamma only shorten a change. A step moves the position along a
  // straight segment (the speed and angles of its start), so the path lies on chords.
  std::optional<ReachBound> reach_bound() const override;
  const VehicleLimits& limits() const { return limits_; }
  // advance() in SIMD lanes (formation_lanes.cpp), the same bits in every lane.
  bool roll_out_lanes(const Eigen::Ref<const Eigen::VectorXd>& start, double dt_s,
                      const LaneBlock& block) const override;

  // One step on any scalar (DifferentiableDynamics makes step() and step_dual() of it).
  template <class State, class Control, class Next>
  void advance(const State& s, const Control& u, double dt_s, Next& next) const {
    using T = typename State::Scalar;  // never `auto`: AutoDiff yields expression types
    // lanes::sin_cos: on double the bits roll_out_lanes gives in every lane.
    T sin_heading, cos_heading, sin_flight_path, cos_flight_path;
    lanes::sin_cos(T(s[heading]), sin_heading, cos_heading);
    lanes::sin_cos(T(s[flight_path]), sin_flight_path, cos_flight_path);
    const T v = s[speed];
    const T horizontal = v * cos_flight_path;
    next[x] = s[x] + horizontal * cos_heading * dt_s;
    next[y] = s[y] + horizontal * sin_heading * dt_s;
    next[h] = s[h] + v * sin_flight_path * dt_s;
    next[speed] = clamp_to(v + u[accel] * dt_s, limits_.min_speed_mps, limits_.max_speed_mps);
    next[heading] = wrap_angle(s[heading] + u[heading_rate] * dt_s);
    next[flight_path] =
        clamp_to(s[flight_path] + u[flight_path_rate] * dt_s, -limits_.max_flight_path_angle_rad,
                 limits_.max_flight_path_angle_rad);
  }

 private:
  VehicleLimits limits_;
};

}  // namespace skein::formation
