// The formation's model and terms in SIMD lanes, one source compiled once per Highway
// target (foreach_target.h). Each kernel repeats its scalar counterpart's operations in
// the same order, so every lane gets the scalar bits (lane_ops-inl.hpp says why that
// holds on every target); formation_lanes_test compares them.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "formation_lanes.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include <numbers>

#include "formation_lanes.hpp"
#include "hwy/highway.h"
#include "skein/framework/lanes/lane_ops-inl.hpp"

HWY_BEFORE_NAMESPACE();
namespace skein::formation::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace lanes = skein::lanes::HWY_NAMESPACE;
using lanes::Lanes;

// wrap_angle (fixed_wing.cpp): fmod(a + pi, 2 pi), + 2 pi if negative, - pi. For
// t = a + pi in (-2 pi, 4 pi) the fmod is t itself below 2 pi and t - 2 pi (exact, by
// Sterbenz's lemma) from 2 pi up, so two selects give it; a lane outside that range
// (a heading given far outside [-pi, pi)) takes the scalar function.
HWY_INLINE Lanes wrap_angle_lanes(Lanes angle_rad) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const Lanes shifted = angle_rad + lanes::all(std::numbers::pi);
  const auto in_range =
      hn::And(hn::Gt(shifted, lanes::all(-two_pi)), hn::Lt(shifted, lanes::all(2.0 * two_pi)));
  if (!hn::AllTrue(lanes::LaneTag(), in_range)) {
    return lanes::each_lane(angle_rad, [](double a) { return skein::formation::wrap_angle(a); });
  }
  Lanes wrapped =
      lanes::select(hn::Ge(shifted, lanes::all(two_pi)), shifted - lanes::all(two_pi), shifted);
  wrapped = lanes::select(hn::Lt(wrapped, lanes::all(0.0)), wrapped + lanes::all(two_pi), wrapped);
  return wrapped - lanes::all(std::numbers::pi);
}

bool RollOutFixedWing(const double* start, const VehicleLimits& limits, double dt_s,
                      const LaneBlock& block) {
  if (block.lanes != lanes::count()) return false;
  enum { x, y, h, speed, heading, flight_path };
  for (int r = 0; r < block.state_dim; ++r) lanes::store(lanes::all(start[r]), block.state(r, 0));
  const Lanes dt = lanes::all(dt_s);
  for (int q = 0; q < block.steps; ++q) {
    const Lanes v = lanes::load(block.state(speed, q));
    const Lanes chi = lanes::load(block.state(heading, q));
    const Lanes gamma = lanes::load(block.state(flight_path, q));
    Lanes sin_chi, cos_chi, sin_gamma, cos_gamma;
    lanes::sin_cos(chi, sin_chi, cos_chi);
    lanes::sin_cos(gamma, sin_gamma, cos_gamma);
    const Lanes horizontal = v * cos_gamma;
    lanes::store(lanes::load(block.state(x, q)) + horizontal * cos_chi * dt, block.state(x, q + 1));
    lanes::store(lanes::load(block.state(y, q)) + horizontal * sin_chi * dt, block.state(y, q + 1));
    lanes::store(lanes::load(block.state(h, q)) + v * sin_gamma * dt, block.state(h, q + 1));
    const Lanes accel = lanes::load(block.control(0, q));
    const Lanes heading_rate = lanes::load(block.control(1, q));
    const Lanes flight_path_rate = lanes::load(block.control(2, q));
    lanes::store(lanes::clamp(v + accel * dt, limits.min_speed_mps, limits.max_speed_mps),
                 block.state(speed, q + 1));
    lanes::store(wrap_angle_lanes(chi + heading_rate * dt), block.state(heading, q + 1));
    lanes::store(lanes::clamp(gamma + flight_path_rate * dt, -limits.max_flight_path_angle_rad,
                              limits.max_flight_path_angle_rad),
                 block.state(flight_path, q + 1));
  }
  return true;
}

// ((dx^2 + dy^2) + dz^2): Eigen's order for a 3-vector's squaredNorm.
HWY_INLINE Lanes squared_distance(const LaneBlock& block, int q, const double* point) {
  const Lanes dx = lanes::load(block.state(0, q)) - lanes::all(point[0]);
  const Lanes dy = lanes::load(block.state(1, q)) - lanes::all(point[1]);
  const Lanes dz = lanes::load(block.state(2, q)) - lanes::all(point[2]);
  return dx * dx + dy * dy + dz * dz;
}

bool SlotDistances(const LaneBlock& block, const double* slots_m, int first, int end,
                   double* values) {
  if (block.lanes != lanes::count()) return false;
  Lanes sum = lanes::all(0.0);
  for (int q = first; q < end; ++q) sum = sum + squared_distance(block, q, slots_m + 3 * q);
  lanes::store(sum, values);
  return true;
}

bool HeadingErrors(const LaneBlock& block, double east_m, double north_m, double* values) {
  if (block.lanes != lanes::count()) return false;
  Lanes sum = lanes::all(0.0);
  for (int q = 0; q < block.steps; ++q) {
    const Lanes east = lanes::all(east_m) - lanes::load(block.state(0, q));
    const Lanes north = lanes::all(north_m) - lanes::load(block.state(1, q));
    const Lanes bearing = lanes::atan2(north, east);
    const Lanes error = wrap_angle_lanes(lanes::load(block.state(4, q)) - bearing);
    sum = sum + error * error;
  }
  lanes::store(sum, values);
  return true;
}

}  // namespace skein::formation::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace skein::formation::lane_kernels {

HWY_EXPORT(RollOutFixedWing);
HWY_EXPORT(SlotDistances);
HWY_EXPORT(HeadingErrors);

bool roll_out_fixed_wing(const double* start, const VehicleLimits& limits, double dt_s,
                         const LaneBlock& block) {
  return HWY_DYNAMIC_DISPATCH(RollOutFixedWing)(start, limits, dt_s, block);
}
bool slot_distances(const LaneBlock& block, const double* slots_m, int first, int end,
                    double* values) {
  return HWY_DYNAMIC_DISPATCH(SlotDistances)(block, slots_m, first, end, values);
}
bool heading_errors(const LaneBlock& block, double east_m, double north_m, double* values) {
  return HWY_DYNAMIC_DISPATCH(HeadingErrors)(block, east_m, north_m, values);
}

}  // namespace skein::formation::lane_kernels
#endif  // HWY_ONCE
