#pragma once
// The formation plugin's settings, made from its declared keys (formation_keys.hpp) by
// make_config (formation_setup.hpp) with the checks that relate several keys.
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "formation_keys.hpp"
#include "skein/formation/circle_guidance.hpp"
#include "skein/formation/fixed_wing.hpp"
#include "skein/formation/formation_constraints.hpp"
#include "skein/formation/mission.hpp"

namespace skein::formation {

struct Vehicle {
  std::string name;
  Eigen::Vector3d start_m = Eigen::Vector3d::Zero();
  double heading_rad = 0.0;
  double expected_speed_mps = kDefaultExpectedSpeedMps;
  std::optional<double> speed_mps;
  double departure_s = 0.0;  // mission only
  VehicleLimits limits;
};

// What the vehicles fly besides (or instead of) DMPC formation flight. A run is exactly
// one of these; `problem.assembly` and `problem.mission` are refused together.
//
// No phase: every vehicle flies DMPC from its start, and a lost leader is taken over
// (leader_takeover.hpp).
struct NoPhase {};
// Every vehicle flies CTFAP circle guidance for the whole run (no DMPC).
struct Assembly {
  CircleGuidanceSettings guidance;
};
// Every vehicle takes off, assembles and reconfigures (mission.hpp).
struct Mission {
  MissionSettings settings;
};
using Phase = std::variant<NoPhase, Assembly, Mission>;

// One callable from several lambdas, for std::visit on a Phase.
template <class... Alternatives>
struct Overloaded : Alternatives... {
  using Alternatives::operator()...;
};
template <class... Alternatives>
Overloaded(Alternatives...) -> Overloaded<Alternatives...>;

struct Config {
  Phase phase;
  Eigen::Vector2d destination_m = Eigen::Vector2d::Zero();
  double collision_radius_m = kDefaultCollisionRadiusM;
  bool collision_as_constraint = false;
  // h_min: the least altitude above ground once airborne (problem.min_altitude_m).
  double min_altitude_m = kDefaultMinAltitudeM;
  // h_ref of the leader's formation.altitude_hold; unset: altitude free, as in eq. 3-10.
  std::optional<double> leader_altitude_m;
  double formation_threshold_m = kDefaultFormationThresholdM;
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

  // The mission's settings; null unless the phase is a Mission.
  const MissionSettings* mission() const {
    const auto* mission = std::get_if<Mission>(&phase);
    return mission ? &mission->settings : nullptr;
  }
  MissionSettings* mission() {
    auto* mission = std::get_if<Mission>(&phase);
    return mission ? &mission->settings : nullptr;
  }
};

}  // namespace skein::formation
