#pragma once
// A cost term written the plain way, with a value and no derivatives, as a user's
// first term often is: what the gradient backends must refuse with a clear error and
// what a cost that mixes it with differentiable terms must report.
#include <string>

#include "skein/framework/mpc/cost.hpp"

namespace skein::testing {

class TermWithoutDerivatives final : public CostTerm {
 public:
  std::string name() const override { return "test.plain"; }
  std::string description() const override { return "no derivatives"; }
  double value(const CostContext& c) const override { return c.controls.squaredNorm(); }
};

}  // namespace skein::testing
