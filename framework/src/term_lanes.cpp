// The core terms in SIMD lanes, compiled once per Highway target (foreach_target.h): the
// effort and tracking terms' compute() with the same operations in the same order, so
// every lane gets the scalar bits (lane_ops-inl.hpp).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "term_lanes.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "hwy/highway.h"
#include "separation_lanes-inl.hpp"
#include "skein/framework/lanes/lane_ops-inl.hpp"
#include "skein/framework/mpc/terms/consistency_term.hpp"
#include "skein/framework/mpc/terms/effort_term.hpp"
#include "skein/framework/mpc/terms/separation_term.hpp"
#include "skein/framework/mpc/terms/terminal_term.hpp"
#include "skein/framework/mpc/terms/tracking_term.hpp"

HWY_BEFORE_NAMESPACE();
namespace skein::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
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
// targets column q (count x (N + 1), column-major), component by component in order;
// with weights, of w_i e_i^2 instead.
bool TrackingLanes(const LaneBlock& block, const int* indices, int count, const double* targets,
                   const double* weights, int first, int end, double* values) {
  if (block.lanes != lanes::count()) return false;
  Lanes sum = lanes::all(0.0);
  for (int q = first; q < end; ++q) {
    const double* target = targets + count * q;
    Lanes squared = lanes::all(0.0);
    for (int i = 0; i < count; ++i) {
      const Lanes d = lanes::load(block.state(indices[i], q)) - lanes::all(target[i]);
      const Lanes term = weights != nullptr ? lanes::all(weights[i]) * (d * d) : d * d;
      squared = i == 0 ? term : squared + term;
    }
    sum = sum + squared;
  }
  lanes::store(sum, values);
  return true;
}

// SeparationTerm: sum over neighbours and steps of the penalty on r_a - d where d < r_a
// (elsewhere + 0, which leaves the sum's bits as the scalar term's skipping leaves them).
bool SeparationPenaltyLanes(const LaneBlock& block, const int* indices, int size,
                            std::span<const NeighbourPrediction> neighbours, int first, int end,
                            bool intervals, double activation_m, bool squared, double* values) {
  if (block.lanes != lanes::count() || size < 1 || size > 3) return false;
  const Lanes activation = lanes::all(activation_m);
  Lanes sum = lanes::all(0.0);
  separation_lanes::for_each_separation(
      block, indices, size, neighbours, first, end, intervals,
      [&](std::size_t, int, const Lanes& d) {
        const Lanes intrusion = activation - d;
        const Lanes penalty = squared ? intrusion * intrusion : intrusion;
        sum = sum + lanes::select(hn::Lt(d, activation), penalty, lanes::all(0.0));
      });
  lanes::store(sum, values);
  return true;
}

}  // namespace skein::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace skein {

HWY_EXPORT(EffortLanes);
HWY_EXPORT(TrackingLanes);
HWY_EXPORT(SeparationPenaltyLanes);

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
                                             targets.data(), nullptr, steps_.first,
                                             static_cast<int>(end), values);
}

bool TerminalTerm::value_lanes(const LaneCostContext& c, double* values) const {
  if (selector_.size() > 3) return false;
  selector_.check(c.block.state_dim, "terminal term");
  const int count = selector_.size();
  const int last = c.block.steps;
  const double time_s = c.time_s + static_cast<double>(last) * c.horizon.dt_s;
  thread_local Eigen::MatrixXd targets;
  targets.resize(count, last + 1);
  targets.col(last) = target_.at(time_s);
  return HWY_DYNAMIC_DISPATCH(TrackingLanes)(
      c.block, selector_.indices().data(), count, targets.data(),
      weights_.size() != 0 ? weights_.data() : nullptr, last, last + 1, values);
}

bool ConsistencyTerm::value_lanes(const LaneCostContext& c, double* values) const {
  if (c.own_previous_states == nullptr) {
    std::fill_n(values, c.block.lanes, 0.0);
    return true;
  }
  if (selector_.size() > 3) return false;
  selector_.check(c.block.state_dim, "consistency term");
  const Eigen::MatrixXd& previous = *c.own_previous_states;
  const int count = selector_.size();
  const int columns = c.block.steps + 1;
  thread_local Eigen::MatrixXd targets;
  targets.resize(count, columns);
  const Eigen::Index end = std::min<Eigen::Index>(steps_.end(columns), previous.cols());
  for (Eigen::Index q = steps_.first; q < end; ++q) {
    for (int i = 0; i < count; ++i) targets(i, q) = previous(selector_[i], q);
  }
  return HWY_DYNAMIC_DISPATCH(TrackingLanes)(c.block, selector_.indices().data(), count,
                                             targets.data(), nullptr, steps_.first,
                                             static_cast<int>(end), values);
}

bool separation_penalty_lanes(const LaneBlock& block, const PositionSelector& selector,
                              std::span<const NeighbourPrediction> neighbours, int first, int end,
                              SeparationSampling sampling, double activation_m,
                              SeparationPenalty penalty, double* values) {
  if (selector.size() > 3) return false;
  selector.check(block.state_dim, "separation term");
  return HWY_DYNAMIC_DISPATCH(SeparationPenaltyLanes)(
      block, selector.indices().data(), selector.size(), neighbours, first, end,
      sampling == SeparationSampling::intervals, activation_m,
      penalty == SeparationPenalty::squared, values);
}

bool SeparationTerm::value_lanes(const LaneCostContext& c, double* values) const {
  return separation_penalty_lanes(c.block, selector_, c.neighbours, settings_.steps.first,
                                  static_cast<int>(settings_.steps.end(c.block.steps + 1)),
                                  settings_.sampling, settings_.activation_distance_m,
                                  settings_.penalty, values);
}

}  // namespace skein
#endif  // HWY_ONCE
