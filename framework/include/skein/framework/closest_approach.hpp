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
#include <type_traits>

#include <Eigen/Core>

#include "skein/framework/dual.hpp"

namespace skein {

// Smallest |o(s)| while the offset moves linearly from offset_start to offset_end (same
// size), on any scalar.
template <class Vector>
typename Vector::Scalar closest_approach_m(const Vector& offset_start, const Vector& offset_end) {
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

}  // namespace skein
