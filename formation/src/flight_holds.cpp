#include "skein/formation/flight_holds.hpp"

#include <algorithm>
#include <cmath>

namespace skein::formation {

double speed_hold_mps2(double speed_mps, double target_mps, double period_s,
                       const VehicleLimits& limits) {
  return std::clamp((target_mps - speed_mps) / period_s, -limits.max_acceleration_mps2,
                    limits.max_acceleration_mps2);
}

double altitude_hold_radps(const Eigen::Ref<const Eigen::VectorXd>& state, double altitude_m,
                           double lookahead_s, double period_s, const VehicleLimits& limits) {
  // Below 1 m/s the look-ahead distance would vanish and any error ask for the steepest
  // climb; a vehicle that slow is on the runway.
  const double distance_m = std::max(state[FixedWing::speed], 1.0) * lookahead_s;
  const double climb = std::atan2(altitude_m - state[FixedWing::h], distance_m);
  const double gamma_target =
      std::clamp(climb, -limits.max_flight_path_angle_rad, limits.max_flight_path_angle_rad);
  return std::clamp((gamma_target - state[FixedWing::flight_path]) / period_s,
                    -limits.max_flight_path_rate_radps, limits.max_flight_path_rate_radps);
}

double heading_hold_radps(double heading_rad, double target_rad, double period_s,
                          const VehicleLimits& limits) {
  return std::clamp(wrap_angle(target_rad - heading_rad) / period_s, -limits.max_heading_rate_radps,
                    limits.max_heading_rate_radps);
}

}  // namespace skein::formation
