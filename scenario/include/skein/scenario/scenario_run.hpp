#pragma once
// Running a scenario: plugin + solver + network + DMPC loop, composed from a Scenario.
// The `skein run` command is this plus writing the run directory; library users call
// it the same way.
#include <functional>
#include <string>
#include <vector>

#include "skein/framework/loop/dmpc_loop.hpp"
#include "skein/framework/mpc/mpc_controller.hpp"
#include "skein/framework/optimization/solver_registry.hpp"
#include "skein/scenario/headline_result.hpp"
#include "skein/scenario/plugin.hpp"
#include "skein/scenario/scenario.hpp"

namespace skein {

struct RunOutcome {
  std::string scenario_name;
  std::string scenario_yaml;  // the scenario as run, overrides applied
  std::string plugin;
  std::string solver;
  OptionMap solver_options;
  std::uint64_t seed = 0;
  double base_period_s = 0.0;
  double duration_s = 0.0;
  Horizon horizon;
  std::string network;
  std::string transport;  // transport.hpp's describe(): "in-process", "mpi, 2 ranks"
  std::string safety;     // "none", or "verified: separation 5 m, floor 20 m, margin 5 m"
  std::string faults = "no faults";   // fault_model.hpp's describe()
  std::vector<std::string> warnings;  // ProblemInstance::warnings
  RunRecord record;
  std::vector<Metric> metrics;  // the plugin's
  // Left empty by ScenarioRun::run: the experiment layer's run_headline fills it
  // (skein/experiment/headline.hpp).
  std::vector<HeadlineResult> headline;
  MetricTable step_metrics;  // the plugin's per-tick metrics (metrics.csv), maybe empty
};

// Builds everything first (so that every input error surfaces before any solve), then
// runs. Throws InputError for bad input.
class ScenarioRun {
 public:
  // `observers`, if given, makes a ProblemObserver for each agent's controller (by
  // agent id) to see the local problems the run solves.
  using ObserverFactory = std::function<MpcController::ProblemObserver(int agent_id)>;
  // `transport`, if given, shares the run between the processes it joins
  // (transport.hpp): each must build the same ScenarioRun; each decides its own agents.
  // Process 0 returns the outcome one process would; the others return the same tick
  // times and tallies, with only their own agents' decisions, no tracks and no metrics
  // (RunRecord::holds_whole_run).
  ScenarioRun(const Scenario& scenario, const PluginRegistry& plugins,
              const SolverRegistry& solvers, int threads = 0, const ObserverFactory& observers = {},
              std::shared_ptr<Transport> transport = nullptr);
  RunOutcome run(LoopObserver* observer = nullptr);

  int agent_count() const { return static_cast<int>(loop_->agents().size()); }
  // The problem the run was set up for, for the experiment layer's optional interfaces.
  const ProblemInstance& instance() const { return *instance_; }
  int tick_count() const { return loop_->tick_count(); }

 private:
  // What the outcome says of the scenario it ran.
  void describe_scenario(const Scenario& scenario);

  RunOutcome outcome_;
  std::unique_ptr<ProblemInstance> instance_;
  std::unique_ptr<DmpcLoop> loop_;
};

}  // namespace skein
