#include "skein/rendezvous/rendezvous_plugin.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <optional>

#include "skein/framework/metrics/closest_pair.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/metrics/formation_error.hpp"
#include "skein/framework/mpc/polygon_slots.hpp"
#include "skein/scenario/scenario_keys.hpp"
#include "skein/rendezvous/double_integrator.hpp"
#include "skein/rendezvous/rendezvous_costs.hpp"

namespace skein::rendezvous {

namespace {

// The `problem:` keys, each declared once (scenario_keys.hpp): read_config reads them
// and `skein plugins` lists them.
struct GoalKeys {
  std::string shape;
  std::array<double, 2> center_m{};
  std::optional<double> radius_m;
  double rotation_deg = 0.0;

  template <class V>
  void visit(V& v) {
    v("shape", shape, "point (all meet at the centre) or polygon (one vertex each)",
      KeyRules::one_of({"point", "polygon"}).as_required());
    v("center_m", center_m, "[x, y] of the meeting point or polygon centre",
      KeyRules::required_key());
    v("radius_m", radius_m, "polygon circumradius (polygon only)",
      KeyRules::positive().with_default("required for a polygon"));
    v("rotation_deg", rotation_deg, "angle of vertex 0 from east (polygon only)");
  }
};

struct AgentKeys {
  std::optional<std::string> name;
  std::array<double, 2> position_m{};
  std::array<double, 2> velocity_mps{0.0, 0.0};
  std::optional<long long> slot;

  template <class V>
  void visit(V& v) {
    v("name", name, "agent name", KeyRules::defaults_to("r1, r2, ..."));
    v("position_m", position_m, "[x, y] start", KeyRules::required_key());
    v("velocity_mps", velocity_mps, "[vx, vy] start");
    v("slot", slot, "polygon vertex this agent takes, below the number of agents",
      KeyRules::nonnegative().with_default("its index"));
  }
};

struct RendezvousKeys {
  double max_acceleration_mps2 = 2.0;
  double max_speed_mps = 5.0;
  double safety_distance_m = 2.0;
  std::optional<double> collision_activation_m;
  double arrival_tolerance_m = 0.5;
  GoalKeys goal;
  std::vector<AgentKeys> agents;

  template <class V>
  void visit(V& v) {
    const KeyRules positive = KeyRules::positive();
    v("max_acceleration_mps2", max_acceleration_mps2, "acceleration limit per axis", positive);
    v("max_speed_mps", max_speed_mps, "speed limit", positive);
    v("safety_distance_m", safety_distance_m, "no two agents may come closer; reported in metrics",
      positive);
    v("collision_activation_m", collision_activation_m,
      "distance below which the collision penalty acts",
      positive.with_default("2 x safety_distance_m"));
    v("arrival_tolerance_m", arrival_tolerance_m, "distance to the goal counted as arrived",
      positive);
    v.map("goal", goal, "where the agents meet", KeyRules::required_key());
    v.list("agents", agents, "one entry per agent", KeyRules::entries(1, "agent").as_required());
  }
};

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

Config read_config(const ScenarioNode& problem) {
  const auto keys = read_keys<RendezvousKeys>(problem);
  Config c;
  c.max_acceleration_mps2 = keys.max_acceleration_mps2;
  c.max_speed_mps = keys.max_speed_mps;
  c.safety_distance_m = keys.safety_distance_m;
  c.collision_activation_m = keys.collision_activation_m.value_or(2.0 * c.safety_distance_m);
  c.arrival_tolerance_m = keys.arrival_tolerance_m;

  const ScenarioNode goal = problem["goal"];
  const GoalKeys& g = keys.goal;
  const Eigen::Vector2d center(g.center_m[0], g.center_m[1]);
  if (g.shape == "point") {
    for (const char* key : {"radius_m", "rotation_deg"}) {
      if (goal.has(key)) goal[key].fail("only a polygon goal takes this key");
    }
  }

  const ScenarioNode agents = problem["agents"];
  const std::size_t count = keys.agents.size();
  PolygonSlotAssignment slots(count, "agent");
  for (std::size_t i = 0; i < count; ++i) {
    const AgentKeys& a = keys.agents[i];
    const ScenarioNode agent = agents.at(i);
    c.names.push_back(a.name.value_or("r" + std::to_string(i + 1)));
    c.starts.push_back({a.position_m[0], a.position_m[1], a.velocity_mps[0], a.velocity_mps[1]});
    if (g.shape == "point") {
      if (a.slot) agent["slot"].fail("only a polygon goal has slots");
      c.goals.push_back(center);
      continue;
    }
    const std::size_t slot = slots.claim(i, a.slot, [&agent](const SlotRefusal& refusal) {
      agent[refusal.slot_named ? "slot" : "position_m"].fail(refusal.message);
    });
    if (!g.radius_m) (void)goal["radius_m"];  // throws: missing required key
    c.goals.push_back(center + polygon_vertex_offset_m(*g.radius_m,
                                                       g.rotation_deg * std::numbers::pi / 180.0,
                                                       slot, count));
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

  // D is the safety distance (the metrics' "ticks below safety"); no floor: the robots
  // drive on the plane.
  SafetyDefaults safety_defaults() const override {
    return {config_.safety_distance_m, std::nullopt, PositionSelector{0, 1}};
  }

  std::vector<Metric> metrics(const RunRecord& record) const override {
    const int n = record.agent_count();
    const int ticks = record.tick_count();
    // Each agent's slot is its goal (a planar point, at z = 0 as the positions are).
    std::vector<int> everyone(static_cast<std::size_t>(n));
    std::iota(everyone.begin(), everyone.end(), 0);
    const FormationError errors =
        formation_error(record, std::move(everyone), [this](const RunRecord&, int agent, int) {
          const Eigen::Vector2d& goal = config_.goals[static_cast<std::size_t>(agent)];
          return Eigen::Vector3d(goal.x(), goal.y(), 0.0);
        });
    double final_speed = 0.0;
    for (int i = 0; i < n && ticks > 0; ++i) {
      final_speed = std::max(final_speed, record.states[i][ticks - 1].tail<2>().norm());
    }
    // First time from which every agent stays within the arrival tolerance.
    const FormationSummary arrival = summarise(errors, record, config_.arrival_tolerance_m,
                                               FormationMeasure::largest, Bound::at_or_below);
    return {
        {"final_max_goal_error_m", ticks > 0 ? errors.largest.back() : 0.0,
         "largest distance to its goal at the end"},
        {"final_max_speed_mps", final_speed, "largest speed at the end"},
        {"arrival_time_s", arrival.formed_at_s,
         "first time from which every agent stays within arrival_tolerance_m (null: never)"},
        {"min_separation_m", closest_pair(record).distance_m, "closest approach of any two agents"},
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
  std::vector<ScenarioKey> keys() const override { return describe_keys<RendezvousKeys>(); }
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
