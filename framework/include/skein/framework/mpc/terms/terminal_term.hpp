#pragma once
// TerminalTerm: where the plan ends, against a target.
//
//   sum_c w_c (x_{S_c}(k+N|k) - g_c)^2,   g = r(t_k + N dt) + offset
//
// with S the selected components (position_selector.hpp), g from a Reference
// (reference.hpp; Reference::fixed for a fixed target) and w the weights (empty: all 1,
// the squared distance). Arriving at rest is a second TerminalTerm on the velocity
// components with target 0.
#include <string>

#include "skein/framework/mpc/differentiable_term.hpp"
#include "skein/framework/mpc/position_selector.hpp"
#include "skein/framework/mpc/reference.hpp"

namespace skein {

class TerminalTerm : public DifferentiableTerm<TerminalTerm> {
 public:
  // Error unless the reference and the weights (if any) have the selector's size and
  // every weight is finite and >= 0.
  TerminalTerm(std::string name, PositionSelector selector, Reference target,
               Eigen::VectorXd weights = {});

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
    selector_.check(c.states.rows(), "terminal term");
    const Eigen::Index last = c.states.cols() - 1;
    const double time_s = c.time_s + static_cast<double>(last) * c.horizon.dt_s;
    if (weights_.size() == 0) {
      return with_point_size(selector_, [&](auto size) -> T {
        constexpr int D = decltype(size)::value;
        return squared_distance(select<D>(selector_, c.states, last), target_.at<D>(time_s));
      });
    }
    const SelectedPoint<double> goal = target_.at(time_s);
    T sum = zero(c);
    for (int i = 0; i < selector_.size(); ++i) {
      const T error = c.states(selector_[i], last) - goal[i];
      sum += weights_[i] * (error * error);
    }
    return sum;
  }

 private:
  std::string name_;
  PositionSelector selector_;
  Reference target_;
  Eigen::VectorXd weights_;
};

}  // namespace skein
