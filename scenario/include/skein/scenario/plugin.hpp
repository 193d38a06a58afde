#pragma once
// Problem plugins: a plugin turns a scenario's `problem:` map into agents (dynamics,
// initial state, role, cost) and computes the problem's metrics from a finished run.
// Built-in plugins link into the `skein` tool and register by name. How a run is
// reported (its headline, a paper's published figures) is the experiment layer's
// optional interfaces (skein/experiment/headline.hpp, published_figures.hpp).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "skein/framework/mpc/cost.hpp"
#include "skein/framework/mpc/dynamics.hpp"
#include "skein/framework/mpc/horizon.hpp"
#include "skein/framework/mpc/mpc_controller.hpp"
#include "skein/framework/mpc/plan_constraint.hpp"
#include "skein/framework/loop/run_record.hpp"
#include "skein/framework/loop/safety.hpp"
#include "skein/scenario/scenario_keys.hpp"
#include "skein/scenario/scenario_node.hpp"

namespace skein {

struct CostTermInfo {
  std::string name;
  double default_weight = 1.0;
  std::string meaning;
};
// The terms of a cost with their weights, as a plugin lists its defaults.
std::vector<CostTermInfo> describe_cost(const Cost& cost);

struct AgentSetup {
  std::string name;
  std::string role;
  std::shared_ptr<const Dynamics> dynamics;
  Eigen::VectorXd initial_state;
  // The DMPC cost; the scenario's `costs:` settings are applied to it. Null for an agent
  // that never runs MPC (a guidance law throughout).
  std::shared_ptr<Cost> cost;
  // Hard constraints on the agent's plans; only solvers that take constraints may be
  // chosen for a problem whose agents carry any.
  std::vector<std::shared_ptr<const PlanConstraint>> constraints;
  // The agent's controller when it is not DMPC alone: given the MPC controller the
  // scenario's solver drives (null without a cost), the plugin returns the controller
  // to run: a guidance law, or a mission that hands over to the MPC controller. Unset:
  // the MPC controller itself.
  std::function<std::unique_ptr<Controller>(std::unique_ptr<MpcController> mpc)> controller;
};

struct Metric {
  std::string name;  // with unit: "final_max_slot_error_m"
  double value = 0.0;
  std::string meaning;
};

// Per-tick metrics, one row per recorded tick; written as metrics.csv.
struct MetricTable {
  std::vector<std::string> columns;  // with units; the first is usually time_s
  std::vector<std::vector<double>> rows;
};

// What the plugin is told about the run it is set up for.
struct PluginContext {
  Horizon horizon;
  double duration_s = 0.0;
  std::uint64_t seed = 0;
};

class ProblemInstance {
 public:
  virtual ~ProblemInstance() = default;
  virtual std::vector<AgentSetup> agents() const = 0;
  virtual std::vector<Metric> metrics(const RunRecord& record) const = 0;
  // Optional per-tick metrics; none by default.
  virtual MetricTable step_metrics(const RunRecord&) const { return {}; }
  // The separation, floor and position the safety scheme uses unless the scenario's
  // `safety:` keys say otherwise (safety.hpp); none by default.
  virtual SafetyDefaults safety_defaults() const { return {}; }
  // What went wrong in a run that its metrics would not say plainly (a wing that never
  // heard its leader), one sentence each, for the run's summary; none by default.
  virtual std::vector<std::string> warnings(const RunRecord&) const { return {}; }
};

class ProblemPlugin {
 public:
  virtual ~ProblemPlugin() = default;
  virtual std::string name() const = 0;
  virtual std::string summary() const = 0;
  // Every `problem:` key with its default, valid values and meaning; a plugin that
  // declares its keys (scenario_keys.hpp) returns describe_keys<ItsKeys>().
  virtual std::vector<ScenarioKey> keys() const = 0;
  // Every cost term its agents may carry, with default weights, for `skein plugins`.
  virtual std::vector<CostTermInfo> cost_terms() const = 0;
  // Throws InputError naming the file, line and key of any bad `problem:` entry.
  virtual std::unique_ptr<ProblemInstance> build(const ScenarioNode& problem,
                                                 const PluginContext& context) const = 0;
};

class PluginRegistry {
 public:
  void add(std::shared_ptr<const ProblemPlugin> plugin);
  // Throws InputError for an unknown name, listing the valid ones.
  const ProblemPlugin& get(const std::string& name) const;
  std::vector<std::shared_ptr<const ProblemPlugin>> list() const;
  std::vector<std::string> names() const;

 private:
  std::vector<std::shared_ptr<const ProblemPlugin>> plugins_;
};

// For a plugin that lists its keys by hand rather than declaring them (read_keys does
// this itself): rejects any key of `node` not listed under `prefix`, naming the valid
// ones.
void expect_keys(const ScenarioNode& node, const std::vector<ScenarioKey>& keys,
                 const std::string& prefix = "");

}  // namespace skein
