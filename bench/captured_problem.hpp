#pragma once
// A real local problem for the benchmarks: the first problem `agent` solves at or after
// `time_s` in a run of `scenario_file`, exactly as the run built it (its state, the
// neighbours' step-(k-1) predictions as culling left them, the scenario's cost). The run
// is cut short just after, on one thread. `sets` are extra `--set` overrides (e.g.
// "safety=verified", for the problem with the scheme's constraints).
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "skein/framework/mpc/mpc_problem.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "skein/solvers/builtin_solvers.hpp"

namespace skein::bench {

inline MpcProblem captured_problem(const std::string& scenario_file, int agent, double time_s,
                                   std::vector<std::string> sets = {}) {
  std::ostringstream duration;
  duration << "duration_s=" << time_s + 1.0;
  sets.push_back(duration.str());
  const Scenario scenario = load_scenario(scenario_file, sets);
  std::optional<MpcProblem> captured;
  const auto observers = [&](int agent_id) -> MpcController::ProblemObserver {
    if (agent_id != agent) return {};
    return
        [&](const MpcProblem& problem, const WarmStart&, std::uint64_t, int, const SolveResult&) {
          if (!captured && problem.time_s() >= time_s - 1e-9) captured.emplace(problem);
        };
  };
  ScenarioRun run(scenario, plugins::builtin_plugins(), solvers::builtin_solvers(), 1, observers);
  run.run();
  if (!captured) {
    throw std::runtime_error(scenario_file + ": agent " + std::to_string(agent) +
                             " solved no problem at or after t = " + std::to_string(time_s) + " s");
  }
  return *captured;
}

}  // namespace skein::bench
