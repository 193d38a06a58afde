#include "mission_setup.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "skein/formation/orbit_exit.hpp"
#include "skein/framework/error.hpp"

namespace skein::formation {

namespace {

// An exit phase turns once a revolution only while the destination is outside the orbit,
// and the bearing's own swing stays below the heading's while it is beyond this many
// radii from the centre.
constexpr double kExitDestinationRadii = 2.0;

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

// The window an exit_phase_deg of [from, to] gives, each end checked.
PhaseWindow phase_window(const std::array<double, 2>& ends_deg, const ScenarioNode& node) {
  if (ends_deg[0] == ends_deg[1]) {
    node.fail(
        "[from, to] must differ (the window runs counter-clockwise "
        "from `from` to `to`); [-180, 180] is the whole circle");
  }
  for (const double end_deg : ends_deg) {
    if (!(end_deg >= -180.0 && end_deg <= 180.0)) {
      node.fail(
          "must be two angles in [-180, 180] deg, [from, to] "
          "counter-clockwise; got " +
          number_text(end_deg));
    }
  }
  return {ends_deg[0] * kDegree, ends_deg[1] * kDegree};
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
    m.exit_window = phase_window(*keys.exit_phase_deg, node["exit_phase_deg"]);
    return ExitRule::window;
  }
  if (tolerance && keys.exit_heading_tolerance_deg < kAnyHeadingToleranceDeg) {
    const double t = keys.exit_heading_tolerance_deg * kDegree;
    m.exit_window = {-t, t};
    return ExitRule::window;
  }
  return ExitRule::when_ready;
}

// Keys of one assembly mode refused under the other.
void check_assembly_mode_keys(const ScenarioNode& node, AssemblyMode mode) {
  if (mode == AssemblyMode::line) {
    for (const char* key : {"orbit", "lambda", "tolerance", "aim_ahead", "spacing_m",
                            "spacing_tolerance_m", "spacing_gain_per_s", "spacing_speed_band_mps",
                            "exit_heading_tolerance_deg", "exit_phase_deg", "exit_phase"}) {
      if (node.has(key)) {
        node[key].fail(std::string("'") + key +
                       "' applies to circle assembly only; this mission's assembly is line");
      }
    }
  } else if (node.has("climb_tolerance_m")) {
    node["climb_tolerance_m"].fail(
        "'climb_tolerance_m' applies to line assembly only; this mission's assembly is circle");
  }
}

// The mission block; the fleet and destination are filled in once the vehicles are read.
MissionSettings mission_settings(const MissionKeys& keys, const ScenarioNode& node,
                                 const Horizon& horizon) {
  MissionSettings m;
  m.assembly = keys.assembly == "circle" ? AssemblyMode::circle : AssemblyMode::line;
  check_assembly_mode_keys(node, m.assembly);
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

// An assembly run: circle guidance for the whole run, so that the DMPC flight's keys are
// refused.
Assembly assembly_settings(const AssemblyKeys& keys, const ScenarioNode& problem) {
  Assembly assembly{guidance_settings(keys.guidance, keys.orbit.orbit)};
  assembly.guidance.orbit.altitude_m = keys.orbit.altitude_m;
  for (const char* key : {"formation", "destination_m", "collision", "leader_holds_altitude",
                          "leader_altitude_m", "leader_timeout_s"}) {
    if (problem.has(key)) {
      problem[key].fail(std::string("'") + key +
                        "' does not apply with 'assembly': every vehicle flies circle "
                        "guidance for the whole run; use 'mission' to take off, assemble "
                        "and reconfigure");
    }
  }
  return assembly;
}

// The key an exit conflict is reported at: the exit key the file gives.
const char* exit_key(const ScenarioNode& node) {
  return node.has("exit_phase_deg")               ? "exit_phase_deg"
         : node.has("exit_heading_tolerance_deg") ? "exit_heading_tolerance_deg"
                                                  : "exit_phase";
}

// A window the leader's heading cannot step over between two DMPC steps. The fastest the
// leader's phase turns on the orbit: its heading at the spacing law's upper speed (V_0
// unless it has a vehicle ahead to close on), plus the bearing's swing, at most
// R / (d - R) of the heading's.
void check_window_reach(const ScenarioNode& node, const char* key, const Config& c,
                        double centre_to_destination_m) {
  const MissionSettings& m = *c.mission();
  const Orbit& orbit = m.guidance.orbit;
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
                   "round; widen it to at least " +
                   number_text(sweep_rad / kDegree) + " deg");
  }
}

// The fold model of this fleet and, for exit_phase: auto, its table of folds by phase.
void prepare_folds(const ScenarioNode& node, const char* key, Config& c,
                   const PluginContext& context) {
  MissionSettings& m = *c.mission();
  std::vector<double> speeds;
  std::vector<VehicleLimits> limits;
  for (const Vehicle& v : c.vehicles) {
    speeds.push_back(v.expected_speed_mps);
    limits.push_back(v.limits);
  }
  m.fold = fold_model(m, speeds, limits, context.horizon.duration_s());
  // A fold longer than the run is never seen: the model need not fly further.
  m.fold.limit_s = std::min(m.fold.limit_s, context.duration_s);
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

// With the fleet known and the mission valid: an exit phase that means something (the
// destination well outside the orbit), a window the leader's heading cannot step over
// between two DMPC steps, and the predicted exit's fold table.
void prepare_exit(const ScenarioNode& node, Config& c, const PluginContext& context) {
  const MissionSettings& m = *c.mission();
  if (m.assembly != AssemblyMode::circle) return;
  const Orbit& orbit = m.guidance.orbit;
  const char* key = exit_key(node);
  const double centre_to_destination_m = (m.destination_m - orbit.centre_m).norm();
  const double least_distance_m = kExitDestinationRadii * orbit.radius_m;
  if (m.exit_rule != ExitRule::when_ready && !(centre_to_destination_m > least_distance_m)) {
    node[key].fail("an exit phase needs the destination more than " +
                   number_text(kExitDestinationRadii) + " R (" + number_text(least_distance_m) +
                   " m) from the orbit's centre; it is " + number_text(centre_to_destination_m) +
                   " m: move problem.destination_m out or leave at once (no exit key)");
  }
  if (m.exit_rule == ExitRule::window) check_window_reach(node, key, c, centre_to_destination_m);
  prepare_folds(node, key, c, context);
}

}  // namespace

Phase read_phase(const FormationKeys& keys, const ScenarioNode& problem, const Horizon& horizon) {
  if (keys.mission) {
    if (keys.assembly) {
      problem["assembly"].fail(
          "give either 'assembly' (every vehicle on the orbit for the whole run) or "
          "'mission' (take-off, assembly and reconfiguration; its orbit is mission.orbit)");
    }
    return Mission{mission_settings(*keys.mission, problem["mission"], horizon)};
  }
  if (keys.assembly) return assembly_settings(*keys.assembly, problem);
  return NoPhase{};
}

void complete_mission(const ScenarioNode& node, Config& c, const PluginContext& context) {
  MissionSettings& m = *c.mission();
  m.destination_m = c.destination_m;
  for (std::size_t i = 0; i < c.vehicles.size(); ++i) {
    FleetMember member;
    member.agent_id = static_cast<int>(i);
    member.departure_s = c.vehicles[i].departure_s;
    if (i > 0) member.slot_m = c.wing_slots_m[i - 1];
    m.fleet.push_back(member);
  }
  try {
    m.validate();
  } catch (const InputError& error) {
    node.fail(error.what());
  }
  prepare_exit(node, c, context);
}

}  // namespace skein::formation
