#pragma once
// unicycle.heading, the plugin's own cost term beside the core's reusable ones
// (formation_cost.cpp): a robot holding its slot should also face the way the formation
// travels.
//
//   sum_{q=1..N} (1 - cos(theta(k+q) - psi)),   psi the direction of the reference's
//                                               velocity (east when it stands still)
//
// Written once as a template on the context (skein::DifferentiableTerm): the same code
// gives the value for the evolutionary solvers and exact gradients and Hessians for the
// gradient ones; value_lanes gives the evolutionary solvers' batches in SIMD lanes.
#include <cmath>

#include <skein/framework/mpc/differentiable_term.hpp>

#include "unicycle.hpp"

namespace unicycle {

class HeadingTerm final : public skein::DifferentiableTerm<HeadingTerm> {
 public:
  explicit HeadingTerm(double direction_rad) : direction_rad_(direction_rad) {}
  std::string name() const override { return "unicycle.heading"; }
  std::string description() const override {
    return "sum over the horizon of 1 - cos(heading - the formation's direction of travel)";
  }

  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    using T = typename Context::Scalar;
    // Not `T sum = 0.0;`: a dual number's zero needs its derivatives' size (dual.hpp).
    T sum = skein::zero(c);
    for (Eigen::Index q = 1; q < c.states.cols(); ++q) {
      const T misalignment = c.states(Unicycle::heading, q) - direction_rad_;
      sum += 1.0 - skein::lanes::cos(misalignment);  // the lane version's cosine on double
    }
    return sum;
  }
  // The same sum for a block of candidates in SIMD lanes (unicycle_lanes.cpp).
  bool value_lanes(const skein::LaneCostContext& c, double* values) const override;

 private:
  double direction_rad_;
};

}  // namespace unicycle
