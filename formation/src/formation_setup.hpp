#pragma once
// The formation plugin's settings, made from its declared keys (formation_keys.hpp) with
// the checks that relate several keys, and the agents they set up: dynamics, costs
// (eq. 3-10) and controllers.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "formation_keys.hpp"
#include "skein/formation/circle_guidance.hpp"
#include "skein/formation/fixed_wing.hpp"
#include "skein/formation/formation_constraints.hpp"
#include "skein/formation/mission.hpp"
#include "skein/scenario/plugin.hpp"

namespace skein::formation {

struct FormationKeys;

struct Vehicle {
  std::string name;
  Eigen::Vector3d start_m = Eigen::Vector3d::Zero();
  double heading_rad = 0.0;
  double expected_speed_mps = 80.0;
  std::optional<double> speed_mps;
  double departure_s = 0.0;  // mission only
  VehicleLimits limits;
};

struct Config {
  // With `assembly`, every vehicle flies CTFAP circle guidance for the whole run.
  std::optional<CircleGuidanceSettings> assembly;
  // With `mission`, every vehicle takes off, assembles and reconfigures (mission.hpp).
  std::optional<MissionSettings> mission;
  Eigen::Vector2d destination_m = Eigen::Vector2d::Zero();
  double collision_radius_m = 5.0;
  bool collision_as_constraint = false;
  // h_min: the least altitude above ground once airborne (problem.min_altitude_m).
  double min_altitude_m = kDefaultMinAltitudeM;
  // h_ref of the leader's formation.altitude_hold; unset: altitude free, as in eq. 3-10.
  std::optional<double> leader_altitude_m;
  double formation_threshold_m = 30.0;
  // A vehicle that has heard no word of the leader, directly or relayed, for longer than
  // this takes part in a takeover (leader_takeover.hpp; problem.leader_timeout_s).
  double leader_timeout_s = kDefaultLeaderTimeoutS;
  std::vector<Vehicle> vehicles;              // [0] is the leader
  std::vector<Eigen::Vector3d> wing_slots_m;  // offset of wing i at [i - 1]

  // The altitude floor of vehicle `agent` (0 is the leader) in metres once it is
  // airborne: the same h_min for every vehicle today. What a safety layer keeps every
  // vehicle's committed plan above; with collision: constraint it is also each DMPC
  // problem's formation.floor.
  double floor_m(std::size_t /*agent*/) const { return min_altitude_m; }
};

// Throws InputError naming the file, line and key of any bad or conflicting entry;
// `keys` was read from `problem`.
Config make_config(const FormationKeys& keys, const ScenarioNode& problem,
                   const PluginContext& context);

std::shared_ptr<Cost> leader_cost(const Config& config, const Vehicle& vehicle);
// The slot terms find the slot around vehicle `leader_id`'s prediction (0: the original
// leader; another after a takeover).
std::shared_ptr<Cost> wing_cost(const Config& config, const Vehicle& vehicle,
                                const Eigen::Vector3d& slot_m, int leader_id = 0);

// One AgentSetup per vehicle; a mission's controllers share `mission`. Without a mission
// or assembly, every vehicle's MPC controller flies inside a LeaderTakeover.
std::vector<AgentSetup> make_agents(const Config& config,
                                    const std::shared_ptr<const MissionSettings>& mission);

}  // namespace skein::formation
