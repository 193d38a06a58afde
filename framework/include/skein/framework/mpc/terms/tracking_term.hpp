#pragma once
// TrackingTerm: follow a reference that may move (reference.hpp).
//
//   sum_q |S x(k+q|k) - (r(t_k + q dt) + offset)|^2   for q in `steps` (default 1 .. N)
//
// with S the selected components (position_selector.hpp), r the reference and offset
// the agent's own (its slot around the moving point). A fixed goal is
// Reference::fixed(goal).
#include <string>

#include "skein/framework/mpc/differentiable_term.hpp"
#include "skein/framework/mpc/position_selector.hpp"
#include "skein/framework/mpc/reference.hpp"
#include "skein/framework/mpc/step_range.hpp"

namespace skein {

class TrackingTerm : public DifferentiableTerm<TrackingTerm> {
 public:
  // Error unless the reference has as many components as the selector.
  TrackingTerm(std::string name, PositionSelector selector, Reference reference,
               StepRange steps = {});

  std::string name() const override { return name_; }
  // Reads the agent's own plan only.
  NeighbourInterest neighbour_interest() const override { return NeighbourInterest::nobody(); }
  std::string description() const override;
  // compute() in SIMD lanes (term_lanes.cpp) for 1 to 3 components; more take the
  // scalar path.
  bool value_lanes(const LaneCostContext& c, double* values) const override;

  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    using T = typename Context::Scalar;
    selector_.check(c.states.rows(), "tracking term");
    return with_point_size(selector_, [&](auto size) -> T {
      constexpr int D = decltype(size)::value;
      T sum = zero(c);
      const Eigen::Index end = steps_.end(c.states.cols());
      if (!reference_.moves()) {
        const PointOf<double, D> target = reference_.offset();
        for (Eigen::Index q = steps_.first; q < end; ++q) {
          sum += squared_distance(select<D>(selector_, c.states, q), target);
        }
        return sum;
      }
      for (Eigen::Index q = steps_.first; q < end; ++q) {
        const double time_s = c.time_s + static_cast<double>(q) * c.horizon.dt_s;
        sum += squared_distance(select<D>(selector_, c.states, q), reference_.at<D>(time_s));
      }
      return sum;
    });
  }

 private:
  std::string name_;
  PositionSelector selector_;
  Reference reference_;
  StepRange steps_;
};

}  // namespace skein
