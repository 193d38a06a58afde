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
#include <numbers>

#include "skein/framework/dynamics.hpp"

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

// Wraps an angle to [-pi, pi).
double wrap_angle(double angle_rad);

class FixedWing final : public Dynamics {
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
  void step(const Eigen::Ref<const Eigen::VectorXd>& state,
            const Eigen::Ref<const Eigen::VectorXd>& control, double dt_s,
            Eigen::Ref<Eigen::VectorXd> next) const override;
  Eigen::Vector3d position_m(const Eigen::Ref<const Eigen::VectorXd>& state) const override;

  const VehicleLimits& limits() const { return limits_; }

 private:
  VehicleLimits limits_;
};

}  // namespace skein::formation
