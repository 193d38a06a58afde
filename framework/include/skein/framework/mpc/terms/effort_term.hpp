#pragma once
// EffortTerm: the control effort of the plan.
//
//   sum_{q=0}^{N-1} sum_c w_c u_c(k+q|k)^2
//
// in the controls' own units, with w the per-component weights (empty: all 1, the
// squared norm of the control sequence).
#include <string>

#include "skein/framework/mpc/differentiable_term.hpp"

namespace skein {

class EffortTerm : public DifferentiableTerm<EffortTerm> {
 public:
  // Error unless every weight is finite and >= 0.
  explicit EffortTerm(std::string name, Eigen::VectorXd weights = {});

  std::string name() const override { return name_; }
  // Reads the agent's own plan only.
  NeighbourInterest neighbour_interest() const override { return NeighbourInterest::nobody(); }
  std::string description() const override;

  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    using T = typename Context::Scalar;
    // One order of summation, the decision's, on every scalar and in lanes (Eigen's
    // squaredNorm would sum in an order that depends on the data's alignment).
    const bool weighted = weights_.size() != 0;
    if (weighted && weights_.size() != c.controls.rows()) throw_size_mismatch(c.controls.rows());
    T sum = zero(c);
    for (Eigen::Index q = 0; q < c.controls.cols(); ++q) {
      for (Eigen::Index i = 0; i < c.controls.rows(); ++i) {
        const T square = c.controls(i, q) * c.controls(i, q);
        sum += weighted ? T(weights_[i] * square) : square;
      }
    }
    return sum;
  }
  // compute() in SIMD lanes (term_lanes.cpp).
  bool value_lanes(const LaneCostContext& c, double* values) const override;

 private:
  [[noreturn]] void throw_size_mismatch(Eigen::Index controls) const;

  std::string name_;
  Eigen::VectorXd weights_;
};

}  // namespace skein
