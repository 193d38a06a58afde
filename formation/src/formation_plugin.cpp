#include "skein/formation/formation_plugin.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "skein/formation/circle_controller.hpp"
#include "skein/formation/fixed_wing.hpp"
#include "skein/formation/formation_constraints.hpp"
#include "skein/formation/formation_costs.hpp"
#include "skein/formation/formation_geometry.hpp"
#include "skein/formation/mission_controller.hpp"
#include "skein/formation/random_start.hpp"
#include "skein/framework/error.hpp"
#include "paper_figures.hpp"

namespace skein::formation {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// Keys a vehicle may set, under vehicle_defaults: or per vehicle.
const std::vector<ScenarioKey>& vehicle_parameter_keys() {
  static const std::vector<ScenarioKey> keys{
      {"expected_speed_mps", "V_0, the speed the cost asks for, m/s (default 80)"},
      {"speed_mps", "initial speed, m/s (default: expected_speed_mps)"},
      {"min_speed_mps", "V_min, m/s (default 0; a stall speed if set)"},
      {"max_speed_mps", "V_max_i, m/s (default 80)"},
      {"max_acceleration_mps2", "|a| limit, m/s^2 (default 5)"},
      {"max_heading_rate_dps", "|chi_dot| limit, deg/s (default 36)"},
      {"max_flight_path_rate_dps", "|gamma_dot| limit, deg/s (default 15)"},
      {"max_flight_path_angle_deg", "|gamma| limit, deg (default 45)"},
  };
  return keys;
}

const std::vector<ScenarioKey>& formation_keys() {
  static const std::vector<ScenarioKey> keys = [] {
    std::vector<ScenarioKey> k{
        {"destination_m", "[x, y] the formation heads for, m"},
        {"collision_radius_m", "D of eq. 3-9, m (default 5, a reading)"},
        {"collision",
         "penalty (eq. 3-9's term formation.collision, default) or constraint "
         "(formation.separation: d >= 2D at every horizon step, for solvers that take "
         "constraints)"},
        {"formation_threshold_m", "summed wing error counted as formed, m (default 30, Fig. 11)"},
        {"formation.shape", "gable (v), wedge, diamond, line_abreast, column, circle"},
        {"formation.spacing_m", "spacing of a named shape, m"},
        {"formation.slots",
         "explicit wing offsets [[x, y, z], ...] in the leader's frame "
         "(x forward, y left, z up), one per wing in order"},
        {"assembly.orbit.centre_m", "[x, y] of the assembly circle, m (default [0, 0])"},
        {"assembly.orbit.radius_m", "R of the assembly circle, m (default 100)"},
        {"assembly.orbit.altitude_m", "altitude of the assembly circle, m (default 100)"},
        {"assembly.orbit.direction", "ccw (default) or cw"},
        {"assembly.lambda",
         "adaptive (CTFAP, default) or a fixed lead angle in rad (the carrot-chasing baseline)"},
        {"assembly.tolerance", "a of the adaptive lambda, as a fraction of R (default 0.01)"},
        {"assembly.guidance_period_s", "guidance period, s (default 0.1)"},
        {"assembly.aim_ahead",
         "aim from the position one guidance step ahead (default false: the paper's law)"},
        {"assembly.altitude_lookahead_s",
         "the climb aims at the orbit's altitude this far ahead along the path, s (default 5)"},
        {"mission.assembly",
         "circle (CTFAP on the orbit, default) or line (straight climb-out, the baseline)"},
        {"mission.altitude_m", "altitude every vehicle climbs to: the orbit's, m (default 100)"},
        {"mission.orbit.centre_m", "[x, y] of the assembly circle, m (default [0, 0])"},
        {"mission.orbit.radius_m", "R of the assembly circle, m (default 100)"},
        {"mission.orbit.direction", "ccw (default) or cw"},
        {"mission.lambda", "adaptive (CTFAP, default) or a fixed lead angle in rad"},
        {"mission.tolerance", "a: the orbit tracking tolerance, a fraction of R (default 0.01)"},
        {"mission.guidance_period_s",
         "period of the mission's guidance, s (default 0.1); the DMPC period must be a "
         "whole multiple of it"},
        {"mission.aim_ahead", "as assembly.aim_ahead (default false)"},
        {"mission.altitude_lookahead_s",
         "the climb aims at the altitude this far ahead along the path; altitude errors decay "
         "with about this time constant, s (default 5)"},
        {"mission.rotation_speed_mps", "speed at which the ground roll ends, m/s (default 20)"},
        {"mission.climb_tolerance_m",
         "line: DMPC takes over within this of the altitude, m (default 2)"},
        {"mission.spacing_m",
         "arc gap to the vehicle that departed before, on the orbit, m (default 60)"},
        {"mission.spacing_tolerance_m", "a gap counted as spaced, +-m (default 5)"},
        {"mission.spacing_gain_per_s",
         "speed change per metre of gap error, m/s per m (default 0.2)"},
        {"mission.spacing_speed_band_mps",
         "the spacing law keeps speeds within this of V_0, m/s (default 10)"},
        {"mission.exit_heading_tolerance_deg",
         "leave the orbit only with the leader heading within this of the destination's "
         "bearing, deg (default 180: at any heading)"},
        {"mission.stable_tolerance_m", "stable: every wing within this of its slot, m (default 5)"},
        {"mission.stable_hold_s", "stable: for this long without a break, s (default 5)"},
        {"vehicles[].name", "vehicle name (default uav1, uav2, ...); the first is the leader"},
        {"vehicles[].start_m", "[x, y, h] start, m"},
        {"vehicles[].heading_deg",
         "initial heading, deg from east, counter-clockwise (default 0); in a mission, the "
         "runway heading"},
        {"vehicles[].departure_s", "mission: when the vehicle starts its take-off, s (default 0)"},
        {"random_start.count", "vehicles, the leader included, instead of a vehicles list"},
        {"random_start.leader_start_m",
         "[x, y, h] of the leader, heading east (default [0, 0, 60])"},
        {"random_start.x_m", "[min, max] east range of the wings' starts, m"},
        {"random_start.y_m", "[min, max] north range, m"},
        {"random_start.h_m", "[min, max] altitude range, m (default [60, 60])"},
        {"random_start.heading_deg", "[min, max] initial headings, deg (default [0, 0])"},
        {"random_start.min_separation_m", "least distance between any two starts, m (default 30)"},
    };
    for (const auto& p : vehicle_parameter_keys()) {
      k.push_back({"vehicle_defaults." + p.key, p.meaning});
      k.push_back({"vehicles[]." + p.key, "per-vehicle override"});
    }
    return k;
  }();
  return keys;
}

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
  double formation_threshold_m = 30.0;
  std::vector<Vehicle> vehicles;              // [0] is the leader
  std::vector<Eigen::Vector3d> wing_slots_m;  // offset of wing i at [i - 1]
};

Eigen::Vector2d range(const ScenarioNode& node) {
  const auto values = node.as_doubles(2);
  if (values[0] > values[1]) node.fail("expected [min, max] with min <= max");
  return {values[0], values[1]};
}

Eigen::Vector3d triple(const ScenarioNode& node) {
  const auto values = node.as_doubles(3);
  return {values[0], values[1], values[2]};
}

// Applies the vehicle parameter keys present in `node` on top of `vehicle`.
void read_vehicle_parameters(const ScenarioNode& node, Vehicle& vehicle) {
  vehicle.expected_speed_mps =
      node.positive_double("expected_speed_mps", vehicle.expected_speed_mps);
  if (node.has("speed_mps")) vehicle.speed_mps = node.nonnegative_double("speed_mps");
  VehicleLimits& l = vehicle.limits;
  l.min_speed_mps = node.nonnegative_double("min_speed_mps", l.min_speed_mps);
  l.max_speed_mps = node.positive_double("max_speed_mps", l.max_speed_mps);
  l.max_acceleration_mps2 = node.positive_double("max_acceleration_mps2", l.max_acceleration_mps2);
  l.max_heading_rate_radps =
      node.positive_double("max_heading_rate_dps", l.max_heading_rate_radps / kDegree) * kDegree;
  l.max_flight_path_rate_radps =
      node.positive_double("max_flight_path_rate_dps", l.max_flight_path_rate_radps / kDegree) *
      kDegree;
  l.max_flight_path_angle_rad =
      node.positive_double("max_flight_path_angle_deg", l.max_flight_path_angle_rad / kDegree) *
      kDegree;
  try {
    l.validate();
  } catch (const InputError& error) {
    node.fail(error.what());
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

// The orbit and its law, under `prefix` ("assembly." or "mission."): orbit, lambda,
// tolerance, guidance_period_s, aim_ahead. The caller checks the node's own keys.
CircleGuidanceSettings read_guidance(const ScenarioNode& node, const std::string& prefix) {
  CircleGuidanceSettings g;
  if (const auto orbit = node.find("orbit")) {
    expect_keys(*orbit, formation_keys(), prefix + "orbit.");
    if (orbit->has("centre_m")) {
      const auto centre = (*orbit)["centre_m"].as_doubles(2);
      g.orbit.centre_m = {centre[0], centre[1]};
    }
    g.orbit.radius_m = orbit->positive_double("radius_m", 100.0);
    g.orbit.altitude_m = orbit->get_double("altitude_m", 100.0);
    const std::string direction = orbit->get_string("direction", "ccw");
    if (direction != "ccw" && direction != "cw") {
      (*orbit)["direction"].fail("unknown direction '" + direction + "'; valid: ccw, cw");
    }
    g.orbit.counter_clockwise = direction == "ccw";
  }
  if (const auto lambda = node.find("lambda")) {
    const std::string text = lambda->as_string();
    if (text != "adaptive") {
      try {
        std::size_t used = 0;
        g.fixed_lambda_rad = std::stod(text, &used);
        if (used != text.size()) throw std::invalid_argument(text);
      } catch (const std::logic_error&) {
        lambda->fail("expected 'adaptive' or a lead angle in rad, got " + quote_input(text));
      }
      if (!(*g.fixed_lambda_rad > 0.0 && *g.fixed_lambda_rad < std::numbers::pi)) {
        lambda->fail("a fixed lambda must be in (0, pi) rad, got " + text);
      }
    }
  }
  g.tolerance = node.positive_double("tolerance", 0.01);
  if (g.tolerance >= 1.0) node["tolerance"].fail("must be in (0, 1)");
  g.period_s = node.positive_double("guidance_period_s", 0.1);
  g.aim_ahead = node.get_bool("aim_ahead", false);
  g.altitude_lookahead_s = node.positive_double("altitude_lookahead_s", g.altitude_lookahead_s);
  return g;
}

// The mission block; the fleet and destination are filled in once the vehicles are read.
MissionSettings read_mission(const ScenarioNode& node, const Horizon& horizon) {
  expect_keys(node, formation_keys(), "mission.");
  MissionSettings m;
  const std::string mode = node.get_string("assembly", "circle");
  if (mode != "circle" && mode != "line") {
    node["assembly"].fail("unknown assembly '" + mode + "'; valid: circle, line");
  }
  m.assembly = mode == "circle" ? AssemblyMode::circle : AssemblyMode::line;
  if (m.assembly == AssemblyMode::line) {
    for (const char* key :
         {"orbit", "lambda", "tolerance", "aim_ahead", "spacing_m", "spacing_tolerance_m",
          "spacing_gain_per_s", "spacing_speed_band_mps", "exit_heading_tolerance_deg"}) {
      if (node.has(key)) {
        node[key].fail(std::string("'") + key +
                       "' applies to circle assembly only; this mission's assembly is line");
      }
    }
  } else if (node.has("climb_tolerance_m")) {
    node["climb_tolerance_m"].fail(
        "'climb_tolerance_m' applies to line assembly only; this mission's assembly is circle");
  }
  m.guidance = read_guidance(node, "mission.");
  m.guidance.orbit.altitude_m = node.positive_double("altitude_m", 100.0);
  if (!steps_per_period(horizon.dt_s, m.guidance.period_s)) {
    const std::string message = "the DMPC period (horizon.dt_s = " + number_text(horizon.dt_s) +
                                " s) must be a whole multiple of the guidance period (" +
                                number_text(m.guidance.period_s) + " s)";
    if (node.has("guidance_period_s")) node["guidance_period_s"].fail(message);
    node.fail(message);
  }
  m.rotation_speed_mps = node.positive_double("rotation_speed_mps", m.rotation_speed_mps);
  m.climb_tolerance_m = node.positive_double("climb_tolerance_m", m.climb_tolerance_m);
  m.spacing_m = node.positive_double("spacing_m", m.spacing_m);
  m.spacing_tolerance_m = node.positive_double("spacing_tolerance_m", m.spacing_tolerance_m);
  m.spacing_gain_per_s = node.positive_double("spacing_gain_per_s", m.spacing_gain_per_s);
  m.spacing_speed_band_mps =
      node.positive_double("spacing_speed_band_mps", m.spacing_speed_band_mps);
  const double exit_deg = node.positive_double("exit_heading_tolerance_deg", 180.0);
  if (exit_deg > 180.0) node["exit_heading_tolerance_deg"].fail("must be in (0, 180]");
  m.exit_heading_tolerance_rad = exit_deg * kDegree;
  m.stable.tolerance_m = node.positive_double("stable_tolerance_m", m.stable.tolerance_m);
  m.stable.hold_s = node.positive_double("stable_hold_s", m.stable.hold_s);
  return m;
}

Config read_config(const ScenarioNode& problem, const PluginContext& context) {
  expect_keys(problem, formation_keys());
  Config c;
  const auto mission = problem.find("mission");
  if (mission) {
    if (problem.has("assembly")) {
      problem["assembly"].fail(
          "give either 'assembly' (every vehicle on the orbit for the whole run) or "
          "'mission' (take-off, assembly and reconfiguration; its orbit is mission.orbit)");
    }
    c.mission = read_mission(*mission, context.horizon);
  }
  if (const auto assembly = problem.find("assembly")) {
    expect_keys(*assembly, formation_keys(), "assembly.");
    c.assembly = read_guidance(*assembly, "assembly.");
    for (const char* key : {"formation", "destination_m", "collision"}) {
      if (problem.has(key)) {
        problem[key].fail(std::string("'") + key +
                          "' does not apply with 'assembly': every vehicle flies circle "
                          "guidance for the whole run; use 'mission' to take off, assemble "
                          "and reconfigure");
      }
    }
  } else {
    const auto destination = problem["destination_m"].as_doubles(2);
    c.destination_m = {destination[0], destination[1]};
  }
  c.collision_radius_m = problem.positive_double("collision_radius_m", 5.0);
  if (const auto collision = problem.find("collision")) {
    const std::string form = collision->as_string();
    if (form != "penalty" && form != "constraint") {
      collision->fail("unknown collision handling '" + form + "'; valid: penalty, constraint");
    }
    c.collision_as_constraint = form == "constraint";
  }
  c.formation_threshold_m = problem.positive_double("formation_threshold_m", 30.0);

  Vehicle defaults;
  if (const auto node = problem.find("vehicle_defaults")) {
    expect_keys(*node, formation_keys(), "vehicle_defaults.");
    read_vehicle_parameters(*node, defaults);
  }

  const auto listed = problem.find("vehicles");
  const auto random = problem.find("random_start");
  if (listed.has_value() == random.has_value()) {
    problem.fail("give exactly one of 'vehicles' (a list) and 'random_start'");
  }
  if (mission && random) {
    (*random).fail("a mission takes off from listed departure points; give 'vehicles'");
  }
  if (listed) {
    if (listed->size() < 1) listed->fail("needs at least one vehicle");
    for (std::size_t i = 0; i < listed->size(); ++i) {
      const ScenarioNode node = listed->at(i);
      expect_keys(node, formation_keys(), "vehicles[].");
      Vehicle v = defaults;
      v.name = node.get_string("name", "uav" + std::to_string(i + 1));
      v.start_m = triple(node["start_m"]);
      v.heading_rad = node.get_double("heading_deg", 0.0) * kDegree;
      read_vehicle_parameters(node, v);
      if (mission) {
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
        v.departure_s = node.nonnegative_double("departure_s", 0.0);
      } else if (node.has("departure_s")) {
        node["departure_s"].fail("applies only to a mission (problem.mission)");
      }
      check_speed(node, v);
      c.vehicles.push_back(v);
    }
  } else {
    expect_keys(*random, formation_keys(), "random_start.");
    const long long count = (*random)["count"].as_int();
    if (count < 1 || count > 1000) (*random)["count"].fail("must be in [1, 1000]");
    RandomStartBox box;
    box.x_m = range((*random)["x_m"]);
    box.y_m = range((*random)["y_m"]);
    if (random->has("h_m")) box.h_m = range((*random)["h_m"]);
    if (random->has("heading_deg")) box.heading_rad = range((*random)["heading_deg"]) * kDegree;
    box.min_separation_m = random->positive_double("min_separation_m", 30.0);
    const Eigen::Vector3d leader = random->has("leader_start_m")
                                       ? triple((*random)["leader_start_m"])
                                       : Eigen::Vector3d(0, 0, 60);
    Vehicle lead = defaults;
    lead.name = "uav1";
    lead.start_m = leader;
    c.vehicles.push_back(lead);
    std::vector<StartPose> poses;
    try {
      poses = random_starts(static_cast<int>(count) - 1, box, {leader}, context.seed);
    } catch (const InputError& error) {
      random->fail(error.what());
    }
    for (std::size_t i = 0; i < poses.size(); ++i) {
      Vehicle v = defaults;
      v.name = "uav" + std::to_string(i + 2);
      v.start_m = poses[i].position_m;
      v.heading_rad = poses[i].heading_rad;
      c.vehicles.push_back(v);
    }
    for (const auto& v : c.vehicles) check_speed(*random, v);
  }

  if (c.assembly) return c;
  const int wings = static_cast<int>(c.vehicles.size()) - 1;
  const ScenarioNode formation = problem["formation"];
  expect_keys(formation, formation_keys(), "formation.");
  if (const auto slots = formation.find("slots")) {
    if (formation.has("shape") || formation.has("spacing_m")) {
      formation.fail("give either 'slots' or 'shape' with 'spacing_m', not both");
    }
    if (static_cast<int>(slots->size()) != wings) {
      slots->fail("has " + std::to_string(slots->size()) + " slots for " + std::to_string(wings) +
                  " wings");
    }
    for (const auto& slot : slots->items()) c.wing_slots_m.push_back(triple(slot));
  } else {
    Shape shape = Shape::gable;
    try {
      shape = parse_shape(formation["shape"].as_string());
    } catch (const InputError& error) {
      formation["shape"].fail(error.what());
    }
    const auto generated = make_slots(shape, wings, formation.positive_double("spacing_m"));
    if (listed) {
      c.wing_slots_m = generated;
    } else {
      // Random starts: assign slots to wings to minimise the summed squared distance.
      std::vector<Eigen::Vector3d> offsets;
      for (int w = 1; w <= wings; ++w)
        offsets.push_back(c.vehicles[w].start_m - c.vehicles[0].start_m);
      const auto slot_of = assign_slots(offsets, generated);
      for (int w = 0; w < wings; ++w) c.wing_slots_m.push_back(generated[slot_of[w]]);
    }
  }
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
      mission->fail(error.what());
    }
  }
  return c;
}

std::shared_ptr<Cost> leader_cost(const Config& c, const Vehicle& v) {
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

// Weights: Table 5 (alpha, beta, r, h = 100, 10, 50, 50), eta = 1e4 (a reading).
std::shared_ptr<Cost> wing_cost(const Config& c, const Vehicle& v, const Eigen::Vector3d& slot_m) {
  auto cost = std::make_shared<Cost>();
  cost->add(std::make_shared<TerminalSlotTerm>(0, slot_m), 1.0);
  cost->add(std::make_shared<SlotTrackingTerm>(0, slot_m), 100.0);  // alpha
  const auto shared = leader_cost(c, v);  // the terms every vehicle carries
  for (const auto& entry : shared->entries()) cost->add(entry.term, entry.weight);
  return cost;
}

class FormationInstance final : public ProblemInstance {
 public:
  explicit FormationInstance(Config config) : config_(std::move(config)) {
    if (config_.mission) mission_ = std::make_shared<const MissionSettings>(*config_.mission);
  }

  std::vector<AgentSetup> agents() const override {
    std::vector<AgentSetup> out;
    for (std::size_t i = 0; i < config_.vehicles.size(); ++i) {
      const Vehicle& v = config_.vehicles[i];
      Eigen::VectorXd state(6);
      state << v.start_m, v.speed_mps.value_or(v.expected_speed_mps), v.heading_rad, 0.0;
      auto vehicle = std::make_shared<FixedWing>(v.limits);
      AgentSetup agent;
      agent.name = v.name;
      agent.dynamics = vehicle;
      agent.initial_state = state;
      if (config_.assembly) {
        agent.role = "orbiter";
        CircleGuidanceSettings guidance = *config_.assembly;
        guidance.expected_speed_mps = v.expected_speed_mps;
        agent.controller = [vehicle, guidance](std::unique_ptr<MpcController>) {
          return std::unique_ptr<Controller>(
              std::make_unique<CircleController>(vehicle, CircleGuidance(guidance)));
        };
        out.push_back(std::move(agent));
        continue;
      }
      agent.role = i == 0 ? "leader" : "wing";
      agent.cost =
          i == 0 ? leader_cost(config_, v) : wing_cost(config_, v, config_.wing_slots_m[i - 1]);
      if (config_.collision_as_constraint) {
        agent.constraints.push_back(
            std::make_shared<SeparationConstraint>(config_.collision_radius_m));
      }
      if (mission_) {
        const MissionController::Vehicle flying{static_cast<int>(i), v.expected_speed_mps,
                                                v.heading_rad};
        agent.controller = [vehicle, mission = mission_,
                            flying](std::unique_ptr<MpcController> mpc) {
          return std::unique_ptr<Controller>(
              std::make_unique<MissionController>(vehicle, mission, flying, std::move(mpc)));
        };
      }
      out.push_back(std::move(agent));
    }
    return out;
  }

  // Distance of every wing to its slot around the leader's actual state, per tick.
  std::vector<std::vector<double>> wing_errors(const RunRecord& record) const {
    std::vector<std::vector<double>> errors(record.tick_count());
    for (int t = 0; t < record.tick_count(); ++t) {
      const Eigen::VectorXd& leader = record.states[0][t];
      for (int w = 1; w < record.agent_count(); ++w) {
        const Eigen::Vector3d slot = slot_position(
            record.positions_m[0][t], leader[FixedWing::heading], config_.wing_slots_m[w - 1]);
        errors[t].push_back((record.positions_m[w][t] - slot).norm());
      }
    }
    return errors;
  }

  static double sum(const std::vector<double>& values) {
    double total = 0.0;
    for (const double v : values) total += v;
    return total;
  }
  static double largest(const std::vector<double>& values) {
    double top = 0.0;
    for (const double v : values) top = std::max(top, v);
    return top;
  }

  // When a quantity settled (formed, converged): the first time from which value(t) stays
  // below `limit` through tick end - 1, and not before from_s; NaN unless it is below the
  // limit at tick end - 1.
  template <class Value>
  static double settled_since_s(const RunRecord& record, const Value& value, double limit, int end,
                                double from_s = -std::numeric_limits<double>::infinity()) {
    double since = std::numeric_limits<double>::quiet_NaN();
    for (int t = end - 1; t >= 0 && value(t) < limit && record.times_s[t] >= from_s; --t) {
      since = record.times_s[t];
    }
    return since;
  }

  std::vector<Metric> metrics(const RunRecord& record) const override {
    if (config_.assembly) return assembly_metrics(record);
    const auto errors = wing_errors(record);
    const int ticks = record.tick_count();
    const double formed_s = settled_since_s(
        record, [&](int t) { return sum(errors[t]); }, config_.formation_threshold_m, ticks);
    const double d = config_.collision_radius_m;
    const auto closest = closest_pairs(record);
    double min_separation_m = std::numeric_limits<double>::infinity();
    int below_2d = 0;
    int below_d = 0;
    for (const double c : closest) {
      min_separation_m = std::min(min_separation_m, c);
      below_2d += c < 2.0 * d ? 1 : 0;
      below_d += c < d ? 1 : 0;
    }
    // A mission's vehicles share the runway: only pairs in the air count.
    const std::string pairs = mission_ ? "airborne pair" : "pair";
    std::vector<Metric> out{
        {"initial_summed_error_m", ticks ? sum(errors.front()) : 0.0,
         "sum of wing-to-slot distances at t = 0"},
        {"formation_time_s", formed_s,
         "first time from which the summed wing error stays below formation_threshold_m (Fig. 11)"},
        {"final_summed_error_m", ticks ? sum(errors.back()) : 0.0, "summed wing error at the end"},
        {"final_max_wing_error_m", ticks ? largest(errors.back()) : 0.0,
         "largest wing-to-slot distance at the end"},
        // No pair at all (one vehicle, or none airborne yet): not reached, not +inf.
        {"min_separation_m",
         std::isfinite(min_separation_m) ? min_separation_m
                                         : std::numeric_limits<double>::quiet_NaN(),
         "closest approach of any " + pairs},
        {"ticks_below_2D", static_cast<double>(below_2d),
         "recorded ticks with an " + pairs + " closer than 2D"},
        {"ticks_below_D", static_cast<double>(below_d),
         "recorded ticks with an " + pairs + " closer than D"},
    };
    // Eq. 3-10 has no arrival behaviour: past the destination the leader turns back to it
    // and may climb (altitude is free). Runs should end before this time.
    double arrival_s = std::numeric_limits<double>::quiet_NaN();
    for (int t = 0; t < ticks && std::isnan(arrival_s); ++t) {
      if ((record.positions_m[0][t].head<2>() - config_.destination_m).norm() < 100.0) {
        arrival_s = record.times_s[t];
      }
    }
    out.push_back({"leader_arrival_time_s", arrival_s,
                   "first time the leader is within 100 m of the destination (null: never)"});
    if (ticks > 0) {
      const Eigen::VectorXd& leader = record.states[0].back();
      const Eigen::Vector2d to_go = config_.destination_m - leader.head<2>();
      out.push_back({"leader_distance_to_destination_m", to_go.norm(), "at the end"});
      out.push_back(
          {"leader_heading_error_deg",
           std::abs(wrap_angle(leader[FixedWing::heading] - std::atan2(to_go.y(), to_go.x()))) /
               kDegree,
           "leader heading against the bearing to the destination, at the end"});
    }
    for (int a = 0; a < record.agent_count(); ++a) {
      double length = 0.0;
      for (int t = 1; t < ticks; ++t)
        length += (record.positions_m[a][t] - record.positions_m[a][t - 1]).norm();
      out.push_back({"path_length_m." + record.agents[a].name, length, "distance flown"});
    }
    if (mission_) {
      const auto more = mission_metrics(record, errors);
      out.insert(out.end(), more.begin(), more.end());
    }
    return out;
  }

  MetricTable step_metrics(const RunRecord& record) const override {
    if (config_.assembly) return assembly_step_metrics(record);
    MetricTable table;
    table.columns = {"time_s", "summed_error_m", "max_wing_error_m", "min_separation_m"};
    for (int w = 1; w < record.agent_count(); ++w)
      table.columns.push_back("error_m." + record.agents[w].name);
    // A mission adds Fig. 8's wing-to-leader distances and, on the orbit, Fig. 7's errors.
    const bool on_orbit = mission_ && mission_->assembly == AssemblyMode::circle;
    if (mission_) {
      for (int w = 1; w < record.agent_count(); ++w)
        table.columns.push_back("distance_to_leader_m." + record.agents[w].name);
    }
    if (on_orbit) {
      for (const auto& agent : record.agents)
        table.columns.push_back("tracking_error." + agent.name);
    }
    const auto errors = wing_errors(record);
    const auto closest = closest_pairs(record);
    const auto tracking =
        on_orbit ? tracking_errors(record, mission_->guidance.orbit) : decltype(errors){};
    for (int t = 0; t < record.tick_count(); ++t) {
      std::vector<double> row{record.times_s[t], sum(errors[t]), largest(errors[t]), closest[t]};
      row.insert(row.end(), errors[t].begin(), errors[t].end());
      if (mission_) {
        for (int w = 1; w < record.agent_count(); ++w)
          row.push_back((record.positions_m[w][t] - record.positions_m[0][t]).norm());
      }
      for (const auto& e : tracking) row.push_back(e[t]);
      table.rows.push_back(std::move(row));
    }
    return table;
  }

 private:
  // Circle tracking (Fig. 2, Fig. 7): |distance to the centre - R| / R per vehicle.
  static std::vector<std::vector<double>> tracking_errors(const RunRecord& record,
                                                          const Orbit& orbit) {
    std::vector<std::vector<double>> errors(record.agent_count());
    for (int a = 0; a < record.agent_count(); ++a) {
      for (int t = 0; t < record.tick_count(); ++t) {
        errors[a].push_back(tracking_error(record.positions_m[a][t], orbit));
      }
    }
    return errors;
  }

  static constexpr int kPhases = static_cast<int>(MissionPhase::cruise) + 1;
  using PhaseEntries = std::array<double, kPhases>;

  // When each agent entered each mission phase (NaN: never), from its phase events.
  static std::vector<PhaseEntries> phase_entries(const RunRecord& record) {
    PhaseEntries never;
    never.fill(std::numeric_limits<double>::quiet_NaN());
    std::vector<PhaseEntries> out(record.agent_count(), never);
    for (const auto& d : record.decisions) {
      for (const auto& e : d.events) {
        for (int p = 0; p < kPhases; ++p) {
          double& entered = out[static_cast<std::size_t>(d.agent_id)][p];
          if (e == phase_event(static_cast<MissionPhase>(p)) && std::isnan(entered)) {
            entered = d.time_s;
          }
        }
      }
    }
    return out;
  }
  static double entered(const PhaseEntries& entries, MissionPhase phase) {
    return entries[static_cast<std::size_t>(phase)];
  }
  // Rotation: the vehicle leaves the runway for the orbit or the climb-out.
  static double airborne_s(const PhaseEntries& entries) {
    const double circle = entered(entries, MissionPhase::circle);
    return std::isnan(circle) ? entered(entries, MissionPhase::climb) : circle;
  }

  // Per tick, the distance of the closest pair (+inf: none); in a mission, of the closest
  // pair of airborne vehicles.
  std::vector<double> closest_pairs(const RunRecord& record) const {
    std::vector<double> airborne(record.agent_count(), -std::numeric_limits<double>::infinity());
    if (mission_) {
      const auto entries = phase_entries(record);
      for (int a = 0; a < record.agent_count(); ++a) {
        const double from = airborne_s(entries[a]);
        airborne[a] = std::isnan(from) ? std::numeric_limits<double>::infinity() : from;
      }
    }
    std::vector<double> closest(record.tick_count(), std::numeric_limits<double>::infinity());
    for (int t = 0; t < record.tick_count(); ++t) {
      for (int a = 0; a < record.agent_count(); ++a) {
        if (record.times_s[t] < airborne[a]) continue;
        for (int b = a + 1; b < record.agent_count(); ++b) {
          if (record.times_s[t] < airborne[b]) continue;
          closest[t] =
              std::min(closest[t], (record.positions_m[a][t] - record.positions_m[b][t]).norm());
        }
      }
    }
    return closest;
  }

  // Table 3, Figs. 7 and 8 (mission.hpp; docs/formation.md has the definitions).
  std::vector<Metric> mission_metrics(const RunRecord& record,
                                      const std::vector<std::vector<double>>& wing_errors) const {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    const MissionSettings& m = *mission_;
    const int ticks = record.tick_count();
    const auto entries = phase_entries(record);
    std::vector<Metric> out;

    // Stable: every wing within tolerance of its slot for hold_s without a break.
    double stable_s = nan;
    int stable_tick = -1;
    for (int t = 0, start = -1; t < ticks && stable_tick < 0; ++t) {
      if (!(largest(wing_errors[t]) < m.stable.tolerance_m)) {
        start = -1;
        continue;
      }
      if (start < 0) start = t;
      if (record.times_s[t] - record.times_s[start] >= m.stable.hold_s - 1e-9) stable_tick = start;
    }
    double stable_distance_m = nan;
    if (stable_tick >= 0) {
      stable_s = record.times_s[stable_tick];
      stable_distance_m =
          (record.positions_m[0][stable_tick] - record.positions_m[0][0]).head<2>().norm();
    }
    out.push_back({"stable_time_s", stable_s,
                   "first time from which every wing stays within stable_tolerance_m of its slot "
                   "for stable_hold_s (Table 3; null: never)"});
    out.push_back({"stable_distance_m", stable_distance_m,
                   "the leader's horizontal distance from its take-off point at stable_time_s "
                   "(Table 3)"});

    double assembly_end_s = 0.0;
    for (const auto& e : entries) {
      const double handed_over_s = entered(e, MissionPhase::reconfigure);
      assembly_end_s = std::isnan(handed_over_s) ? nan : std::max(assembly_end_s, handed_over_s);
      if (std::isnan(assembly_end_s)) break;
    }
    out.push_back({"assembly_end_time_s", assembly_end_s,
                   m.assembly == AssemblyMode::circle
                       ? "when the formation left the orbit for DMPC (null: never)"
                       : "when the last vehicle handed over to DMPC (null: never)"});
    out.push_back({"cruise_time_s", entered(entries[0], MissionPhase::cruise),
                   "when the leader saw the formation stable and began to cruise (null: never)"});

    // Fig. 8: wing-to-leader distances once every vehicle has departed, until stable.
    double last_departure_s = 0.0;
    for (const auto& member : m.fleet)
      last_departure_s = std::max(last_departure_s, member.departure_s);
    const double until_s = std::isnan(stable_s) ? record.times_s.back() : stable_s;
    const double assembled_s = std::isnan(assembly_end_s) ? until_s : assembly_end_s;
    double farthest_m = 0.0;
    double farthest_at_s = nan;
    double farthest_assembling_m = 0.0;
    for (int w = 1; w < record.agent_count(); ++w) {
      double wing_farthest_m = 0.0;
      for (int t = 0; t < ticks; ++t) {
        if (record.times_s[t] < last_departure_s || record.times_s[t] > until_s) continue;
        const double distance = (record.positions_m[w][t] - record.positions_m[0][t]).norm();
        wing_farthest_m = std::max(wing_farthest_m, distance);
        if (record.times_s[t] <= assembled_s) {
          farthest_assembling_m = std::max(farthest_assembling_m, distance);
        }
        if (distance > farthest_m) {
          farthest_m = distance;
          farthest_at_s = record.times_s[t];
        }
      }
      out.push_back({"max_distance_to_leader_m." + record.agents[w].name, wing_farthest_m,
                     "largest distance to the leader from the last departure to stable_time_s"});
    }
    out.push_back({"max_wing_to_leader_m", farthest_m,
                   "largest wing-to-leader distance from the last departure to stable_time_s "
                   "(Fig. 8)"});
    out.push_back({"max_wing_to_leader_time_s", farthest_at_s, "when it happened"});
    out.push_back({"max_wing_to_leader_assembly_m", farthest_assembling_m,
                   "the same, from the last departure to assembly_end_time_s"});

    if (m.assembly != AssemblyMode::circle) return out;
    // Fig. 7: tracking the orbit, each vehicle until it left it.
    const auto tracking = tracking_errors(record, m.guidance.orbit);
    for (int a = 0; a < record.agent_count(); ++a) {
      const double exit_s = entered(entries[a], MissionPhase::reconfigure);
      int end = ticks;  // the first tick off the orbit
      while (end > 0 && !std::isnan(exit_s) && record.times_s[end - 1] >= exit_s) --end;
      const double converged_s = settled_since_s(
          record, [&](int t) { return tracking[a][t]; }, m.guidance.tolerance, end,
          entered(entries[a], MissionPhase::circle));
      const std::string& name = record.agents[a].name;
      out.push_back({"circle_converged_time_s." + name, converged_s,
                     "first time from which the tracking error stays below the tolerance until "
                     "the vehicle leaves the orbit (null: never)"});
      out.push_back({"tracking_error_at_exit." + name,
                     end < ticks ? tracking[a][static_cast<std::size_t>(end)] : nan,
                     "|distance to the centre - R| / R when the formation left the orbit"});
    }
    return out;
  }

  std::vector<Metric> assembly_metrics(const RunRecord& record) const {
    const CircleGuidanceSettings& g = *config_.assembly;
    const auto errors = tracking_errors(record, g.orbit);
    std::vector<Metric> out;
    const int ticks = record.tick_count();
    for (int a = 0; a < record.agent_count(); ++a) {
      const std::string& name = record.agents[a].name;
      const auto& e = errors[a];
      // Converged: below the tolerance from some time on, to the end of the run.
      const double converged_s = settled_since_s(
          record, [&](int t) { return e[t]; }, g.tolerance, ticks);
      // Spread over the last 10 s: large for an oscillation, small once settled.
      double low = std::numeric_limits<double>::infinity();
      double high = 0.0;
      int empty_ticks = 0;
      for (int t = 0; t < ticks; ++t) {
        if (record.times_s[t] >= record.times_s.back() - 10.0) {
          low = std::min(low, e[t]);
          high = std::max(high, e[t]);
        }
        const double speed = record.states[a][t][FixedWing::speed];
        if (lambda_interval(speed, g.period_s, g.orbit.radius_m, g.tolerance).empty()) {
          ++empty_ticks;
        }
      }
      out.push_back({"circle_converged_time_s." + name, converged_s,
                     "first time from which the tracking error stays below the tolerance "
                     "(null: never)"});
      out.push_back({"tracking_error_final." + name, ticks ? e.back() : 0.0,
                     "|distance to the centre - R| / R at the end"});
      out.push_back({"tracking_error_spread_last_10s." + name, ticks ? high - low : 0.0,
                     "largest minus smallest tracking error over the last 10 s (oscillation)"});
      out.push_back({"lambda_interval_empty_ticks." + name, static_cast<double>(empty_ticks),
                     "ticks at which the adaptive lambda interval was empty (lower bound used)"});
    }
    return out;
  }

  MetricTable assembly_step_metrics(const RunRecord& record) const {
    MetricTable table;
    table.columns = {"time_s"};
    for (const auto& agent : record.agents) table.columns.push_back("tracking_error." + agent.name);
    const auto errors = tracking_errors(record, config_.assembly->orbit);
    for (int t = 0; t < record.tick_count(); ++t) {
      std::vector<double> row{record.times_s[t]};
      for (const auto& e : errors) row.push_back(e[t]);
      table.rows.push_back(std::move(row));
    }
    return table;
  }

  Config config_;
  std::shared_ptr<const MissionSettings> mission_;
};

class FormationPlugin final : public ProblemPlugin {
 public:
  std::string name() const override { return "formation"; }
  std::string summary() const override {
    return "fixed-wing UAVs reconfiguring into a formation behind a leader heading for a "
           "destination (Bian, Sun & Sun 2019, eq. 3-10)";
  }
  std::vector<ScenarioKey> keys() const override { return formation_keys(); }
  std::vector<CostTermInfo> cost_terms() const override {
    Config sample;
    sample.destination_m = Eigen::Vector2d::Zero();
    return describe_cost(*wing_cost(sample, Vehicle{}, Eigen::Vector3d::Zero()));
  }
  std::unique_ptr<ProblemInstance> build(const ScenarioNode& problem,
                                         const PluginContext& context) const override {
    return std::make_unique<FormationInstance>(read_config(problem, context));
  }
  std::vector<HeadlineMetric> headline_metrics() const override {
    return formation_headline_metrics();
  }
  PublishedFigures published_figures(int agent_count) const override {
    return paper_figures(agent_count);
  }
};

}  // namespace

std::shared_ptr<const ProblemPlugin> make_formation_plugin() {
  return std::make_shared<FormationPlugin>();
}

}  // namespace skein::formation
