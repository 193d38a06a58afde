// The core terms in SIMD lanes, compiled once per Highway target (foreach_target.h): the
// effort and tracking terms' compute() with the same operations in the same order, so
// every lane gets the scalar bits (lane_ops-inl.hpp).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "term_lanes.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "hwy/highway.h"
#include "skein/framework/lanes/lane_ops-inl.hpp"
#include "skein/framework/mpc/terms/effort_term.hpp"
#include "skein/framework/mpc/terms/tracking_term.hpp"

HWY_BEFORE_NAMESPACE();
namespace skein::HWY_NAMESPACE {
namespace lanes = skein::lanes::HWY_NAMESPACE;
using lanes::Lanes;

// sum over q, then i, of w_i u_i(q)^2 (weights null: of u_i(q)^2).
bool EffortLanes(const LaneBlock& block, const double* weights, double* values) {
  if (block.lanes != lanes::count()) return false;
  Lanes sum = lanes::all(0.0);
  for (int q = 0; q < block.steps; ++q) {
    for (int i = 0; i < block.control_dim; ++i) {
      const Lanes u = lanes::load(block.control(i, q));
      const Lanes square = u * u;
      sum = sum + (weights != nullptr ? lanes::all(weights[i]) * square : square);
    }
  }
  lanes::store(sum, values);
  return true;
}

// sum over q in [first, end) of the squared distance from the selected states at q to
// targets column q (count x (N + 1), column-major), component by component in order.
bool TrackingLanes(const LaneBlock& block, const int* indices, int count, const double* targets,
                   int first, int end, double* values) {
  if (block.lanes != lanes::count()) return false;
  Lanes sum = lanes::all(0.0);
  for (int q = first; q < end; ++q) {
    const double* target = targets + count * q;
    Lanes d = lanes::load(block.state(indices[0], q)) - lanes::all(target[0]);
    Lanes squared = d * d;
    for (int i = 1; i < count; ++i) {
      d = lanes::load(block.state(indices[i], q)) - lanes::all(target[i]);
      squared = squared + d * d;
    }
    sum = sum + squared;
  }
  lanes::store(sum, values);
  return true;
}

}  // namespace skein::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace skein {

HWY_EXPORT(EffortLanes);
HWY_EXPORT(TrackingLanes);

bool EffortTerm::value_lanes(const LaneCostContext& c, double* values) const {
  if (weights_.size() != 0 && weights_.size() != c.block.control_dim) {
    throw_size_mismatch(c.block.control_dim);
  }
  return HWY_DYNAMIC_DISPATCH(EffortLanes)(
      c.block, weights_.size() != 0 ? weights_.data() : nullptr, values);
}

bool TrackingTerm::value_lanes(const LaneCostContext& c, double* values) const {
  // Eigen sums a point of 1 to 3 components in order; larger ones it may not.
  if (selector_.size() > 3) return false;
  selector_.check(c.block.state_dim, "tracking term");
  const int count = selector_.size();
  const int columns = c.block.steps + 1;
  thread_local Eigen::MatrixXd targets;
  targets.resize(count, columns);
  const Eigen::Index end = steps_.end(columns);
  for (Eigen::Index q = steps_.first; q < end; ++q) {
    const double time_s = c.time_s + static_cast<double>(q) * c.horizon.dt_s;
    targets.col(q) = reference_.moves() ? reference_.at(time_s) : reference_.offset();
  }
  return HWY_DYNAMIC_DISPATCH(TrackingLanes)(c.block, selector_.indices().data(), count,
                                             targets.data(), steps_.first, static_cast<int>(end),
                                             values);
}

}  // namespace skein
#endif  // HWY_ONCE
