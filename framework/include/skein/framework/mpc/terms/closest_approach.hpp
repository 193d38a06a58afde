#pragma once
// The closest approach of two agents between two plan samples.
//
// Both agents move linearly between samples q-1 and q, so their offset does too:
// o(s) = a + s (b - a) for s in [0, 1], with a and b the offsets at q-1 and q. Its
// length is smallest at
//
//   s* = clamp(-a . (b - a) / |b - a|^2, 0, 1),   d_min = |a + s* (b - a)|
//
// Sampled distances alone miss two fast agents that cross between samples; d_min does
// not. On dual numbers s* carries derivatives too (zero where the clamp holds).
#include <algorithm>
#include <cmath>
#include <type_traits>

#include <Eigen/Core>

#include "skein/framework/optimization/dual.hpp"

namespace skein {

// Smallest |o(s)| while the offset moves linearly from offset_start to offset_end (same
// size), on any scalar.
// Declared inline: separation terms call it per neighbour and interval, from several
// instantiations, and an out-of-line call would cost as much as the arithmetic.
template <class Vector>
inline typename Vector::Scalar closest_approach_m(const Vector& offset_start,
                                                  const Vector& offset_end) {
  using T = typename Vector::Scalar;
  const Vector change = offset_end - offset_start;
  const T length_squared = change.squaredNorm();
  // Dividing by a squared length near zero would square it again on dual numbers and
  // overflow; an offset that barely changes is as close at the start as anywhere.
  if (!(value_of(length_squared) > coincident_distance_m * coincident_distance_m)) {
    return norm_of(offset_start);
  }
  const T unclamped = -offset_start.dot(change) / length_squared;
  const T along = clamp_to(unclamped, 0.0, 1.0);
  if constexpr (std::is_same_v<T, double>) {
    return (offset_start + along * change).norm();
  } else {
    return norm_of(Vector(offset_start + along * change));
  }
}

// Whether the closest approach of an offset moving linearly from offset_start to
// offset_end (plain values, same size) is certainly at least distance_m. The segment
// stays inside the box its two ends span, so the box's distance from the origin bounds
// the approach from below: a test without a division or a root, which lets a separation
// term skip the intervals far outside its activation distance (most of them), on dual
// numbers before building any. The margin, 1e-9 relative to the largest magnitude,
// exceeds the rounding of closest_approach_m a million times over, so an interval this
// passes is one where the computed closest approach is >= distance_m as well: skipping
// it changes no result, not even in the last bit. Always inlined: in a unit that also
// instantiates every term on dual numbers GCC runs out of inlining budget and calls it,
// which costs more than the test saves.
template <class Point>
[[gnu::always_inline]] inline bool certainly_apart(const Point& offset_start,
                                                   const Point& offset_end, double distance_m) {
  // On whole (fixed-size) vectors, without branches: the answer changes from one
  // candidate plan to the next.
  const auto low = offset_start.cwiseMin(offset_end).array();
  const auto high = offset_start.cwiseMax(offset_end).array();
  const double gap_squared = low.max(-high).max(0.0).square().sum();
  const double scale = std::max(distance_m, high.max(-low).maxCoeff());
  const double bound = distance_m + 1e-9 * scale;
  return gap_squared > bound * bound;
}

}  // namespace skein
