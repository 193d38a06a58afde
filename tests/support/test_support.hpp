#pragma once
// Helpers for tests of the plugins and solvers as the tool runs them: shipped
// scenarios run with the built-in plugins and solvers, the agents a plugin builds, and
// what they hear. Everything in framework_support.hpp and outcome_support.hpp too.
#include <string>
#include <vector>

#include "framework_support.hpp"
#include "outcome_support.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "skein/solvers/builtin_solvers.hpp"

namespace skein::testing {

// A shipped scenario (`relative` to the source tree) with `sets` applied, run with the
// built-in plugins and solvers on `threads` threads.
inline RunOutcome run_shipped(const std::string& relative, const std::vector<std::string>& sets = {},
                              int threads = 2) {
  const Scenario scenario = load_scenario(source_path(relative), sets);
  ScenarioRun run(scenario, plugins::builtin_plugins(), solvers::builtin_solvers(), threads);
  return run.run();
}

// The agents of a scenario, as its plugin builds them.
inline std::vector<AgentSetup> agents_of(const std::string& scenario_file, Horizon* horizon,
                                         const std::vector<std::string>& overrides = {}) {
  const Scenario scenario = load_scenario(source_path(scenario_file), overrides);
  const PluginContext context{scenario.horizon, scenario.duration_s, scenario.seed};
  auto instance = plugins::builtin_plugins().get(scenario.plugin).build(*scenario.problem, context);
  *horizon = scenario.horizon;
  return instance->agents();
}

// What agent `self` hears from the others: each one's state held under neutral
// controls over the horizon.
inline std::vector<NeighbourPrediction> neighbours_of(const std::vector<AgentSetup>& agents,
                                                      int self, const Horizon& horizon) {
  std::vector<NeighbourPrediction> out;
  for (int j = 0; j < static_cast<int>(agents.size()); ++j) {
    if (j == self) continue;
    const auto& dynamics = *agents[j].dynamics;
    const ControlSequence held(dynamics.neutral_control().replicate(1, horizon.steps));
    Prediction p = rollout(dynamics, agents[j].initial_state, held, horizon.dt_s, 0.0);
    NeighbourPrediction n;
    n.agent_id = j;
    n.states = p.states;
    n.positions_m.resize(3, p.states.cols());
    for (Eigen::Index q = 0; q < p.states.cols(); ++q) {
      n.positions_m.col(q) = dynamics.position_m(p.states.col(q));
    }
    out.push_back(std::move(n));
  }
  return out;
}

}  // namespace skein::testing
