#pragma once
// FloorConstraint: the ground as an obstacle. The vertical coordinate z of the agent's
// plan stays at or above a floor, as hard constraints for backends that take them
// (plan_constraint.hpp):
//
//   floor_m - z(k+q|k) <= 0   for q in `steps` (default 1 .. N)
//
// z is the one state component the selector picks: a world-frame height in metres,
// positive up (the altitude h of a fixed-wing model). q = 0 is the current state, which
// no plan can change, so the default range starts at 1; z(k+1) often depends on the
// current state alone (h' = h + V sin(gamma) dt), and its constraint then only reports.
// Value q - first belongs to step q. The floor is plain data (floor_m(), vertical()), so
// that code checking committed plans tick by tick can read it without a context.
#include <string>

#include "skein/framework/mpc/differentiable_constraint.hpp"
#include "skein/framework/mpc/position_selector.hpp"
#include "skein/framework/mpc/step_range.hpp"

namespace skein {

class FloorConstraint final : public DifferentiableConstraint<FloorConstraint> {
 public:
  struct Settings {
    double floor_m = 0.0;  // the least height allowed
    StepRange steps{};
    double tolerance_m = 1e-3;  // the violation an answer may keep
  };

  // Error unless the selector picks exactly one component, the floor is finite and the
  // tolerance positive.
  FloorConstraint(std::string name, PositionSelector vertical, Settings settings);

  std::string name() const override { return name_; }
  std::string description() const override;
  int count(const Horizon& horizon, std::span<const NeighbourPrediction>) const override {
    return step_count(horizon);
  }
  double tolerance() const override { return settings_.tolerance_m; }
  // "floor at k+2"
  std::string label(int index, const Horizon& horizon,
                    std::span<const NeighbourPrediction> neighbours) const override;

  double floor_m() const { return settings_.floor_m; }
  int vertical() const { return vertical_[0]; }  // the state component read as z
  const Settings& settings() const { return settings_; }

  // compute() in SIMD lanes (constraint_lanes.cpp).
  bool values_lanes(const LaneCostContext& c, double* out) const override;

  template <class Context, class Out>
  void compute(const Context& c, Out& out) const {
    vertical_.check(c.states.rows(), "floor constraint");
    const int z = vertical_[0];
    const Eigen::Index end = settings_.steps.end(c.states.cols());
    for (Eigen::Index q = settings_.steps.first; q < end; ++q) {
      out[q - settings_.steps.first] = settings_.floor_m - c.states(z, q);
    }
  }

 private:
  int step_count(const Horizon& horizon) const {
    const Eigen::Index end = settings_.steps.end(horizon.steps + 1);
    return static_cast<int>(std::max<Eigen::Index>(0, end - settings_.steps.first));
  }

  std::string name_;
  PositionSelector vertical_;
  Settings settings_;
};

}  // namespace skein
