#pragma once
// What a leader or a wing's DMPC problem minimises (eq. 3-10) and the constraints it
// keeps: the terms of formation_costs.hpp with Table 5's weights.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "formation_config.hpp"
#include "skein/scenario/plugin.hpp"

namespace skein::formation {

// Table 5's weights, and eta (a reading: the paper gives none).
inline constexpr double kTerminalSlotWeight = 1.0;
inline constexpr double kSlotTrackingWeight = 100.0;  // alpha
inline constexpr double kEffortWeight = 10.0;         // beta
inline constexpr double kHeadingWeight = 50.0;        // r
inline constexpr double kSpeedWeight = 50.0;          // h
inline constexpr double kCollisionWeight = 1.0e4;     // eta

// w_h = 1 per m^2. Evolutionary backends sample flight-path rates across their range,
// which moves h by metres within a plan; a heavier weight lets that term drown the
// heading term (r, kHeadingWeight per rad^2) and the leader's heading wanders, swinging
// slots a kilometre behind it. On table7-40 (pre-dmpc-de) w_h = 10, 1, 0.1 held the
// leader within 60 +-1, +-2, +-5 m with heading spans of 0.50, 0.41, 0.17 rad
// (docs/formation.md).
inline constexpr double kAltitudeHoldWeight = 1.0;

std::shared_ptr<Cost> leader_cost(const Config& config, const Vehicle& vehicle);
// The slot terms find the slot around vehicle `leader_id`'s prediction (0: the original
// leader; another after a takeover).
std::shared_ptr<Cost> wing_cost(const Config& config, const Vehicle& vehicle,
                                const Eigen::Vector3d& slot_m, int leader_id = 0);

// The hard constraints of vehicle `agent`'s problem: with collision: constraint, the
// separation and the altitude floor; else none.
std::vector<std::shared_ptr<const PlanConstraint>> agent_constraints(const Config& config,
                                                                     std::size_t agent);

}  // namespace skein::formation
