#include "formation_setup.hpp"

#include <algorithm>
#include <string>
#include <variant>

#include "mission_setup.hpp"
#include "skein/formation/formation_geometry.hpp"
#include "skein/formation/random_start.hpp"
#include "skein/framework/error.hpp"

namespace skein::formation {

namespace {

// Where the formation heads; an assembly run has none.
Eigen::Vector2d destination(const FormationKeys& keys, const ScenarioNode& problem) {
  if (!keys.destination_m) (void)problem["destination_m"];  // throws: missing required key
  return {(*keys.destination_m)[0], (*keys.destination_m)[1]};
}

// A relayed word of the leader is a DMPC period older per hop, so a timeout shorter
// than a period would call a leader lost that every wing but its neighbours still
// hears of; unset, the timeout is the default or one period, whichever is longer.
double leader_timeout_s(const FormationKeys& keys, const ScenarioNode& problem, const Phase& phase,
                        const Horizon& horizon) {
  if (problem.has("leader_timeout_s")) {
    const ScenarioNode node = problem["leader_timeout_s"];
    if (std::holds_alternative<Mission>(phase)) {
      node.fail("applies only without a mission: a mission's vehicles do not take over the lead");
    }
    if (keys.leader_timeout_s < horizon.dt_s) {
      node.fail("is " + number_text(keys.leader_timeout_s) +
                " s, shorter than one DMPC period (horizon.dt_s = " + number_text(horizon.dt_s) +
                " s): word of the leader relayed by another vehicle is a period old, so every "
                "round would look like a lost leader; give at least " +
                number_text(horizon.dt_s));
    }
  }
  return std::max(keys.leader_timeout_s, horizon.dt_s);
}

// The wings' offsets: explicit slots, or a named shape (assigned to random starts so as
// to minimise the summed squared distance).
std::vector<Eigen::Vector3d> wing_slots(const FormationShapeKeys& keys,
                                        const ScenarioNode& formation, bool listed,
                                        const Config& c) {
  const int wings = static_cast<int>(c.vehicles.size()) - 1;
  std::vector<Eigen::Vector3d> out;
  if (keys.slots) {
    if (formation.has("shape") || formation.has("spacing_m")) {
      formation.fail("give either 'slots' or 'shape' with 'spacing_m', not both");
    }
    if (static_cast<int>(keys.slots->size()) != wings) {
      formation["slots"].fail("has " + std::to_string(keys.slots->size()) + " slots for " +
                              std::to_string(wings) + " wings");
    }
    for (const auto& slot : *keys.slots) out.push_back(vector3(slot));
    return out;
  }
  if (!keys.shape) (void)formation["shape"];  // throws: missing required key
  const Shape shape = parse_shape(*keys.shape);
  if (!keys.spacing_m) (void)formation["spacing_m"];
  const auto generated = make_slots(shape, wings, *keys.spacing_m);
  if (listed) return generated;
  std::vector<Eigen::Vector3d> offsets;
  for (int w = 1; w <= wings; ++w) offsets.push_back(c.vehicles[w].start_m - c.vehicles[0].start_m);
  const auto slot_of = assign_slots(offsets, generated);
  for (int w = 0; w < wings; ++w) out.push_back(generated[slot_of[w]]);
  return out;
}

// The key a conflict with `key` is reported at: `key` where the file writes it, else
// `node` itself.
ScenarioNode key_or_node(const ScenarioNode& node, const char* key) {
  return node.has(key) ? node[key] : node;
}

// A mission hands over to DMPC at its altitude, less the climb tolerance on a line.
void check_handover_altitude(const MissionSettings& m, const ScenarioNode& problem, double floor_m,
                             const std::string& fix) {
  const bool line = m.assembly == AssemblyMode::line;
  const double handover_m = m.guidance.orbit.altitude_m - (line ? m.climb_tolerance_m : 0.0);
  if (handover_m < floor_m) {
    key_or_node(problem["mission"], "altitude_m")
        .fail("the mission hands over to DMPC at " + number_text(handover_m) +
              " m altitude, below the floor once airborne; " + fix);
  }
}

// Vehicles that fly DMPC from their start begin airborne.
void check_start_altitudes(const FormationKeys& keys, const ScenarioNode& problem, const Config& c,
                           const std::string& fix) {
  const double floor = c.min_altitude_m;
  if (keys.random_start) {
    const ScenarioNode node = problem["random_start"];
    if (keys.random_start->leader_start_m[2] < floor) {
      key_or_node(node, "leader_start_m")
          .fail("the leader starts at h = " + number_text(keys.random_start->leader_start_m[2]) +
                " m, below the floor once airborne; " + fix);
    }
    if (keys.random_start->h_m.min < floor) {
      key_or_node(node, "h_m")
          .fail("wings may start at h = " + number_text(keys.random_start->h_m.min) +
                " m, below the floor once airborne; " + fix);
    }
    return;
  }
  const ScenarioNode listed = problem["vehicles"];
  for (std::size_t i = 0; i < c.vehicles.size(); ++i) {
    const Vehicle& v = c.vehicles[i];
    if (v.start_m.z() < floor) {
      listed.at(i)["start_m"].fail("vehicle '" + v.name + "' starts airborne at h = " +
                                   number_text(v.start_m.z()) + " m, below the floor; " + fix);
    }
  }
}

// Every vehicle DMPC flies is airborne at or above the floor h_min: a start below it, or
// a mission that hands over below it, would leave the floor out of reach of the first
// plan. An assembly run flies no DMPC.
void check_altitudes(const FormationKeys& keys, const ScenarioNode& problem, const Config& c) {
  const std::string fix =
      "lower problem.min_altitude_m (" + number_text(c.min_altitude_m) + " m) or fly higher";
  std::visit(Overloaded{[&](const NoPhase&) { check_start_altitudes(keys, problem, c, fix); },
                        [](const Assembly&) {},
                        [&](const Mission& mission) {
                          check_handover_altitude(mission.settings, problem, c.min_altitude_m, fix);
                        }},
             c.phase);
}

// h_ref of the leader's altitude hold (unset: altitude free): where DMPC flight begins,
// at the leader's start or a mission's altitude, unless the file gives it.
std::optional<double> leader_altitude_m(const FormationKeys& keys, const ScenarioNode& problem,
                                        const Config& c) {
  if (!keys.leader_holds_altitude) {
    if (keys.leader_altitude_m) {
      problem["leader_altitude_m"].fail(
          "applies only when the leader holds its altitude (leader_holds_altitude: true)");
    }
    return std::nullopt;
  }
  const MissionSettings* mission = c.mission();
  const double altitude_m = keys.leader_altitude_m.value_or(
      mission ? mission->guidance.orbit.altitude_m : c.vehicles.front().start_m.z());
  if (altitude_m < c.min_altitude_m) {
    problem["leader_altitude_m"].fail("the leader would hold " + number_text(altitude_m) +
                                      " m, below problem.min_altitude_m (" +
                                      number_text(c.min_altitude_m) + " m)");
  }
  return altitude_m;
}

}  // namespace

Config make_config(const FormationKeys& keys, const ScenarioNode& problem,
                   const PluginContext& context) {
  Config c;
  c.phase = read_phase(keys, problem, context.horizon);
  const bool assembly = std::holds_alternative<Assembly>(c.phase);
  if (!assembly) c.destination_m = destination(keys, problem);
  c.collision_radius_m = keys.collision_radius_m;
  c.collision_as_constraint = keys.collision == "constraint";
  c.min_altitude_m = keys.min_altitude_m;
  c.formation_threshold_m = keys.formation_threshold_m;
  c.leader_timeout_s = leader_timeout_s(keys, problem, c.phase, context.horizon);
  c.vehicles = read_vehicles(keys, problem, context.seed, c.mission());
  if (assembly) return c;
  check_altitudes(keys, problem, c);
  c.leader_altitude_m = leader_altitude_m(keys, problem, c);
  const ScenarioNode formation = problem["formation"];  // throws: missing required key
  c.wing_slots_m = wing_slots(*keys.formation, formation, keys.vehicles.has_value(), c);
  if (c.mission()) complete_mission(problem["mission"], c, context);
  return c;
}

}  // namespace skein::formation
