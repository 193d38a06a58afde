#include "unicycle.hpp"

#include <skein/framework/error.hpp>

namespace unicycle {

Unicycle::Unicycle(double max_speed_mps, double max_turn_rate_rps)
    : max_speed_mps_(max_speed_mps), max_turn_rate_rps_(max_turn_rate_rps) {
  SKEIN_ASSERT(max_speed_mps > 0.0 && max_turn_rate_rps > 0.0, "unicycle limits must be positive");
}

std::vector<std::string> Unicycle::state_names() const { return {"x_m", "y_m", "heading_rad"}; }

std::vector<std::string> Unicycle::control_names() const { return {"speed_mps", "turn_rate_rps"}; }

Eigen::VectorXd Unicycle::control_lower() const {
  return Eigen::Vector2d(0.0, -max_turn_rate_rps_);
}

Eigen::VectorXd Unicycle::control_upper() const {
  return Eigen::Vector2d(max_speed_mps_, max_turn_rate_rps_);
}

Eigen::Vector3d Unicycle::position_m(const Eigen::Ref<const Eigen::VectorXd>& state) const {
  return {state[x], state[y], 0.0};
}

}  // namespace unicycle
