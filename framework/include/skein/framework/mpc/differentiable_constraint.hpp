#pragma once
// DifferentiableConstraint: a constraint family written once, as a template on the
// context and the output vector, gets the plain values and both dual-number values.
//
//   class Separation final : public skein::DifferentiableConstraint<Separation> {
//    public:
//     template <class Context, class Out>
//     void compute(const Context& c, Out& out) const;  // out[i] = c_i, to keep <= 0
//     ...
//   };
#include "skein/framework/mpc/plan_constraint.hpp"

namespace skein {

template <class Family>
class DifferentiableConstraint : public PlanConstraint {
 public:
  bool differentiable() const final { return true; }
  void values(const CostContext& context, Eigen::Ref<Eigen::VectorXd> out) const final {
    family().compute(context, out);
  }
  void values_dual(const DualCostContext<Dual>& context, VectorX<Dual>& out) const final {
    family().compute(context, out);
  }
  void values_dual(const DualCostContext<Dual2>& context, VectorX<Dual2>& out) const final {
    family().compute(context, out);
  }

 private:
  const Family& family() const { return static_cast<const Family&>(*this); }
};

}  // namespace skein
