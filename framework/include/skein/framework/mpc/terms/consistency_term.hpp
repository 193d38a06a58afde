#pragma once
// ConsistencyTerm: stay close to the plan the neighbours were told.
//
//   sum_q |S x_i(k+q|k) - S x_i(k+q|k-1)|^2   for q in `steps` (default 1 .. N)
//
// against the agent's own step-(k-1) broadcast (CostContext::own_previous_states),
// zero before its first decision. The neighbours planned around that prediction, so
// keeping near it keeps their assumptions true (a compatibility term as in Dunbar &
// Murray's DMPC).
#include <string>

#include "skein/framework/mpc/differentiable_term.hpp"
#include "skein/framework/mpc/position_selector.hpp"
#include "skein/framework/mpc/step_range.hpp"

namespace skein {

class ConsistencyTerm : public DifferentiableTerm<ConsistencyTerm> {
 public:
  ConsistencyTerm(std::string name, PositionSelector selector, StepRange steps = {});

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
    if (c.own_previous_states == nullptr) return zero(c);
    selector_.check(c.states.rows(), "consistency term");
    const Eigen::MatrixXd& previous = *c.own_previous_states;
    return with_point_size(selector_, [&](auto size) -> T {
      constexpr int D = decltype(size)::value;
      T sum = zero(c);
      const Eigen::Index end = std::min(steps_.end(c.states.cols()), previous.cols());
      for (Eigen::Index q = steps_.first; q < end; ++q) {
        sum +=
            squared_distance(select<D>(selector_, c.states, q), select<D>(selector_, previous, q));
      }
      return sum;
    });
  }

 private:
  std::string name_;
  PositionSelector selector_;
  StepRange steps_;
};

}  // namespace skein
