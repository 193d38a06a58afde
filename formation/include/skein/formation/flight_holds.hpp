#pragma once
// Flight holds: the proportional laws that keep a speed, an altitude or a heading within
// a vehicle's limits. Guidance laws (circle assembly, take-off, climb-out) steer with one
// quantity and hold the others with these.
#include <Eigen/Core>

#include "skein/formation/fixed_wing.hpp"

namespace skein::formation {

// The acceleration that reaches `target_mps` in one period, within +-a_max.
double speed_hold_mps2(double speed_mps, double target_mps, double period_s,
                       const VehicleLimits& limits);

// The flight-path rate that turns gamma towards the climb angle aiming at `altitude_m`
// `lookahead_s` ahead along the path (the angle within +-gamma_max, the rate within its
// limit): altitude errors decay roughly with that time constant.
double altitude_hold_radps(const Eigen::Ref<const Eigen::VectorXd>& state, double altitude_m,
                           double lookahead_s, double period_s, const VehicleLimits& limits);

// The heading rate that turns onto `heading_rad` in one period, within +-chi_dot_max.
double heading_hold_radps(double heading_rad, double target_rad, double period_s,
                          const VehicleLimits& limits);

}  // namespace skein::formation
