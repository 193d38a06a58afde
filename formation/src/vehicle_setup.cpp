#include "vehicle_setup.hpp"

#include <string>
#include <utility>
#include <variant>

#include "agent_costs.hpp"
#include "leader_takeover.hpp"
#include "skein/formation/circle_controller.hpp"
#include "skein/formation/mission_controller.hpp"
#include "skein/formation/random_start.hpp"
#include "skein/framework/error.hpp"

namespace skein::formation {

namespace {

Eigen::Vector2d interval(const Interval& range) { return {range.min, range.max}; }

// The name of vehicle `index` (0: the leader) that sets none: uav1, uav2, ...
std::string default_vehicle_name(std::size_t index) { return "uav" + std::to_string(index + 1); }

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

// Every vehicle of a mission waits on the runway, at rest, for its departure, and must
// be able to take off and fly its expected speed.
void check_mission_vehicle(const ScenarioNode& node, const Vehicle& v,
                           const MissionSettings& mission) {
  if (node.has("speed_mps")) {
    node["speed_mps"].fail("a mission's vehicles start at rest on the runway");
  }
  if (v.limits.min_speed_mps > 0.0) {
    node.fail("vehicle '" + v.name +
              "' has a stall speed, but a mission's vehicles start at rest (min_speed_mps "
              "must be 0)");
  }
  if (v.limits.max_speed_mps < mission.rotation_speed_mps) {
    node.fail("vehicle '" + v.name + "' cannot reach the rotation speed " +
              number_text(mission.rotation_speed_mps) + " m/s");
  }
  if (v.expected_speed_mps > v.limits.max_speed_mps) {
    node.fail("vehicle '" + v.name + "' expects " + number_text(v.expected_speed_mps) +
              " m/s, above its max_speed_mps " + number_text(v.limits.max_speed_mps));
  }
}

// A listed vehicle, with the checks a mission adds.
Vehicle listed_vehicle(const VehicleKeys& keys, std::size_t index, const ScenarioNode& node,
                       const MissionSettings* mission) {
  Vehicle v;
  v.name = keys.name.value_or(default_vehicle_name(index));
  v.start_m = vector3(keys.start_m);
  v.heading_rad = keys.heading_deg * kDegree;
  apply_parameters(keys.parameters, node, v);
  if (mission) {
    check_mission_vehicle(node, v, *mission);
    v.speed_mps = 0.0;
    v.departure_s = keys.departure_s;
  } else if (node.has("departure_s")) {
    node["departure_s"].fail("applies only to a mission (problem.mission)");
  }
  check_speed(node, v);
  return v;
}

// The leader at leader_start_m and the wings drawn in the box, seeded by the scenario.
std::vector<Vehicle> random_vehicles(const RandomStartKeys& keys, const Vehicle& defaults,
                                     const ScenarioNode& node, std::uint64_t seed) {
  RandomStartBox box;
  box.x_m = interval(keys.x_m);
  box.y_m = interval(keys.y_m);
  box.h_m = interval(keys.h_m);
  box.heading_rad = interval(keys.heading_deg) * kDegree;
  box.min_separation_m = keys.min_separation_m;
  const Eigen::Vector3d leader = vector3(keys.leader_start_m);
  std::vector<Vehicle> out;
  Vehicle lead = defaults;
  lead.name = default_vehicle_name(0);
  lead.start_m = leader;
  out.push_back(lead);
  std::vector<StartPose> poses;
  try {
    poses = random_starts(static_cast<int>(keys.count) - 1, box, {leader}, seed);
  } catch (const InputError& error) {
    node.fail(error.what());
  }
  for (std::size_t i = 0; i < poses.size(); ++i) {
    Vehicle v = defaults;
    v.name = default_vehicle_name(i + 1);
    v.start_m = poses[i].position_m;
    v.heading_rad = poses[i].heading_rad;
    out.push_back(v);
  }
  for (const auto& v : out) check_speed(node, v);
  return out;
}

// An agent flying `v` from its start, with no cost or controller yet.
AgentSetup vehicle_agent(const Vehicle& v, const std::shared_ptr<FixedWing>& vehicle) {
  Eigen::VectorXd state(6);
  state << v.start_m, v.speed_mps.value_or(v.expected_speed_mps), v.heading_rad, 0.0;
  AgentSetup agent;
  agent.name = v.name;
  agent.dynamics = vehicle;
  agent.initial_state = state;
  return agent;
}

// Circle guidance for the whole run, at the vehicle's own expected speed.
void fly_circle(AgentSetup& agent, const std::shared_ptr<FixedWing>& vehicle,
                const Assembly& assembly, const Vehicle& v) {
  agent.role = "orbiter";
  CircleGuidanceSettings guidance = assembly.guidance;
  guidance.expected_speed_mps = v.expected_speed_mps;
  agent.controller = [vehicle, guidance](std::unique_ptr<MpcController>) {
    return std::unique_ptr<Controller>(
        std::make_unique<CircleController>(vehicle, CircleGuidance(guidance)));
  };
}

// The DMPC problem of vehicle `index`: the leader's or a wing's cost and constraints.
void add_dmpc_problem(const Config& config, std::size_t index, AgentSetup& agent) {
  const Vehicle& v = config.vehicles[index];
  agent.role = index == 0 ? "leader" : "wing";
  agent.cost =
      index == 0 ? leader_cost(config, v) : wing_cost(config, v, config.wing_slots_m[index - 1]);
  for (auto& constraint : agent_constraints(config, index)) {
    agent.constraints.push_back(std::move(constraint));
  }
}

void fly_mission(AgentSetup& agent, const std::shared_ptr<FixedWing>& vehicle,
                 const std::shared_ptr<const MissionSettings>& mission, std::size_t index,
                 const Vehicle& v) {
  const MissionController::Vehicle flying{static_cast<int>(index), v.expected_speed_mps,
                                          v.heading_rad};
  agent.controller = [vehicle, mission, flying](std::unique_ptr<MpcController> mpc) {
    return std::unique_ptr<Controller>(
        std::make_unique<MissionController>(vehicle, mission, flying, std::move(mpc)));
  };
}

// ScenarioRun applies the scenario's `costs:` to agent.cost before it makes the
// controllers; the swapped costs copy those settings from it.
void fly_with_takeover(AgentSetup& agent, const std::shared_ptr<TakeoverCosts>& takeover,
                       std::size_t index) {
  const int self = static_cast<int>(index);
  std::shared_ptr<const Cost> applied = agent.cost;
  agent.controller = [takeover, self, applied](std::unique_ptr<MpcController> mpc) {
    takeover->set_applied(self, applied);
    return std::unique_ptr<Controller>(
        std::make_unique<LeaderTakeover>(self, takeover, std::move(mpc)));
  };
}

}  // namespace

std::vector<Vehicle> read_vehicles(const FormationKeys& keys, const ScenarioNode& problem,
                                   std::uint64_t seed, const MissionSettings* mission) {
  Vehicle defaults;
  if (const auto node = problem.find("vehicle_defaults")) {
    apply_parameters(keys.vehicle_defaults, *node, defaults);
  }
  if (keys.vehicles.has_value() == keys.random_start.has_value()) {
    problem.fail("give exactly one of 'vehicles' (a list) and 'random_start'");
  }
  if (mission && keys.random_start) {
    problem["random_start"].fail(
        "a mission takes off from listed departure points; give 'vehicles'");
  }
  if (keys.random_start) {
    return random_vehicles(*keys.random_start, defaults, problem["random_start"], seed);
  }
  std::vector<Vehicle> out;
  const ScenarioNode listed = problem["vehicles"];
  for (std::size_t i = 0; i < keys.vehicles->size(); ++i) {
    out.push_back(listed_vehicle((*keys.vehicles)[i], i, listed.at(i), mission));
  }
  return out;
}

std::vector<AgentSetup> make_agents(const std::shared_ptr<const Config>& shared_config,
                                    const std::shared_ptr<const MissionSettings>& mission) {
  const Config& config = *shared_config;
  SKEIN_ASSERT(std::holds_alternative<Mission>(config.phase) == (mission != nullptr),
               "a mission's settings exactly with a mission");
  // Filled with each agent's cost as the scenario leaves it, when its controller is made.
  std::shared_ptr<TakeoverCosts> takeover;
  if (std::holds_alternative<NoPhase>(config.phase)) {
    takeover = std::make_shared<TakeoverCosts>(shared_config);
  }
  std::vector<AgentSetup> out;
  for (std::size_t i = 0; i < config.vehicles.size(); ++i) {
    const Vehicle& v = config.vehicles[i];
    auto vehicle = std::make_shared<FixedWing>(v.limits);
    AgentSetup agent = vehicle_agent(v, vehicle);
    std::visit(
        Overloaded{[&](const Assembly& assembly) { fly_circle(agent, vehicle, assembly, v); },
                   [&](const Mission&) {
                     add_dmpc_problem(config, i, agent);
                     fly_mission(agent, vehicle, mission, i, v);
                   },
                   [&](const NoPhase&) {
                     add_dmpc_problem(config, i, agent);
                     fly_with_takeover(agent, takeover, i);
                   }},
        config.phase);
    out.push_back(std::move(agent));
  }
  return out;
}

}  // namespace skein::formation
