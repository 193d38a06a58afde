#pragma once
// PositionSelector: which state components a generic term reads as the agent's
// position, e.g. {0, 1} for a planar model whose state starts with (x, y), or {0, 1, 2}.
//
// The reusable terms (separation_term.hpp, tracking_term.hpp, ...) work on any dynamics
// through it. Neighbours are read from their broadcast world-frame positions
// (NeighbourPrediction::positions_m), rows 0 .. size()-1, so the selected components
// must be the world x, y[, z] in that order, in metres. Terms that compare the agent with
// a target of its own (tracking, terminal, consistency) may select any components, the
// velocity too.
#include <array>
#include <initializer_list>
#include <span>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "skein/framework/optimization/dual.hpp"

namespace skein {

class PositionSelector {
 public:
  // Enough for a position and a velocity in 3-D; a fixed bound keeps the selected
  // point on the stack, so that a plain evaluation allocates nothing.
  static constexpr int max_components = 6;

  // Throws Error for no index, more than max_components, a negative or a repeated one.
  PositionSelector(std::initializer_list<int> indices);
  explicit PositionSelector(std::vector<int> indices);

  int size() const { return size_; }
  int operator[](int i) const { return indices_[static_cast<std::size_t>(i)]; }
  std::span<const int> indices() const {
    return {indices_.data(), static_cast<std::size_t>(size_)};
  }
  // Throws Error naming `term` unless every index is below state_rows. Terms call it on
  // every evaluation, so the test is one comparison here and the message is built apart.
  void check(Eigen::Index state_rows, const char* term) const {
    if (state_rows < rows_needed_) throw_too_few_rows(state_rows, term);
  }

 private:
  [[noreturn]] void throw_too_few_rows(Eigen::Index state_rows, const char* term) const;

  // Held in the selector itself, not behind a pointer: terms read them per step.
  std::array<int, max_components> indices_{};
  int size_ = 0;
  int rows_needed_ = 0;  // 1 + the largest index
};

// A selected point on any scalar, at most PositionSelector::max_components entries.
template <class T>
using SelectedPoint = Eigen::Matrix<T, Eigen::Dynamic, 1, 0, PositionSelector::max_components, 1>;

// A point of D components (Eigen::Dynamic: the selector's count, up to max_components).
// Fixed sizes let Eigen unroll the arithmetic on 2- and 3-component points, which the
// evolutionary backends evaluate millions of times.
template <class T, int D>
using PointOf = std::conditional_t<D == Eigen::Dynamic, SelectedPoint<T>, Eigen::Matrix<T, D, 1>>;

// Calls f(std::integral_constant<int, D>{}) with D = selector.size() for 1, 2 or 3
// components, else D = Eigen::Dynamic: a term writes its loop once, as a generic
// lambda, and runs it on fixed-size points.
template <class F>
decltype(auto) with_point_size(const PositionSelector& selector, F&& f) {
  switch (selector.size()) {
    case 1:
      return f(std::integral_constant<int, 1>{});
    case 2:
      return f(std::integral_constant<int, 2>{});
    case 3:
      return f(std::integral_constant<int, 3>{});
    default:
      return f(std::integral_constant<int, Eigen::Dynamic>{});
  }
}

// The selected components of column q of `states` (n x (N + 1)).
template <int D = Eigen::Dynamic, class States>
PointOf<typename States::Scalar, D> select(const PositionSelector& selector, const States& states,
                                           Eigen::Index q) {
  PointOf<typename States::Scalar, D> point;
  if constexpr (D == Eigen::Dynamic) point.resize(selector.size());
  // A compile-time count lets the compiler keep a fixed-size point in registers.
  const int count = D == Eigen::Dynamic ? selector.size() : D;
  for (int i = 0; i < count; ++i) point[i] = states(selector[i], q);
  return point;
}

// The world axes a selector compares with the neighbours' positions: rows 0 .. size()-1
// of positions_m (x, y for a planar selector), for the reach of its neighbour interest.
inline std::array<bool, 3> selected_axes(const PositionSelector& selector) {
  return {selector.size() > 0, selector.size() > 1, selector.size() > 2};
}

// Rows 0 .. size()-1 of column q of a neighbour's positions_m (3 x (N + 1)).
template <int D = Eigen::Dynamic>
PointOf<double, D> neighbour_point(const PositionSelector& selector,
                                   const Eigen::Matrix3Xd& positions_m, Eigen::Index q) {
  if constexpr (D == Eigen::Dynamic) {
    return positions_m.col(q).head(selector.size());
  } else {
    return positions_m.col(q).template head<D>();
  }
}

}  // namespace skein
