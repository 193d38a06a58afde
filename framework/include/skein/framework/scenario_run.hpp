#pragma once
// Running a scenario: plugin + solver + network + DMPC loop, composed from a Scenario.
// The `skein run` command is this plus writing the run directory; library users call
// it the same way.
#include <functional>
#include <string>
#include <vector>

#include "skein/framework/dmpc_loop.hpp"
#include "skein/framework/mpc_controller.hpp"
#include "skein/framework/plugin.hpp"
#include "skein/framework/scenario.hpp"
#include "skein/framework/solver_registry.hpp"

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
  std::string safety;  // "none", or "verified: separation 5 m, floor 20 m, margin 5 m"
  std::string faults = "no faults";  // fault_model.hpp's describe()
  std::vector<std::string> warnings;  // ProblemInstance::warnings
  RunRecord record;
  std::vector<Metric> metrics;  // the plugin's
  // ProblemInstance::headline, or generic_headline where the plugin supplies none.
  std::vector<HeadlineResult> headline;
  MetricTable step_metrics;     // the plugin's per-tick metrics (metrics.csv), maybe empty
};

// Builds everything first (so that every input error surfaces before any solve), then
// runs. Throws InputError for bad input.
class ScenarioRun {
 public:
  // `observers`, if given, makes a ProblemObserver for each agent's controller (by
  // agent id) to see the local problems the run solves.
  using ObserverFactory = std::function<MpcController::ProblemObserver(int agent_id)>;
  // `transport`, if given, shares the run between the processes it joins
  // (transport.hpp): each must build the same ScenarioRun; each decides its own agents,
  // and all return the same outcome.
  ScenarioRun(const Scenario& scenario, const PluginRegistry& plugins,
              const SolverRegistry& solvers, int threads = 0,
              const ObserverFactory& observers = {},
              std::shared_ptr<Transport> transport = nullptr);
  RunOutcome run(LoopObserver* observer = nullptr);

  int agent_count() const { return static_cast<int>(loop_->agents().size()); }
  int tick_count() const { return loop_->tick_count(); }

 private:
  RunOutcome outcome_;
  std::unique_ptr<ProblemInstance> instance_;
  std::unique_ptr<DmpcLoop> loop_;
};

}  // namespace skein
