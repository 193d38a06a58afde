#include "skein/rendezvous/double_integrator.hpp"

#include "skein/framework/error.hpp"

namespace skein::rendezvous {

DoubleIntegrator::DoubleIntegrator(double max_acceleration_mps2, double max_speed_mps)
    : max_acceleration_mps2_(max_acceleration_mps2), max_speed_mps_(max_speed_mps) {
  SKEIN_ASSERT(max_acceleration_mps2 > 0.0 && max_speed_mps > 0.0,
               "double integrator limits must be positive");
}

std::vector<std::string> DoubleIntegrator::state_names() const {
  return {"x_m", "y_m", "vx_mps", "vy_mps"};
}

std::vector<std::string> DoubleIntegrator::control_names() const { return {"ax_mps2", "ay_mps2"}; }

Eigen::VectorXd DoubleIntegrator::control_lower() const {
  return Eigen::VectorXd::Constant(2, -max_acceleration_mps2_);
}

Eigen::VectorXd DoubleIntegrator::control_upper() const {
  return Eigen::VectorXd::Constant(2, max_acceleration_mps2_);
}

void DoubleIntegrator::step(const Eigen::Ref<const Eigen::VectorXd>& state,
                            const Eigen::Ref<const Eigen::VectorXd>& control, double dt_s,
                            Eigen::Ref<Eigen::VectorXd> next) const {
  next.head<2>() = state.head<2>() + state.tail<2>() * dt_s + 0.5 * control * dt_s * dt_s;
  next.tail<2>() = state.tail<2>() + control * dt_s;
  const double speed = next.tail<2>().norm();
  if (speed > max_speed_mps_) next.tail<2>() *= max_speed_mps_ / speed;
}

Eigen::Vector3d DoubleIntegrator::position_m(const Eigen::Ref<const Eigen::VectorXd>& state) const {
  return {state[0], state[1], 0.0};
}

}  // namespace skein::rendezvous
