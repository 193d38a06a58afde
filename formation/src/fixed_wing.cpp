#include "skein/formation/fixed_wing.hpp"

#include "formation_lanes.hpp"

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

bool FixedWing::roll_out_lanes(const Eigen::Ref<const Eigen::VectorXd>& start, double dt_s,
                               const LaneBlock& block) const {
  const Eigen::Matrix<double, 6, 1> plain = start;  // contiguous, whatever start's stride
  return lane_kernels::roll_out_fixed_wing(plain.data(), limits_, dt_s, block);
}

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

std::optional<Eigen::VectorXd> FixedWing::holding_control(
    const Eigen::Ref<const Eigen::VectorXd>& state, double dt_s) const {
  const double level = std::clamp(-state[flight_path] / dt_s, -limits_.max_flight_path_rate_radps,
                                  limits_.max_flight_path_rate_radps);
  if (loiters()) return Eigen::Vector3d(0.0, limits_.max_heading_rate_radps, level);
  // Aim a hair past zero speed so that the clamp at V_min = 0 lands on exactly 0: a stop
  // that left 1e-17 m/s would never be at rest.
  constexpr double past_zero = 1.0 + 1e-9;
  const double brake = std::min(limits_.max_acceleration_mps2, state[speed] / dt_s * past_zero);
  return Eigen::Vector3d(-brake, 0.0, level);
}

std::optional<HoldingPattern> FixedWing::holding_pattern(
    const Eigen::Ref<const Eigen::VectorXd>& state, double dt_s) const {
  if (!loiters()) {
    if (state[speed] != 0.0) return std::nullopt;
    return HoldingPattern::rest_at(position_m(state));
  }
  // Level: from here each tick moves V dt along the heading, which then turns by t.
  if (state[flight_path] != 0.0) return std::nullopt;
  const double chord_m = state[speed] * dt_s;
  const double turn_rad = limits_.max_heading_rate_radps * dt_s;
  const Eigen::Vector2d along(std::cos(state[heading]), std::sin(state[heading]));
  const Eigen::Vector2d left(-along.y(), along.x());
  // The polygon's centre lies left of the chord's middle, the circumradius from it.
  const Eigen::Vector2d centre = Eigen::Vector2d(state[x], state[y]) + 0.5 * chord_m * along +
                                 0.5 * chord_m / std::tan(0.5 * turn_rad) * left;
  HoldingPattern out;
  out.centre_m = Eigen::Vector3d(centre.x(), centre.y(), state[h]);
  out.radius_m = 0.5 * chord_m / std::sin(0.5 * turn_rad);
  out.phase_rad = state[heading] - 0.5 * std::numbers::pi - 0.5 * turn_rad;
  out.turn_rad_per_tick = turn_rad;
  return out;
}

Eigen::VectorXd FixedWing::holding_state(const Eigen::Ref<const Eigen::VectorXd>& state,
                                         long ticks, double dt_s) const {
  const auto pattern = holding_pattern(state, dt_s);
  if (!loiters() || !pattern) return Dynamics::holding_state(state, ticks, dt_s);
  Eigen::VectorXd out = state;
  const Eigen::Vector3d there = pattern->position_m(ticks);
  out[x] = there.x();
  out[y] = there.y();
  out[heading] = wrap_angle(state[heading] + static_cast<double>(ticks) * pattern->turn_rad_per_tick);
  return out;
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
                    limits_.max_acceleration_mps2 + limits_.max_speed_mps * turn_radps,
                    /*steps_on_chords=*/true};
}

}  // namespace skein::formation
