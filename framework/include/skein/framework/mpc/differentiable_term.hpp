#pragma once
// DifferentiableTerm: a cost term written once, as a template on the context, gets
// the plain value and both dual-number values from it.
//
//   class Effort final : public skein::DifferentiableTerm<Effort> {
//    public:
//     template <class Context>
//     typename Context::Scalar compute(const Context& c) const;
//     ...
//   };
//
// `compute` sees a CostContext (double) or a DualCostContext<Dual | Dual2>; `Base`
// lets a family of terms share an intermediate base class.
#include "skein/framework/mpc/cost_term.hpp"

namespace skein {

template <class Term, class Base = CostTerm>
class DifferentiableTerm : public Base {
 public:
  using Base::Base;

  bool differentiable() const final { return true; }
  double value(const CostContext& context) const final { return term().compute(context); }
  Dual value_dual(const DualCostContext<Dual>& context) const final {
    return term().compute(context);
  }
  Dual2 value_dual(const DualCostContext<Dual2>& context) const final {
    return term().compute(context);
  }

 private:
  const Term& term() const { return static_cast<const Term&>(*this); }
};

}  // namespace skein
