#include "skein/framework/mpc/plan_constraint.hpp"

#include "skein/framework/error.hpp"

namespace skein {

std::string PlanConstraint::label(int index, const Horizon&,
                                  std::span<const NeighbourPrediction>) const {
  return name() + " [" + std::to_string(index) + "]";
}

void PlanConstraint::values_dual(const DualCostContext<Dual>&, VectorX<Dual>&) const {
  throw Error("constraint '" + name() + "' offers no derivatives");
}

void PlanConstraint::values_dual(const DualCostContext<Dual2>&, VectorX<Dual2>&) const {
  throw Error("constraint '" + name() + "' offers no derivatives");
}

}  // namespace skein
