#pragma once
// The collision rule of eq. 3-8 as hard constraints, for `collision: constraint`:
//
//   formation.separation   2D - ||p_i(k+q|k) - p_j(k+q|k-1)|| <= 0
//                          for every neighbour j heard and q = 1 .. N
//
// The penalty form (formation.collision, formation_costs.hpp) charges eta per metre of
// intrusion inside 2D at q = 0 .. N-2; the constraint forbids any intrusion at every
// step the plan moves (q = 0 is the current state, which no plan can change).
#include <string>

#include "skein/framework/differentiable_constraint.hpp"
#include "skein/framework/dual.hpp"

namespace skein::formation {

class SeparationConstraint final : public DifferentiableConstraint<SeparationConstraint> {
 public:
  explicit SeparationConstraint(double collision_radius_m)
      : collision_radius_m_(collision_radius_m) {}

  std::string name() const override { return "formation.separation"; }
  std::string description() const override {
    return "d_ij >= 2D to every neighbour's k-1 prediction at q = 1..N (eq. 3-8 as constraints)";
  }
  int count(const Horizon& horizon,
            std::span<const NeighbourPrediction> neighbours) const override {
    return horizon.steps * static_cast<int>(neighbours.size());
  }
  // One millimetre: far below anything the formation metrics resolve.
  double tolerance() const override { return 1e-3; }
  std::string label(int index, const Horizon& horizon,
                    std::span<const NeighbourPrediction> neighbours) const override {
    const auto& other = neighbours[static_cast<std::size_t>(index / horizon.steps)];
    return "separation from agent " + std::to_string(other.agent_id) + " at k+" +
           std::to_string(index % horizon.steps + 1);
  }

  // out[j * N + (q - 1)] for neighbour j and step q.
  template <class Context, class Out>
  void compute(const Context& c, Out& out) const {
    const double reach = 2.0 * collision_radius_m_;
    const Eigen::Index steps = c.horizon.steps;
    for (std::size_t j = 0; j < c.neighbours.size(); ++j) {
      const auto& other = c.neighbours[j];
      for (Eigen::Index q = 1; q <= steps; ++q) {
        out[static_cast<Eigen::Index>(j) * steps + q - 1] =
            reach - distance(c.states.col(q).template head<3>(), other.positions_m.col(q));
      }
    }
  }

 private:
  double collision_radius_m_;  // D
};

}  // namespace skein::formation
