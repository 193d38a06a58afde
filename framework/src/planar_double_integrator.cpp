#include "skein/framework/mpc/models/planar_double_integrator.hpp"

#include <cmath>

#include "skein/framework/error.hpp"

namespace skein {

PlanarDoubleIntegrator::PlanarDoubleIntegrator(double max_acceleration_mps2, double max_speed_mps)
    : max_acceleration_mps2_(max_acceleration_mps2), max_speed_mps_(max_speed_mps) {
  SKEIN_ASSERT(max_acceleration_mps2 > 0.0 && max_speed_mps > 0.0,
               "double integrator limits must be positive");
}

std::vector<std::string> PlanarDoubleIntegrator::state_names() const {
  return {"x_m", "y_m", "vx_mps", "vy_mps"};
}

std::vector<std::string> PlanarDoubleIntegrator::control_names() const {
  return {"ax_mps2", "ay_mps2"};
}

Eigen::VectorXd PlanarDoubleIntegrator::control_lower() const {
  return Eigen::VectorXd::Constant(2, -max_acceleration_mps2_);
}

Eigen::VectorXd PlanarDoubleIntegrator::control_upper() const {
  return Eigen::VectorXd::Constant(2, max_acceleration_mps2_);
}

Eigen::Vector3d PlanarDoubleIntegrator::position_m(
    const Eigen::Ref<const Eigen::VectorXd>& state) const {
  return {state[0], state[1], 0.0};
}

std::optional<Eigen::VectorXd> PlanarDoubleIntegrator::holding_control(
    const Eigen::Ref<const Eigen::VectorXd>& state, double dt_s) const {
  return Eigen::VectorXd(
      (-state.tail<2>() / dt_s).cwiseMax(-max_acceleration_mps2_).cwiseMin(max_acceleration_mps2_));
}

std::optional<HoldingPattern> PlanarDoubleIntegrator::holding_pattern(
    const Eigen::Ref<const Eigen::VectorXd>& state, double) const {
  if (state.tail<2>().cwiseAbs().maxCoeff() > 1e-12) return std::nullopt;
  return HoldingPattern::rest_at(position_m(state));
}

std::optional<double> PlanarDoubleIntegrator::travel_bound_m(
    const Eigen::Ref<const Eigen::VectorXd>& state, int steps, double dt_s) const {
  if (steps <= 0) return 0.0;
  const double first_mps = state.tail<2>().norm();
  const double accel_mps2 = std::sqrt(2.0) * max_acceleration_mps2_;
  return dt_s * (first_mps + (steps - 1) * max_speed_mps_) + steps * 0.5 * accel_mps2 * dt_s * dt_s;
}

}  // namespace skein
