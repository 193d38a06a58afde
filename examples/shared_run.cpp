// Share one scenario's run between the ranks of an MPI job from a program of one's own:
//
//   mpirun -np 2 build/bin/example_shared_run scenarios/table7-10.yaml
//
// Every rank builds the same run and decides its own share of the agents; rank 0 ends
// with the whole record (the others with only their own agents' decisions, and no
// tracks). Rank 0 then runs the scenario again alone and checks that the two records
// are the same to the bit.
#include <cstdio>

#include "skein/scenario/scenario_run.hpp"
#include "skein/mpi/mpi_transport.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "skein/solvers/builtin_solvers.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: mpirun -np R example_shared_run SCENARIO\n");
    return 2;
  }
  skein::mpi::MpiSession session;  // starts MPI here, ends it at exit
  const skein::Scenario scenario = skein::load_scenario(argv[1], {"duration_s=5"});
  const auto& plugins = skein::plugins::builtin_plugins();
  const auto& solvers = skein::solvers::builtin_solvers();

  skein::ScenarioRun shared(scenario, plugins, solvers, /*threads=*/1, {}, session.transport());
  const skein::RunRecord record = shared.run().record;
  if (session.rank() != 0) return 0;

  const skein::RunRecord alone = skein::ScenarioRun(scenario, plugins, solvers, 1).run().record;
  bool same = record.decisions.size() == alone.decisions.size();
  for (int i = 0; same && i < record.agent_count(); ++i) {
    same = record.states[i] == alone.states[i] && record.controls[i] == alone.controls[i];
  }
  std::printf("%d agents shared by %d ranks, %lld bytes exchanged; same as one process: %s\n",
              record.agent_count(), session.size(), record.bytes_exchanged, same ? "yes" : "no");
  return same ? 0 : 1;
}
