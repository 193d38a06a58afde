#include "skein/formation/fixed_wing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "skein/framework/error.hpp"

namespace skein::formation {

void VehicleLimits::validate() const {
  const auto positive = [](double value, const char* name) {
    if (!std::isfinite(value) || value <= 0.0) {
      throw InputError(std::string(name) + " must be > 0 (got " + number_text(value) + ")");
    }
  };
  positive(max_speed_mps, "max_speed_mps");
  positive(max_acceleration_mps2, "max_acceleration_mps2");
  positive(max_heading_rate_radps, "max_heading_rate");
  positive(max_flight_path_rate_radps, "max_flight_path_rate");
  positive(max_flight_path_angle_rad, "max_flight_path_angle");
  if (!(min_speed_mps >= 0.0 && min_speed_mps < max_speed_mps)) {
    throw InputError("min_speed_mps must be in [0, max_speed_mps) (got " +
                     number_text(min_speed_mps) + ")");
  }
}

double wrap_angle(double angle_rad) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double wrapped = std::fmod(angle_rad + std::numbers::pi, two_pi);
  if (wrapped < 0.0) wrapped += two_pi;
  return wrapped - std::numbers::pi;
}

FixedWing::FixedWing(VehicleLimits limits) : limits_(limits) { limits_.validate(); }

std::vector<std::string> FixedWing::state_names() const {
  return {"x_m", "y_m", "h_m", "speed_mps", "heading_rad", "flight_path_rad"};
}

std::vector<std::string> FixedWing::control_names() const {
  return {"accel_mps2", "heading_rate_radps", "flight_path_rate_radps"};
}

Eigen::VectorXd FixedWing::control_upper() const {
  return Eigen::Vector3d(limits_.max_acceleration_mps2, limits_.max_heading_rate_radps,
                         limits_.max_flight_path_rate_radps);
}

Eigen::VectorXd FixedWing::control_lower() const { return -control_upper(); }

Eigen::Vector3d FixedWing::position_m(const Eigen::Ref<const Eigen::VectorXd>& state) const {
  return {state[x], state[y], state[h]};
}

std::optional<Eigen::VectorXd> FixedWing::stopping_control(
    const Eigen::Ref<const Eigen::VectorXd>& state, double dt_s) const {
  if (limits_.min_speed_mps > 0.0) return std::nullopt;
  // Aim a hair past zero speed so that the clamp at V_min = 0 lands on exactly 0: a stop
  // that left 1e-17 m/s would never be `at_rest`.
  constexpr double past_zero = 1.0 + 1e-9;
  const double brake = std::min(limits_.max_acceleration_mps2, state[speed] / dt_s * past_zero);
  const double level = std::clamp(-state[flight_path] / dt_s, -limits_.max_flight_path_rate_radps,
                                  limits_.max_flight_path_rate_radps);
  return Eigen::Vector3d(-brake, 0.0, level);
}

std::optional<double> FixedWing::travel_bound_m(const Eigen::Ref<const Eigen::VectorXd>& state,
                                                int steps, double dt_s) const {
  if (steps <= 0) return 0.0;
  const double first_mps = std::abs(state[speed]);
  return dt_s * (first_mps + (steps - 1) * limits_.max_speed_mps);
}

std::optional<ReachBound> FixedWing::reach_bound() const {
  const double turn_radps =
      std::hypot(limits_.max_heading_rate_radps, limits_.max_flight_path_rate_radps);
  return ReachBound{limits_.max_speed_mps,
                    limits_.max_acceleration_mps2 + limits_.max_speed_mps * turn_radps};
}

}  // namespace skein::formation
