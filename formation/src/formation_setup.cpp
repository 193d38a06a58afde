#include "formation_setup.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "formation_keys.hpp"
#include "leader_takeover.hpp"
#include "skein/formation/circle_controller.hpp"
#include "skein/formation/formation_constraints.hpp"
#include "skein/formation/formation_costs.hpp"
#include "skein/formation/formation_geometry.hpp"
#include "skein/formation/mission_controller.hpp"
#include "skein/formation/random_start.hpp"
#include "skein/framework/error.hpp"

namespace skein::formation {

namespace {

Eigen::Vector3d vector3(const std::array<double, 3>& values) {
  return {values[0], values[1], values[2]};
}
Eigen::Vector2d interval(const Interval& range) { return {range.min, range.max}; }

// The vehicle parameters on top of `vehicle`; `where` reports limits that do not fit
// together.
void apply_parameters(const VehicleParameterKeys& p, const ScenarioNode& where, Vehicle& vehicle) {
  vehicle.expected_speed_mps = p.expected_speed_mps;
  vehicle.speed_mps = p.speed_mps;
  VehicleLimits& l = vehicle.limits;
  l.min_speed_mps = p.min_speed_mps;
  l.max_speed_mps = p.max_speed_mps;
  l.max_acceleration_mps2 = p.max_acceleration_mps2;
  l.max_heading_rate_radps = p.max_heading_rate_dps * kDegree;
  l.max_flight_path_rate_radps = p.max_flight_path_rate_dps * kDegree;
  l.max_flight_path_angle_rad = p.max_flight_path_angle_deg * kDegree;
  try {
    l.validate();
  } catch (const InputError& error) {
    where.fail(error.what());
  }
}

void check_speed(const ScenarioNode& where, const Vehicle& v) {
  const double speed = v.speed_mps.value_or(v.expected_speed_mps);
  if (speed < v.limits.min_speed_mps || speed > v.limits.max_speed_mps) {
    where.fail("vehicle '" + v.name + "' starts at " + number_text(speed) +
               " m/s, outside its speed range [" + number_text(v.limits.min_speed_mps) + ", " +
               number_text(v.limits.max_speed_mps) + "]");
  }
}

// The orbit and its law, as assembly: and mission: share them.
CircleGuidanceSettings guidance_settings(const GuidanceKeys& keys, const OrbitKeys& orbit) {
  CircleGuidanceSettings g;
  g.orbit.centre_m = {orbit.centre_m[0], orbit.centre_m[1]};
  g.orbit.radius_m = orbit.radius_m;
  g.orbit.counter_clockwise = orbit.direction == "ccw";
  g.fixed_lambda_rad = keys.lambda.number;
  g.tolerance = keys.tolerance;
  g.period_s = keys.guidance_period_s;
  g.aim_ahead = keys.aim_ahead;
  g.altitude_lookahead_s = keys.altitude_lookahead_s;
  return g;
}

// When the fleet leaves the orbit (orbit_exit.hpp): one of exit_heading_tolerance_deg (a
// window round the bearing), exit_phase_deg (any window) and exit_phase: auto.
ExitRule exit_rule(const MissionKeys& keys, const ScenarioNode& node, MissionSettings& m) {
  const bool tolerance = node.has("exit_heading_tolerance_deg");
  const bool window = node.has("exit_phase_deg");
  const bool predicted = keys.exit_phase == "auto";
  if (int(tolerance) + int(window) + int(predicted) > 1) {
    const char* second = window ? "exit_phase_deg" : "exit_phase";
    node[second].fail(
        "give one of exit_heading_tolerance_deg, exit_phase_deg and exit_phase: auto; each "
        "says on its own when the fleet leaves the orbit");
  }
  if (predicted) return ExitRule::predicted;
  if (window) {
    const auto& ends = *keys.exit_phase_deg;
    if (ends[0] == ends[1]) {
      node["exit_phase_deg"].fail("[from, to] must differ (the window runs counter-clockwise "
                                  "from `from` to `to`); [-180, 180] is the whole circle");
    }
    for (const double end_deg : ends) {
      if (!(end_deg >= -180.0 && end_deg <= 180.0)) {
        node["exit_phase_deg"].fail("must be two angles in [-180, 180] deg, [from, to] "
                                    "counter-clockwise; got " + number_text(end_deg));
      }
    }
    m.exit_window = {ends[0] * kDegree, ends[1] * kDegree};
    return ExitRule::window;
  }
  if (tolerance && keys.exit_heading_tolerance_deg < 180.0) {
    const double t = keys.exit_heading_tolerance_deg * kDegree;
    m.exit_window = {-t, t};
    return ExitRule::window;
  }
  return ExitRule::when_ready;
}

// With the fleet known and the mission valid: an exit phase that means something (the
// destination well outside the orbit), a window the leader's heading cannot step over
// between two DMPC steps, and the predicted exit's fold table.
void prepare_exit(const ScenarioNode& node, Config& c, const Horizon& horizon,
                  double duration_s) {
  MissionSettings& m = *c.mission;
  if (m.assembly != AssemblyMode::circle) return;
  const Orbit& orbit = m.guidance.orbit;
  const bool by_phase = m.exit_rule != ExitRule::when_ready;
  const char* key = node.has("exit_phase_deg")              ? "exit_phase_deg"
                    : node.has("exit_heading_tolerance_deg") ? "exit_heading_tolerance_deg"
                                                              : "exit_phase";
  // The phase turns once a revolution only while the destination is outside the orbit,
  // and the bearing's own swing stays below the heading's while it is beyond 2 R.
  const double centre_to_destination_m = (m.destination_m - orbit.centre_m).norm();
  if (by_phase && !(centre_to_destination_m > 2.0 * orbit.radius_m)) {
    node[key].fail("an exit phase needs the destination more than 2 R (" +
                   number_text(2.0 * orbit.radius_m) + " m) from the orbit's centre; it is " +
                   number_text(centre_to_destination_m) +
                   " m: move problem.destination_m out or leave at once (no exit key)");
  }
  if (m.exit_rule == ExitRule::window) {
    // The fastest the leader's phase turns on the orbit: its heading at the spacing law's
    // upper speed (V_0 unless it has a vehicle ahead to close on), plus the bearing's
    // swing, at most R / (d - R) of the heading's.
    const Vehicle& leader = c.vehicles[0];
    const bool departs_first = departure_order(m.fleet).front() == 0;
    const double fastest_mps =
        departs_first ? leader.expected_speed_mps
                      : spacing_speed_range(m, leader.expected_speed_mps, leader.limits).upper_mps;
    const double bearing_factor =
        centre_to_destination_m / (centre_to_destination_m - orbit.radius_m);
    const double sweep_rad = fastest_mps / orbit.radius_m * bearing_factor * m.decision_period_s;
    if (window_width_rad(m.exit_window) < sweep_rad) {
      node[key].fail("the window is " + number_text(window_width_rad(m.exit_window) / kDegree) +
                     " deg wide, but the leader's exit phase turns up to " +
                     number_text(sweep_rad / kDegree) +
                     " deg between two DMPC steps on this orbit (its speed / R x horizon.dt_s, "
                     "and the bearing's swing), so the fleet could step over it every time "
                     "round; widen it to at least " + number_text(sweep_rad / kDegree) + " deg");
    }
  }
  std::vector<double> speeds;
  std::vector<VehicleLimits> limits;
  for (const Vehicle& v : c.vehicles) {
    speeds.push_back(v.expected_speed_mps);
    limits.push_back(v.limits);
  }
  m.fold = fold_model(m, speeds, limits, horizon.duration_s());
  // A fold longer than the run is never seen: the model need not fly further.
  m.fold.limit_s = std::min(m.fold.limit_s, duration_s);
  if (m.exit_rule == ExitRule::predicted) {
    m.predicted_folds = FoldTable(m.fold, kFoldTableSamples);
    if (!std::isfinite(m.predicted_folds.at(m.predicted_folds.best_phase_rad()))) {
      node[key].fail("the fold model does not bring the wings to their slots within the run (" +
                     number_text(m.fold.limit_s) +
                     " s) from any exit phase, so there is nothing to choose between; leave "
                     "at once (no exit key) or give exit_phase_deg");
    }
  }
}

// The mission block; the fleet and destination are filled in once the vehicles are read.
MissionSettings mission_settings(const MissionKeys& keys, const ScenarioNode& node,
                                 const Horizon& horizon) {
  MissionSettings m;
  m.assembly = keys.assembly == "circle" ? AssemblyMode::circle : AssemblyMode::line;
  if (m.assembly == AssemblyMode::line) {
    for (const char* key :
         {"orbit", "lambda", "tolerance", "aim_ahead", "spacing_m", "spacing_tolerance_m",
          "spacing_gain_per_s", "spacing_speed_band_mps", "exit_heading_tolerance_deg",
          "exit_phase_deg", "exit_phase"}) {
      if (node.has(key)) {
        node[key].fail(std::string("'") + key +
                       "' applies to circle assembly only; this mission's assembly is line");
      }
    }
  } else if (node.has("climb_tolerance_m")) {
    node["climb_tolerance_m"].fail(
        "'climb_tolerance_m' applies to line assembly only; this mission's assembly is circle");
  }
  m.guidance = guidance_settings(keys.guidance, keys.orbit);
  m.guidance.orbit.altitude_m = keys.altitude_m;
  if (!steps_per_period(horizon.dt_s, m.guidance.period_s)) {
    const std::string message = "the DMPC period (horizon.dt_s = " + number_text(horizon.dt_s) +
                                " s) must be a whole multiple of the guidance period (" +
                                number_text(m.guidance.period_s) + " s)";
    if (node.has("guidance_period_s")) node["guidance_period_s"].fail(message);
    node.fail(message);
  }
  m.rotation_speed_mps = keys.rotation_speed_mps;
  m.climb_tolerance_m = keys.climb_tolerance_m;
  m.spacing_m = keys.spacing_m;
  m.spacing_tolerance_m = keys.spacing_tolerance_m;
  m.spacing_gain_per_s = keys.spacing_gain_per_s;
  m.spacing_speed_band_mps = keys.spacing_speed_band_mps;
  m.decision_period_s = horizon.dt_s;
  m.exit_rule = exit_rule(keys, node, m);
  m.stable.tolerance_m = keys.stable_tolerance_m;
  m.stable.hold_s = keys.stable_hold_s;
  return m;
}

// A listed vehicle, with the checks a mission adds.
Vehicle listed_vehicle(const VehicleKeys& keys, std::size_t index, const ScenarioNode& node,
                       const Config& c) {
  Vehicle v;
  v.name = keys.name.value_or("uav" + std::to_string(index + 1));
  v.start_m = vector3(keys.start_m);
  v.heading_rad = keys.heading_deg * kDegree;
  apply_parameters(keys.parameters, node, v);
  if (c.mission) {
    // Every vehicle waits on the runway, at rest, for its departure.
    if (node.has("speed_mps")) {
      node["speed_mps"].fail("a mission's vehicles start at rest on the runway");
    }
    if (v.limits.min_speed_mps > 0.0) {
      node.fail("vehicle '" + v.name +
                "' has a stall speed, but a mission's vehicles start at rest (min_speed_mps "
                "must be 0)");
    }
    if (v.limits.max_speed_mps < c.mission->rotation_speed_mps) {
      node.fail("vehicle '" + v.name + "' cannot reach the rotation speed " +
                number_text(c.mission->rotation_speed_mps) + " m/s");
    }
    if (v.expected_speed_mps > v.limits.max_speed_mps) {
      node.fail("vehicle '" + v.name + "' expects " + number_text(v.expected_speed_mps) +
                " m/s, above its max_speed_mps " + number_text(v.limits.max_speed_mps));
    }
    v.speed_mps = 0.0;
    v.departure_s = keys.departure_s;
  } else if (node.has("departure_s")) {
    node["departure_s"].fail("applies only to a mission (problem.mission)");
  }
  check_speed(node, v);
  return v;
}

// The leader at leader_start_m and the wings drawn in the box, seeded by the scenario.
void add_random_vehicles(const RandomStartKeys& keys, const Vehicle& defaults,
                         const ScenarioNode& node, std::uint64_t seed, Config& c) {
  RandomStartBox box;
  box.x_m = interval(keys.x_m);
  box.y_m = interval(keys.y_m);
  box.h_m = interval(keys.h_m);
  box.heading_rad = interval(keys.heading_deg) * kDegree;
  box.min_separation_m = keys.min_separation_m;
  const Eigen::Vector3d leader = vector3(keys.leader_start_m);
  Vehicle lead = defaults;
  lead.name = "uav1";
  lead.start_m = leader;
  c.vehicles.push_back(lead);
  std::vector<StartPose> poses;
  try {
    poses = random_starts(static_cast<int>(keys.count) - 1, box, {leader}, seed);
  } catch (const InputError& error) {
    node.fail(error.what());
  }
  for (std::size_t i = 0; i < poses.size(); ++i) {
    Vehicle v = defaults;
    v.name = "uav" + std::to_string(i + 2);
    v.start_m = poses[i].position_m;
    v.heading_rad = poses[i].heading_rad;
    c.vehicles.push_back(v);
  }
  for (const auto& v : c.vehicles) check_speed(node, v);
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

// Every vehicle DMPC flies is airborne at or above the floor h_min: a start below it, or
// a mission that hands over below it, would leave the floor out of reach of the first
// plan.
void check_altitudes(const FormationKeys& keys, const ScenarioNode& problem, const Config& c) {
  const double floor = c.min_altitude_m;
  const std::string fix =
      "lower problem.min_altitude_m (" + number_text(floor) + " m) or fly higher";
  if (c.mission) {
    const MissionSettings& m = *c.mission;
    const bool line = m.assembly == AssemblyMode::line;
    const double handover_m = m.guidance.orbit.altitude_m - (line ? m.climb_tolerance_m : 0.0);
    if (handover_m < floor) {
      key_or_node(problem["mission"], "altitude_m")
          .fail("the mission hands over to DMPC at " + number_text(handover_m) +
                " m altitude, below the floor once airborne; " + fix);
    }
    return;
  }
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

}  // namespace

Config make_config(const FormationKeys& keys, const ScenarioNode& problem,
                   const PluginContext& context) {
  Config c;
  if (keys.mission) {
    if (keys.assembly) {
      problem["assembly"].fail(
          "give either 'assembly' (every vehicle on the orbit for the whole run) or "
          "'mission' (take-off, assembly and reconfiguration; its orbit is mission.orbit)");
    }
    c.mission = mission_settings(*keys.mission, problem["mission"], context.horizon);
  }
  if (keys.assembly) {
    c.assembly = guidance_settings(keys.assembly->guidance, keys.assembly->orbit.orbit);
    c.assembly->orbit.altitude_m = keys.assembly->orbit.altitude_m;
    for (const char* key : {"formation", "destination_m", "collision", "leader_holds_altitude",
                            "leader_altitude_m", "leader_timeout_s"}) {
      if (problem.has(key)) {
        problem[key].fail(std::string("'") + key +
                          "' does not apply with 'assembly': every vehicle flies circle "
                          "guidance for the whole run; use 'mission' to take off, assemble "
                          "and reconfigure");
      }
    }
  } else {
    if (!keys.destination_m) (void)problem["destination_m"];  // throws: missing required key
    c.destination_m = {(*keys.destination_m)[0], (*keys.destination_m)[1]};
  }
  c.collision_radius_m = keys.collision_radius_m;
  c.collision_as_constraint = keys.collision == "constraint";
  c.min_altitude_m = keys.min_altitude_m;
  c.formation_threshold_m = keys.formation_threshold_m;
  // A relayed word of the leader is a DMPC period older per hop, so a timeout shorter
  // than a period would call a leader lost that every wing but its neighbours still
  // hears of; unset, the timeout is the default or one period, whichever is longer.
  c.leader_timeout_s = std::max(keys.leader_timeout_s, context.horizon.dt_s);
  if (problem.has("leader_timeout_s")) {
    const ScenarioNode node = problem["leader_timeout_s"];
    if (keys.mission) {
      node.fail("applies only without a mission: a mission's vehicles do not take over the lead");
    }
    if (keys.leader_timeout_s < context.horizon.dt_s) {
      node.fail(
          "is " + number_text(keys.leader_timeout_s) +
          " s, shorter than one DMPC period (horizon.dt_s = " + number_text(context.horizon.dt_s) +
          " s): word of the leader relayed by another vehicle is a period old, so every "
          "round would look like a lost leader; give at least " +
          number_text(context.horizon.dt_s));
    }
  }

  Vehicle defaults;
  if (const auto node = problem.find("vehicle_defaults")) {
    apply_parameters(keys.vehicle_defaults, *node, defaults);
  }

  if (keys.vehicles.has_value() == keys.random_start.has_value()) {
    problem.fail("give exactly one of 'vehicles' (a list) and 'random_start'");
  }
  if (keys.mission && keys.random_start) {
    problem["random_start"].fail(
        "a mission takes off from listed departure points; give 'vehicles'");
  }
  if (keys.vehicles) {
    const ScenarioNode listed = problem["vehicles"];
    for (std::size_t i = 0; i < keys.vehicles->size(); ++i) {
      c.vehicles.push_back(listed_vehicle((*keys.vehicles)[i], i, listed.at(i), c));
    }
  } else {
    add_random_vehicles(*keys.random_start, defaults, problem["random_start"], context.seed, c);
  }

  if (c.assembly) return c;
  check_altitudes(keys, problem, c);
  if (keys.leader_holds_altitude) {
    // h_ref: where DMPC flight begins, at the leader's start or a mission's altitude.
    c.leader_altitude_m = keys.leader_altitude_m.value_or(
        c.mission ? c.mission->guidance.orbit.altitude_m : c.vehicles.front().start_m.z());
    if (*c.leader_altitude_m < c.min_altitude_m) {
      problem["leader_altitude_m"].fail(
          "the leader would hold " + number_text(*c.leader_altitude_m) +
          " m, below problem.min_altitude_m (" + number_text(c.min_altitude_m) + " m)");
    }
  } else if (keys.leader_altitude_m) {
    problem["leader_altitude_m"].fail(
        "applies only when the leader holds its altitude (leader_holds_altitude: true)");
  }
  const ScenarioNode formation = problem["formation"];
  c.wing_slots_m = wing_slots(*keys.formation, formation, keys.vehicles.has_value(), c);
  if (c.mission) {
    c.mission->destination_m = c.destination_m;
    for (std::size_t i = 0; i < c.vehicles.size(); ++i) {
      FleetMember member;
      member.agent_id = static_cast<int>(i);
      member.departure_s = c.vehicles[i].departure_s;
      if (i > 0) member.slot_m = c.wing_slots_m[i - 1];
      c.mission->fleet.push_back(member);
    }
    try {
      c.mission->validate();
    } catch (const InputError& error) {
      problem["mission"].fail(error.what());
    }
    prepare_exit(problem["mission"], c, context.horizon, context.duration_s);
  }
  return c;
}

namespace {

// The terms every vehicle carries.
std::shared_ptr<Cost> shared_cost(const Config& c, const Vehicle& v) {
  auto cost = std::make_shared<Cost>();
  cost->add(std::make_shared<EffortTerm>(), 10.0);                     // beta
  cost->add(std::make_shared<HeadingTerm>(c.destination_m), 50.0);     // r
  cost->add(std::make_shared<SpeedTerm>(v.expected_speed_mps), 50.0);  // h
  // With collision: constraint, formation.separation replaces the penalty.
  if (!c.collision_as_constraint) {
    cost->add(std::make_shared<CollisionTerm>(c.collision_radius_m), 1.0e4);  // eta
  }
  return cost;
}

}  // namespace

// w_h = 1 per m^2. Evolutionary backends sample flight-path rates across their range,
// which moves h by metres within a plan; a heavier weight lets that term drown the
// heading term (r = 50 per rad^2) and the leader's heading wanders, swinging slots a
// kilometre behind it. On table7-40 (pre-dmpc-de) w_h = 10, 1, 0.1 held the leader within
// 60 +-1, +-2, +-5 m with heading spans of 0.50, 0.41, 0.17 rad (docs/formation.md).
constexpr double kAltitudeHoldWeight = 1.0;

std::shared_ptr<Cost> leader_cost(const Config& c, const Vehicle& v) {
  auto cost = shared_cost(c, v);
  if (c.leader_altitude_m) {
    cost->add(std::make_shared<AltitudeHoldTerm>(*c.leader_altitude_m), kAltitudeHoldWeight);
  }
  return cost;
}

// Weights: Table 5 (alpha, beta, r, h = 100, 10, 50, 50), eta = 1e4 (a reading).
std::shared_ptr<Cost> wing_cost(const Config& c, const Vehicle& v, const Eigen::Vector3d& slot_m,
                                int leader_id) {
  auto cost = std::make_shared<Cost>();
  cost->add(std::make_shared<TerminalSlotTerm>(leader_id, slot_m), 1.0);
  cost->add(std::make_shared<SlotTrackingTerm>(leader_id, slot_m), 100.0);  // alpha
  const auto shared = shared_cost(c, v);
  for (const auto& entry : shared->entries()) cost->add(entry.term, entry.weight);
  return cost;
}

std::vector<AgentSetup> make_agents(const Config& config,
                                    const std::shared_ptr<const MissionSettings>& mission) {
  std::vector<AgentSetup> out;
  // Filled with each agent's cost as the scenario leaves it, when its controller is made.
  std::shared_ptr<TakeoverCosts> takeover;
  if (!config.assembly && !mission) {
    takeover = std::make_shared<TakeoverCosts>(std::make_shared<const Config>(config));
  }
  for (std::size_t i = 0; i < config.vehicles.size(); ++i) {
    const Vehicle& v = config.vehicles[i];
    Eigen::VectorXd state(6);
    state << v.start_m, v.speed_mps.value_or(v.expected_speed_mps), v.heading_rad, 0.0;
    auto vehicle = std::make_shared<FixedWing>(v.limits);
    AgentSetup agent;
    agent.name = v.name;
    agent.dynamics = vehicle;
    agent.initial_state = state;
    if (config.assembly) {
      agent.role = "orbiter";
      CircleGuidanceSettings guidance = *config.assembly;
      guidance.expected_speed_mps = v.expected_speed_mps;
      agent.controller = [vehicle, guidance](std::unique_ptr<MpcController>) {
        return std::unique_ptr<Controller>(
            std::make_unique<CircleController>(vehicle, CircleGuidance(guidance)));
      };
      out.push_back(std::move(agent));
      continue;
    }
    agent.role = i == 0 ? "leader" : "wing";
    agent.cost = i == 0 ? leader_cost(config, v) : wing_cost(config, v, config.wing_slots_m[i - 1]);
    if (config.collision_as_constraint) {
      agent.constraints.push_back(separation_constraint(config.collision_radius_m));
      agent.constraints.push_back(floor_constraint(config.floor_m(i)));
    }
    if (mission) {
      const MissionController::Vehicle flying{static_cast<int>(i), v.expected_speed_mps,
                                              v.heading_rad};
      agent.controller = [vehicle, mission, flying](std::unique_ptr<MpcController> mpc) {
        return std::unique_ptr<Controller>(
            std::make_unique<MissionController>(vehicle, mission, flying, std::move(mpc)));
      };
    }
    if (takeover) {
      // ScenarioRun applies the scenario's `costs:` to agent.cost before it makes the
      // controllers; the swapped costs copy those settings from it.
      const int self = static_cast<int>(i);
      std::shared_ptr<const Cost> applied = agent.cost;
      agent.controller = [takeover, self, applied](std::unique_ptr<MpcController> mpc) {
        takeover->set_applied(self, applied);
        return std::unique_ptr<Controller>(
            std::make_unique<LeaderTakeover>(self, takeover, std::move(mpc)));
      };
    }
    out.push_back(std::move(agent));
  }
  return out;
}

}  // namespace skein::formation
