// for_each_separation (separation_term.hpp) in SIMD lanes, for one Highway target: the
// separation term and constraint share it. Per-target header (lane_ops-inl.hpp says how
// to include one).
#if defined(SKEIN_SEPARATION_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SKEIN_SEPARATION_LANES_INL_H_
#undef SKEIN_SEPARATION_LANES_INL_H_
#else
#define SKEIN_SEPARATION_LANES_INL_H_
#endif

#include <span>

#include "hwy/highway.h"
#include "skein/framework/lanes/lane_ops-inl.hpp"
#include "skein/framework/mpc/cost_term.hpp"
#include "skein/framework/optimization/dual.hpp"

HWY_BEFORE_NAMESPACE();
namespace skein::HWY_NAMESPACE {
namespace separation_lanes {
namespace hn = hwy::HWY_NAMESPACE;
namespace lanes = skein::lanes::HWY_NAMESPACE;
using lanes::Lanes;

// An offset from a neighbour's position, 1 to 3 components, in lanes.
struct Offset {
  Lanes component[3];
};

// Component by component in order: Eigen's order for points of 1 to 3 components.
HWY_INLINE Lanes squared_norm(const Offset& a, int size) {
  Lanes sum = a.component[0] * a.component[0];
  for (int i = 1; i < size; ++i) sum = sum + a.component[i] * a.component[i];
  return sum;
}

// closest_approach_m (closest_approach.hpp): both of its branches, then a select.
HWY_INLINE Lanes closest_approach(const Offset& start, const Offset& end, int size) {
  Offset change;
  for (int i = 0; i < size; ++i) change.component[i] = end.component[i] - start.component[i];
  const Lanes length_squared = squared_norm(change, size);
  Lanes dot = start.component[0] * change.component[0];
  for (int i = 1; i < size; ++i) dot = dot + start.component[i] * change.component[i];
  const Lanes along = lanes::clamp(hn::Neg(dot) / length_squared, 0.0, 1.0);
  Offset nearest;
  for (int i = 0; i < size; ++i) {
    nearest.component[i] = start.component[i] + along * change.component[i];
  }
  const double least = coincident_distance_m * coincident_distance_m;
  return lanes::select(hn::Gt(length_squared, lanes::all(least)),
                       lanes::sqrt(squared_norm(nearest, size)),
                       lanes::sqrt(squared_norm(start, size)));
}

// visit(j, q, d) for every neighbour j and step q in [first, end), d the distance at the
// sample or the closest approach over the interval ending at q. The scalar version skips
// intervals certainly beyond its threshold; a lane version visits all, and its callers
// make what a skipped interval would have added exactly zero.
template <class Visit>
HWY_INLINE void for_each_separation(const LaneBlock& block, const int* indices, int size,
                                    std::span<const NeighbourPrediction> neighbours, int first,
                                    int end, bool intervals, Visit&& visit) {
  if (first >= end) return;
  const int start = intervals && first > 0 ? first - 1 : first;
  for (std::size_t j = 0; j < neighbours.size(); ++j) {
    const Eigen::Matrix3Xd& other = neighbours[j].positions_m;
    const auto offset = [&](int q) {
      Offset o;
      for (int i = 0; i < size; ++i) {
        o.component[i] = lanes::load(block.state(indices[i], q)) - lanes::all(other(i, q));
      }
      return o;
    };
    Offset before = offset(start);
    for (int q = first; q < end; ++q) {
      const Offset after = offset(q);
      const Lanes d = intervals && q > 0 ? closest_approach(before, after, size)
                                         : lanes::sqrt(squared_norm(after, size));
      visit(j, q, d);
      before = after;
    }
  }
}

}  // namespace separation_lanes
}  // namespace skein::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // SKEIN_SEPARATION_LANES_INL_H_
