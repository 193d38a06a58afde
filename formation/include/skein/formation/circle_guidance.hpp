#pragma once
// Circle assembly guidance, CTFAP (SPEC section 2; paper Section II.B-C): a carrot
// chased along an orbit, with the carrot's lead angle lambda chosen adaptively.
//
// Each guidance step, for a vehicle at p with heading chi and speed V:
//   theta = polar angle of p about the orbit's centre O
//   s     = the orbit point at theta + lambda (theta - lambda clockwise)
//   psi   = wrap(bearing p -> s - chi)
//   chi_dot = clamp(psi / dt, +-chi_dot_max)
// with speed and altitude held by proportional laws within the vehicle's limits.
//
// Adaptive lambda: the midpoint of [2 asin(V dt / 2R), 2 asin(sqrt(1 - (1 - a)^2))],
// a the tracking tolerance (0.01 in the paper). The lower bound is the angle the vehicle
// covers in one guidance step; the upper the lead at which a carrot on the circle is
// still within a of it. (reading) When the interval is empty the lower bound is used.
// The fixed-lambda baseline (carrot chasing) uses one lambda throughout.
#include <optional>
#include <string>

#include <Eigen/Core>

#include "skein/formation/fixed_wing.hpp"

namespace skein::formation {

struct Orbit {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double radius_m = 100.0;
  double altitude_m = 100.0;
  bool counter_clockwise = true;
};

// |distance(p, O) - R| / R, horizontally (Fig. 7).
double tracking_error(const Eigen::Vector3d& position_m, const Orbit& orbit);

// Watches a vehicle's tracking error cross a tolerance, for the events guidance reports:
// "orbit_reached" when it falls below, "orbit_left" when it rises to it again.
class OrbitWatch {
 public:
  // The crossing since the last call, if there was one.
  std::optional<std::string> update(const Eigen::Vector3d& position_m, const Orbit& orbit,
                                    double tolerance);
  // Whether the vehicle was last seen on the orbit: all it keeps, so all a controller
  // moving to another process carries of it.
  bool on_orbit() const { return on_orbit_; }
  void set_on_orbit(bool on_orbit) { on_orbit_ = on_orbit; }

 private:
  bool on_orbit_ = false;
};

struct LambdaInterval {
  double lower_rad = 0.0;  // 2 asin(V dt / 2R): one guidance step's arc
  double upper_rad = 0.0;  // 2 asin(sqrt(1 - (1 - a)^2)): the tolerance's reach
  bool empty() const { return lower_rad > upper_rad; }
  // The adaptive choice: the midpoint, or the lower bound when the interval is empty.
  double choice_rad() const { return empty() ? lower_rad : 0.5 * (lower_rad + upper_rad); }
};
// Throws InputError unless speed >= 0, dt > 0, radius > 0 and 0 < tolerance < 1. A step
// longer than the diameter gives lower = pi.
LambdaInterval lambda_interval(double speed_mps, double dt_s, double radius_m, double tolerance);

struct CircleGuidanceSettings {
  Orbit orbit;
  double period_s = 0.1;                   // guidance period (SPEC: 0.1 s, a reading)
  double tolerance = 0.01;                 // a of the adaptive law
  std::optional<double> fixed_lambda_rad;  // set: the fixed-lambda baseline
  double expected_speed_mps = 60.0;        // speed held on the orbit
  double altitude_lookahead_s = 5.0;       // climb aims at the orbit altitude this far ahead
  // Aim from the position one guidance step ahead instead of the current one: the
  // commanded heading applies only after the model's next position step. Off: the
  // paper's law.
  bool aim_ahead = false;
};

class CircleGuidance {
 public:
  // Throws InputError for settings out of range.
  explicit CircleGuidance(CircleGuidanceSettings settings);

  // The control [a, chi_dot, gamma_dot] for a state under the vehicle's limits.
  Eigen::Vector3d command(const Eigen::Ref<const Eigen::VectorXd>& state,
                          const VehicleLimits& limits) const;
  // The same, holding `speed_target_mps` instead of the expected speed (a mission spacing
  // vehicles along the orbit).
  Eigen::Vector3d command(const Eigen::Ref<const Eigen::VectorXd>& state,
                          const VehicleLimits& limits, double speed_target_mps) const;
  // The lambda the command uses at this speed.
  double lambda_rad(double speed_mps) const;

  const CircleGuidanceSettings& settings() const { return settings_; }

 private:
  CircleGuidanceSettings settings_;
};

}  // namespace skein::formation
