#include "skein/formation/circle_guidance.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "skein/formation/flight_holds.hpp"
#include "skein/framework/error.hpp"

namespace skein::formation {

double tracking_error(const Eigen::Vector3d& position_m, const Orbit& orbit) {
  return std::abs((position_m.head<2>() - orbit.centre_m).norm() - orbit.radius_m) / orbit.radius_m;
}

std::optional<std::string> OrbitWatch::update(const Eigen::Vector3d& position_m, const Orbit& orbit,
                                              double tolerance) {
  const bool on_orbit = tracking_error(position_m, orbit) < tolerance;
  if (on_orbit == on_orbit_) return std::nullopt;
  on_orbit_ = on_orbit;
  return on_orbit ? "orbit_reached" : "orbit_left";
}

LambdaInterval lambda_interval(double speed_mps, double dt_s, double radius_m, double tolerance) {
  if (!(speed_mps >= 0.0) || !(dt_s > 0.0) || !(radius_m > 0.0) || !(tolerance > 0.0) ||
      !(tolerance < 1.0)) {
    throw InputError(
        "lambda interval needs speed >= 0, dt > 0, radius > 0 and a tolerance in "
        "(0, 1); got speed " +
        number_text(speed_mps) + ", dt " + number_text(dt_s) + ", radius " + number_text(radius_m) +
        ", tolerance " + number_text(tolerance));
  }
  const double half_chord = speed_mps * dt_s / (2.0 * radius_m);
  const double reach = 1.0 - tolerance;
  LambdaInterval interval;
  interval.lower_rad = half_chord >= 1.0 ? std::numbers::pi : 2.0 * std::asin(half_chord);
  interval.upper_rad = 2.0 * std::asin(std::sqrt(1.0 - reach * reach));
  return interval;
}

CircleGuidance::CircleGuidance(CircleGuidanceSettings settings) : settings_(std::move(settings)) {
  const auto& s = settings_;
  if (!(s.orbit.radius_m > 0.0)) throw InputError("orbit radius must be > 0");
  if (!(s.period_s > 0.0)) throw InputError("guidance period must be > 0");
  if (!(s.tolerance > 0.0 && s.tolerance < 1.0)) {
    throw InputError("tracking tolerance must be in (0, 1)");
  }
  if (s.fixed_lambda_rad &&
      !(*s.fixed_lambda_rad > 0.0 && *s.fixed_lambda_rad < std::numbers::pi)) {
    throw InputError("a fixed lambda must be in (0, pi) rad");
  }
  if (!(s.expected_speed_mps > 0.0)) throw InputError("expected speed must be > 0");
  if (!(s.altitude_lookahead_s > 0.0)) throw InputError("altitude look-ahead must be > 0");
}

double CircleGuidance::lambda_rad(double speed_mps) const {
  if (settings_.fixed_lambda_rad) return *settings_.fixed_lambda_rad;
  return lambda_interval(speed_mps, settings_.period_s, settings_.orbit.radius_m,
                         settings_.tolerance)
      .choice_rad();
}

Eigen::Vector3d CircleGuidance::command(const Eigen::Ref<const Eigen::VectorXd>& state,
                                        const VehicleLimits& limits) const {
  return command(state, limits, settings_.expected_speed_mps);
}

Eigen::Vector3d CircleGuidance::command(const Eigen::Ref<const Eigen::VectorXd>& state,
                                        const VehicleLimits& limits,
                                        double speed_target_mps) const {
  const Orbit& orbit = settings_.orbit;
  const double dt = settings_.period_s;
  const double speed = state[FixedWing::speed];
  const double heading = state[FixedWing::heading];
  // The paper aims from the vehicle's position. The model moves a step on the current
  // heading before the commanded one applies (eq. 2-1 discretised); with aim_ahead the
  // law aims from where the vehicle will be when it does.
  Eigen::Vector2d p(state[FixedWing::x], state[FixedWing::y]);
  if (settings_.aim_ahead) {
    const double horizontal = speed * std::cos(state[FixedWing::flight_path]) * dt;
    p += horizontal * Eigen::Vector2d(std::cos(heading), std::sin(heading));
  }

  // The carrot: the orbit point lambda ahead of p's projection, in the orbit's direction.
  const Eigen::Vector2d from_centre = p - orbit.centre_m;
  const double theta = std::atan2(from_centre.y(), from_centre.x());
  const double lead = (orbit.counter_clockwise ? 1.0 : -1.0) * lambda_rad(speed);
  const Eigen::Vector2d carrot =
      orbit.centre_m +
      orbit.radius_m * Eigen::Vector2d(std::cos(theta + lead), std::sin(theta + lead));
  const Eigen::Vector2d to_carrot = carrot - p;

  Eigen::Vector3d u;
  u[FixedWing::heading_rate] =
      heading_hold_radps(heading, std::atan2(to_carrot.y(), to_carrot.x()), dt, limits);
  u[FixedWing::accel] = speed_hold_mps2(speed, speed_target_mps, dt, limits);
  u[FixedWing::flight_path_rate] =
      altitude_hold_radps(state, orbit.altitude_m, settings_.altitude_lookahead_s, dt, limits);
  return u;
}

}  // namespace skein::formation
