#pragma once
// PlanConstraint: a named family of inequality constraints c <= 0 on an agent's
// candidate plan, evaluated on the same context as the cost terms (cost_term.hpp).
//
// A cost term penalises what a plan should avoid; a constraint forbids it, for the
// backends that can take constraints (SolverCapabilities::handles_constraints). The
// agent's MpcProblem stacks the families' values into its constraint vector.
#include <span>
#include <string>

#include <Eigen/Core>

#include "skein/framework/mpc/cost_term.hpp"

namespace skein {

class PlanConstraint {
 public:
  virtual ~PlanConstraint() = default;
  // Dotted, plugin-qualified name ("formation.separation").
  virtual std::string name() const = 0;
  virtual std::string description() const = 0;
  // How many constraints the family sets on a problem with this horizon and these
  // neighbours; may be 0.
  virtual int count(const Horizon& horizon,
                    std::span<const NeighbourPrediction> neighbours) const = 0;
  // Writes count() values, each to be kept <= 0. Must be const and thread-safe.
  virtual void values(const CostContext& context, Eigen::Ref<Eigen::VectorXd> out) const = 0;
  // The largest violation an answer may keep, in the family's units.
  virtual double tolerance() const { return 1e-6; }
  // Which constraint `index` (0 <= index < count()) is, for messages.
  virtual std::string label(int index, const Horizon& horizon,
                            std::span<const NeighbourPrediction> neighbours) const;

  // Exact derivatives, as for cost terms: families written once as a template get all
  // three from DifferentiableConstraint (differentiable_constraint.hpp). `out` has
  // count() entries on entry.
  // Which neighbours the family reads (neighbour_interest.hpp); by default every one.
  // Constraints of neighbours left out are gone from the vector, not just satisfied, so
  // a family declares less only if its count() and values() would not change.
  virtual NeighbourInterest neighbour_interest() const { return NeighbourInterest::everyone(); }
  // Every candidate of a block at once (one SIMD lane each, lane_block.hpp): value c of
  // lane l into out[c * lanes + l], count() values a lane. false (the default): no lane
  // version, and each lane's plan is evaluated by values(). A lane version must give
  // values()'s bits in every lane on every dispatch target.
  virtual bool values_lanes(const LaneCostContext& /*context*/, double* /*out*/) const {
    return false;
  }
  virtual bool differentiable() const { return false; }
  virtual void values_dual(const DualCostContext<Dual>& context, VectorX<Dual>& out) const;
  virtual void values_dual(const DualCostContext<Dual2>& context, VectorX<Dual2>& out) const;
};

}  // namespace skein
