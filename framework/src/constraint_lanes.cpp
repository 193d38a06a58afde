// The core constraints in SIMD lanes, compiled once per Highway target (foreach_target.h):
// separation (sampled or over each interval) and the floor, with compute()'s operations
// in compute()'s order, so every lane gets the scalar bits (lane_ops-inl.hpp).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "constraint_lanes.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "hwy/highway.h"
#include "separation_lanes-inl.hpp"
#include "skein/framework/lanes/lane_ops-inl.hpp"
#include "skein/framework/mpc/constraints/floor_constraint.hpp"
#include "skein/framework/mpc/constraints/separation_constraint.hpp"

HWY_BEFORE_NAMESPACE();
namespace skein::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace lanes = skein::lanes::HWY_NAMESPACE;
using lanes::Lanes;

// D - d for every neighbour j and step q in [first, end): out[(j per + q - first) lanes].
bool SeparationLanes(const LaneBlock& block, const int* indices, int size,
                     std::span<const NeighbourPrediction> neighbours, int first, int end,
                     bool intervals, double distance_m, double* out) {
  if (block.lanes != lanes::count() || size < 1 || size > 3) return false;
  if (first >= end) return true;
  const int per = end - first;
  separation_lanes::for_each_separation(
      block, indices, size, neighbours, first, end, intervals,
      [&](std::size_t j, int q, const Lanes& d) {
        lanes::store(lanes::all(distance_m) - d,
                     out + (static_cast<int>(j) * per + q - first) * block.lanes);
      });
  return true;
}

// floor - z(q) for q in [first, end): out[(q - first) lanes].
bool FloorLanes(const LaneBlock& block, int z, int first, int end, double floor_m, double* out) {
  if (block.lanes != lanes::count()) return false;
  for (int q = first; q < end; ++q) {
    lanes::store(lanes::all(floor_m) - lanes::load(block.state(z, q)),
                 out + (q - first) * block.lanes);
  }
  return true;
}

}  // namespace skein::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace skein {

HWY_EXPORT(SeparationLanes);
HWY_EXPORT(FloorLanes);

bool SeparationConstraint::values_lanes(const LaneCostContext& c, double* out) const {
  // Eigen sums a point of 1 to 3 components in order; larger ones it may not.
  if (selector_.size() > 3) return false;
  selector_.check(c.block.state_dim, "separation constraint");
  const int end = static_cast<int>(settings_.steps.end(c.block.steps + 1));
  return HWY_DYNAMIC_DISPATCH(SeparationLanes)(
      c.block, selector_.indices().data(), selector_.size(), c.neighbours,
      static_cast<int>(settings_.steps.first), end,
      settings_.sampling == SeparationSampling::intervals, settings_.distance_m, out);
}

bool FloorConstraint::values_lanes(const LaneCostContext& c, double* out) const {
  vertical_.check(c.block.state_dim, "floor constraint");
  const int end = static_cast<int>(settings_.steps.end(c.block.steps + 1));
  return HWY_DYNAMIC_DISPATCH(FloorLanes)(
      c.block, vertical_[0], static_cast<int>(settings_.steps.first), end, settings_.floor_m, out);
}

}  // namespace skein
#endif  // HWY_ONCE
