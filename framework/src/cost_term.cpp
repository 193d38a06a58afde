#include "skein/framework/mpc/cost_term.hpp"

#include "skein/framework/error.hpp"

namespace skein {

Dual CostTerm::value_dual(const DualCostContext<Dual>&) const {
  throw Error("cost term '" + name() + "' offers no derivatives");
}

Dual2 CostTerm::value_dual(const DualCostContext<Dual2>&) const {
  throw Error("cost term '" + name() + "' offers no derivatives");
}

}  // namespace skein
