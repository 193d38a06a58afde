#include "skein/rendezvous/rendezvous_plugin.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "skein/framework/error.hpp"
#include "skein/rendezvous/double_integrator.hpp"
#include "skein/rendezvous/rendezvous_costs.hpp"

namespace skein::rendezvous {

namespace {

const std::vector<ScenarioKey>& rendezvous_keys() {
  static const std::vector<ScenarioKey> keys{
      {"max_acceleration_mps2", "acceleration limit per axis, m/s^2 (default 2)"},
      {"max_speed_mps", "speed limit, m/s (default 5)"},
      {"safety_distance_m", "no two agents may come closer (default 2); reported in metrics"},
      {"collision_activation_m",
       "distance below which the collision penalty acts, m (default 2 x safety_distance_m)"},
      {"arrival_tolerance_m", "distance to the goal counted as arrived, m (default 0.5)"},
      {"goal.shape", "point (all meet at the centre) or polygon (one vertex each)"},
      {"goal.center_m", "[x, y] of the meeting point or polygon centre, m"},
      {"goal.radius_m", "polygon circumradius, m (polygon only)"},
      {"goal.rotation_deg", "angle of vertex 0 from east, degrees (polygon only, default 0)"},
      {"agents[].name", "agent name (default r1, r2, ...)"},
      {"agents[].position_m", "[x, y] start, m"},
      {"agents[].velocity_mps", "[vx, vy] start, m/s (default [0, 0])"},
      {"agents[].slot", "polygon vertex this agent takes (default its index)"},
  };
  return keys;
}

struct Config {
  double max_acceleration_mps2 = 2.0;
  double max_speed_mps = 5.0;
  double safety_distance_m = 2.0;
  double collision_activation_m = 4.0;
  double arrival_tolerance_m = 0.5;
  std::vector<std::string> names;
  std::vector<Eigen::Vector4d> starts;
  std::vector<Eigen::Vector2d> goals;
};

Eigen::Vector2d pair(const ScenarioNode& node) {
  const auto values = node.as_doubles(2);
  return {values[0], values[1]};
}

Config read_config(const ScenarioNode& problem) {
  expect_keys(problem, rendezvous_keys());
  Config c;
  c.max_acceleration_mps2 = problem.positive_double("max_acceleration_mps2", 2.0);
  c.max_speed_mps = problem.positive_double("max_speed_mps", 5.0);
  c.safety_distance_m = problem.positive_double("safety_distance_m", 2.0);
  c.collision_activation_m =
      problem.positive_double("collision_activation_m", 2.0 * c.safety_distance_m);
  c.arrival_tolerance_m = problem.positive_double("arrival_tolerance_m", 0.5);

  const ScenarioNode goal = problem["goal"];
  expect_keys(goal, rendezvous_keys(), "goal.");
  const std::string shape = goal["shape"].as_string();
  const Eigen::Vector2d center = pair(goal["center_m"]);
  if (shape != "point" && shape != "polygon") {
    goal["shape"].fail("unknown shape " + quote_input(shape) + "; valid shapes: point, polygon");
  }
  if (shape == "point") {
    for (const char* key : {"radius_m", "rotation_deg"}) {
      if (goal.has(key)) goal[key].fail("only a polygon goal takes this key");
    }
  }

  const ScenarioNode agents = problem["agents"];
  const std::size_t count = agents.size();
  if (count < 1) agents.fail("needs at least one agent");
  std::vector<bool> taken(count, false);
  for (std::size_t i = 0; i < count; ++i) {
    const ScenarioNode agent = agents.at(i);
    expect_keys(agent, rendezvous_keys(), "agents[].");
    c.names.push_back(agent.get_string("name", "r" + std::to_string(i + 1)));
    const Eigen::Vector2d position = pair(agent["position_m"]);
    const Eigen::Vector2d velocity =
        agent.has("velocity_mps") ? pair(agent["velocity_mps"]) : Eigen::Vector2d::Zero();
    c.starts.push_back({position.x(), position.y(), velocity.x(), velocity.y()});
    if (shape == "point") {
      if (agent.has("slot")) agent["slot"].fail("only a polygon goal has slots");
      c.goals.push_back(center);
      continue;
    }
    const long long slot = agent.get_int("slot", static_cast<long long>(i));
    if (slot < 0 || slot >= static_cast<long long>(count)) {
      agent["slot"].fail("must be in [0, " + std::to_string(count - 1) + "]");
    }
    if (taken[static_cast<std::size_t>(slot)]) {
      agent[agent.has("slot") ? "slot" : "position_m"].fail("slot " + std::to_string(slot) +
                                                            " is taken by another agent");
    }
    taken[static_cast<std::size_t>(slot)] = true;
    const double radius = goal.positive_double("radius_m");
    const double angle =
        goal.get_double("rotation_deg", 0.0) * std::numbers::pi / 180.0 +
        2.0 * std::numbers::pi * static_cast<double>(slot) / static_cast<double>(count);
    c.goals.push_back(center + radius * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
  }
  return c;
}

// An agent's cost with the default weights; the scenario's costs: settings apply on top.
std::shared_ptr<Cost> default_cost(const Eigen::Vector2d& goal_m, double collision_activation_m) {
  auto cost = std::make_shared<Cost>();
  cost->add(std::make_shared<TerminalTerm>(goal_m), 10.0);
  cost->add(std::make_shared<TerminalSpeedTerm>(), 10.0);
  cost->add(std::make_shared<TrackingTerm>(goal_m), 1.0);
  cost->add(std::make_shared<EffortTerm>(), 1.0);
  cost->add(std::make_shared<ConsistencyTerm>(), 5.0);
  cost->add(std::make_shared<CollisionTerm>(collision_activation_m), 1.0e4);
  return cost;
}

class RendezvousInstance final : public ProblemInstance {
 public:
  explicit RendezvousInstance(Config config) : config_(std::move(config)) {}

  std::vector<AgentSetup> agents() const override {
    const auto dynamics =
        std::make_shared<DoubleIntegrator>(config_.max_acceleration_mps2, config_.max_speed_mps);
    std::vector<AgentSetup> out;
    for (std::size_t i = 0; i < config_.starts.size(); ++i) {
      out.push_back({config_.names[i],
                     "robot",
                     dynamics,
                     config_.starts[i],
                     default_cost(config_.goals[i], config_.collision_activation_m),
                     {},
                     {}});
    }
    return out;
  }

  std::vector<Metric> metrics(const RunRecord& record) const override {
    const int n = record.agent_count();
    const int ticks = record.tick_count();
    const auto error_at = [&](int agent, int tick) {
      return (record.states[agent][tick].head<2>() - config_.goals[agent]).norm();
    };
    double final_error = 0.0;
    double final_speed = 0.0;
    for (int i = 0; i < n && ticks > 0; ++i) {
      final_error = std::max(final_error, error_at(i, ticks - 1));
      final_speed = std::max(final_speed, record.states[i][ticks - 1].tail<2>().norm());
    }
    // First time from which every agent stays within the arrival tolerance.
    double arrived_s = std::numeric_limits<double>::quiet_NaN();
    for (int t = ticks - 1; t >= 0; --t) {
      bool all = true;
      for (int i = 0; i < n && all; ++i) all = error_at(i, t) <= config_.arrival_tolerance_m;
      if (!all) break;
      arrived_s = record.times_s[t];
    }
    return {
        {"final_max_goal_error_m", final_error, "largest distance to its goal at the end"},
        {"final_max_speed_mps", final_speed, "largest speed at the end"},
        {"arrival_time_s", arrived_s,
         "first time from which every agent stays within arrival_tolerance_m (null: never)"},
        {"min_separation_m", min_separation(record).min_distance_m,
         "closest approach of any two agents"},
        {"ticks_below_safety",
         static_cast<double>(ticks_closer_than(record, config_.safety_distance_m)),
         "recorded ticks with a pair closer than safety_distance_m"},
    };
  }

 private:
  Config config_;
};

class RendezvousPlugin final : public ProblemPlugin {
 public:
  std::string name() const override { return "rendezvous"; }
  std::string summary() const override {
    return "planar double integrators meeting at a point or holding a polygon, with a "
           "collision penalty";
  }
  std::vector<ScenarioKey> keys() const override { return rendezvous_keys(); }
  std::vector<CostTermInfo> cost_terms() const override {
    return describe_cost(*default_cost(Eigen::Vector2d::Zero(), 4.0));
  }
  std::unique_ptr<ProblemInstance> build(const ScenarioNode& problem,
                                         const PluginContext&) const override {
    return std::make_unique<RendezvousInstance>(read_config(problem));
  }
};

}  // namespace

std::shared_ptr<const ProblemPlugin> make_rendezvous_plugin() {
  return std::make_shared<RendezvousPlugin>();
}

}  // namespace skein::rendezvous
