#pragma once
// Reference: a target that may move, r(t), for the components a PositionSelector picks,
// plus a constant offset (an agent's slot in a formation around a moving point):
//
//   target(t) = r(t) + offset
//
// Tracking and terminal terms (tracking_term.hpp, terminal_term.hpp) evaluate it at the
// times of the horizon's steps, t_k + q dt.
#include <functional>
#include <utility>

#include <Eigen/Core>

#include "skein/framework/mpc/position_selector.hpp"

namespace skein {

class Reference {
 public:
  // r(t) written into `target` (size() entries); must be thread-safe (solvers evaluate
  // candidates concurrently). Writing into a view keeps evaluation allocation-free.
  using Function = std::function<void(double time_s, Eigen::Ref<Eigen::VectorXd> target)>;

  // A moving reference of `size` components; Error unless 1 <= size <= max_components
  // and the offset (empty: zero) has size entries.
  Reference(int size, Function function, Eigen::VectorXd offset = {});
  // A point that does not move.
  static Reference fixed(const Eigen::Ref<const Eigen::VectorXd>& point);

  int size() const { return static_cast<int>(offset_.size()); }
  const SelectedPoint<double>& offset() const { return offset_; }
  // Whether r depends on time; a term hoists a fixed target out of its loop over steps.
  bool moves() const { return static_cast<bool>(function_); }

  // r(t) + offset as a point of D components (position_selector.hpp's PointOf; D is
  // size() or Eigen::Dynamic). Inline, so that a fixed target costs a copy and a moving
  // one a single call of the function.
  template <int D = Eigen::Dynamic>
  PointOf<double, D> at(double time_s) const {
    PointOf<double, D> target = offset_;
    if (moves()) {
      PointOf<double, D> moving;
      if constexpr (D == Eigen::Dynamic) moving.resize(offset_.size());
      function_(time_s, moving);
      target += moving;
    }
    return target;
  }

 private:
  explicit Reference(SelectedPoint<double> point) : offset_(std::move(point)) {}

  Function function_;             // empty for a fixed point
  SelectedPoint<double> offset_;  // the fixed point itself when function_ is empty
};

}  // namespace skein
