// The DMPC loop with agents solved in parallel, for ThreadSanitizer: the loop's own
// tests run one thread each (they check exact exchanges, not concurrency). This runs
// shipped scenarios, shortened and with small solver budgets, at 1 and 2 threads and
// requires identical trajectories, so that ThreadSanitizer watches real parallel
// decisions and the run checks that the thread count changes nothing.
#include <cstdio>
#include <string>
#include <vector>

#include "skein/scenario/scenario.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "skein/solvers/builtin_solvers.hpp"

namespace {

struct Case {
  std::string file;
  std::vector<std::string> overrides;
};

skein::RunRecord run(const Case& c, int threads) {
  const skein::Scenario scenario =
      skein::load_scenario(std::string(SKEIN_SOURCE_DIR) + "/scenarios/" + c.file, c.overrides);
  skein::ScenarioRun run(scenario, skein::plugins::builtin_plugins(),
                         skein::solvers::builtin_solvers(), threads);
  return run.run().record;
}

}  // namespace

int main() {
  const std::vector<Case> cases{
      {"rendezvous-4.yaml",
       {"duration_s=3", "solver.options.population=12", "solver.options.max_generations=15"}},
      {"table7-5.yaml",
       {"duration_s=2", "solver.options.population=10", "solver.options.max_generations=10"}},
  };
  int failures = 0;
  for (const Case& c : cases) {
    const skein::RunRecord reference = run(c, 1);
    for (const int threads : {2}) {
      const skein::RunRecord parallel = run(c, threads);
      if (parallel.states != reference.states || parallel.controls != reference.controls) {
        std::fprintf(stderr, "%s: trajectories at %d threads differ from 1 thread\n",
                     c.file.c_str(), threads);
        ++failures;
      }
    }
    std::printf("%s: %d agents, %d ticks, same at 1 and 2 threads%s\n", c.file.c_str(),
                reference.agent_count(), reference.tick_count(), failures ? " (NOT)" : "");
  }
  return failures == 0 ? 0 : 1;
}
