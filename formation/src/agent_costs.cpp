#include "agent_costs.hpp"

#include "skein/formation/formation_constraints.hpp"
#include "skein/formation/formation_costs.hpp"

namespace skein::formation {

namespace {

// The terms every vehicle carries.
std::shared_ptr<Cost> shared_cost(const Config& c, const Vehicle& v) {
  auto cost = std::make_shared<Cost>();
  cost->add(std::make_shared<EffortTerm>(), kEffortWeight);
  cost->add(std::make_shared<HeadingTerm>(c.destination_m), kHeadingWeight);
  cost->add(std::make_shared<SpeedTerm>(v.expected_speed_mps), kSpeedWeight);
  // With collision: constraint, formation.separation replaces the penalty.
  if (!c.collision_as_constraint) {
    cost->add(std::make_shared<CollisionTerm>(c.collision_radius_m), kCollisionWeight);
  }
  return cost;
}

}  // namespace

std::shared_ptr<Cost> leader_cost(const Config& c, const Vehicle& v) {
  auto cost = shared_cost(c, v);
  if (c.leader_altitude_m) {
    cost->add(std::make_shared<AltitudeHoldTerm>(*c.leader_altitude_m), kAltitudeHoldWeight);
  }
  return cost;
}

std::shared_ptr<Cost> wing_cost(const Config& c, const Vehicle& v, const Eigen::Vector3d& slot_m,
                                int leader_id) {
  auto cost = std::make_shared<Cost>();
  cost->add(std::make_shared<TerminalSlotTerm>(leader_id, slot_m), kTerminalSlotWeight);
  cost->add(std::make_shared<SlotTrackingTerm>(leader_id, slot_m), kSlotTrackingWeight);
  const auto shared = shared_cost(c, v);
  for (const auto& entry : shared->entries()) cost->add(entry.term, entry.weight);
  return cost;
}

std::vector<std::shared_ptr<const PlanConstraint>> agent_constraints(const Config& config,
                                                                     std::size_t agent) {
  if (!config.collision_as_constraint) return {};
  return {separation_constraint(config.collision_radius_m),
          floor_constraint(config.floor_m(agent))};
}

}  // namespace skein::formation
