// Runs shared between processes (transport.hpp): the spatial partition that assigns the
// agents, and that a run shared by 2 or 3 ranks (threads here; MPI ranks in
// tests/mpi) records exactly what one process records, with faults and the safety
// scheme too.
#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "skein/framework/error.hpp"
#include "skein/framework/random.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "spatial_partition.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "test_support.hpp"
#include "thread_ranks.hpp"

namespace skein {
namespace {

TEST(SpatialPartition, GivesPartsThatDifferByAtMostOneAgent) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    Random random(seed);
    const int count = 1 + static_cast<int>(random.index(200));
    std::vector<Eigen::Vector3d> positions;
    for (int i = 0; i < count; ++i) {
      positions.emplace_back(random.uniform(-1e3, 1e3), random.uniform(-1e3, 1e3), random.uniform(0, 100));
    }
    for (const int parts : {1, 2, 3, 5, 8}) {
      const std::vector<int> owner = spatial_partition(positions, parts);
      std::vector<int> sizes(static_cast<std::size_t>(parts), 0);
      for (const int p : owner) {
        ASSERT_GE(p, 0);
        ASSERT_LT(p, parts);
        ++sizes[static_cast<std::size_t>(p)];
      }
      const auto [low, high] = std::minmax_element(sizes.begin(), sizes.end());
      EXPECT_LE(*high - *low, 1) << "seed " << seed << ", " << parts << " parts, " << count << " agents";
      EXPECT_EQ(owner, spatial_partition(positions, parts));  // the positions decide it
    }
  }
}

TEST(SpatialPartition, KeepsClustersTogether) {
  // Two groups of ten, far apart along y: two parts are the two groups.
  std::vector<Eigen::Vector3d> positions;
  for (int i = 0; i < 20; ++i) positions.emplace_back(i % 10, i < 10 ? 0.0 : 5000.0, 50.0);
  const std::vector<int> owner = spatial_partition(positions, 2);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(owner[static_cast<std::size_t>(i)], owner[i < 10 ? 0 : 10]);
  EXPECT_NE(owner[0], owner[10]);
  // More parts than agents: some parts are empty, none has two.
  const std::vector<int> sparse = spatial_partition({positions[0], positions[1]}, 3);
  EXPECT_NE(sparse[0], sparse[1]);
}

struct SharedRun {
  RunOutcome outcome;
  long long bytes_exchanged = 0;
};

// The scenario run by `ranks` threads, each a rank of one shared run with `threads`
// solver threads; every rank's outcome must be the same, and rank 0's is returned.
SharedRun run_shared(const Scenario& scenario, int ranks, int threads) {
  const PluginRegistry plugins = plugins::builtin_plugins();
  const SolverRegistry solvers = solvers::builtin_solvers();
  testing::ThreadRanks group(ranks);
  std::vector<RunOutcome> outcomes(static_cast<std::size_t>(ranks));
  std::vector<std::thread> workers;
  for (int r = 0; r < ranks; ++r) {
    workers.emplace_back([&, r] {
      ScenarioRun run(scenario, plugins, solvers, threads, {}, group.transport(r));
      outcomes[static_cast<std::size_t>(r)] = run.run();
    });
  }
  for (auto& worker : workers) worker.join();
  for (int r = 1; r < ranks; ++r) {
    EXPECT_TRUE(testing::same_run(outcomes[0].record, outcomes[static_cast<std::size_t>(r)].record))
        << "rank " << r << " against rank 0";
  }
  return {outcomes[0], outcomes[0].record.bytes_exchanged};
}

// Everything a run records that is not a wall-clock time, beyond same_run's tracks and
// decisions: the message tallies, who heard whom, refusals, and the plugin's metrics.
void expect_same_outcome(const RunOutcome& shared, const RunOutcome& alone, const std::string& what) {
  EXPECT_TRUE(testing::same_run(shared.record, alone.record)) << what;
  const RunRecord& a = shared.record;
  const RunRecord& b = alone.record;
  EXPECT_EQ(a.messages_delivered, b.messages_delivered) << what;
  EXPECT_EQ(a.messages_lost, b.messages_lost) << what;
  EXPECT_EQ(a.predictions_delivered, b.predictions_delivered) << what;
  EXPECT_EQ(a.predictions_culled, b.predictions_culled) << what;
  EXPECT_EQ(a.heard_ever, b.heard_ever) << what;
  ASSERT_EQ(a.decisions.size(), b.decisions.size()) << what;
  for (std::size_t k = 0; k < a.decisions.size(); ++k) {
    EXPECT_EQ(a.decisions[k].refused, b.decisions[k].refused) << what << ", decision " << k;
    EXPECT_EQ(a.decisions[k].injected_failure, b.decisions[k].injected_failure) << what;
  }
  ASSERT_EQ(shared.metrics.size(), alone.metrics.size()) << what;
  for (std::size_t m = 0; m < shared.metrics.size(); ++m) {
    const double x = shared.metrics[m].value;
    const double y = alone.metrics[m].value;
    EXPECT_TRUE(x == y || (std::isnan(x) && std::isnan(y))) << what << ": " << shared.metrics[m].name;
  }
  EXPECT_EQ(b.bytes_exchanged, 0) << what;
}

void expect_shared_runs_exact(const std::string& file, const std::vector<std::string>& sets) {
  const Scenario scenario = load_scenario(testing::source_path(file), sets);
  const RunOutcome alone =
      ScenarioRun(scenario, plugins::builtin_plugins(), solvers::builtin_solvers(), 2).run();
  for (const auto& [ranks, threads] : {std::pair{2, 1}, std::pair{3, 2}}) {
    const SharedRun shared = run_shared(scenario, ranks, threads);
    const std::string what = file + " on " + std::to_string(ranks) + " ranks x " +
                             std::to_string(threads) + " threads";
    expect_same_outcome(shared.outcome, alone, what);
    EXPECT_GT(shared.bytes_exchanged, 0) << what;
  }
}

TEST(SharedRun, Table7IsTheSameToTheBitOnTwoAndThreeRanks) {
  expect_shared_runs_exact("scenarios/table7-10.yaml", {"duration_s=5", "solver={name: pre-dmpc-de}"});
}

// Lost and late messages, a leader lost (the wings take over the lead) and injected
// solver failures: every rank must follow every pair through the fault model alike.
TEST(SharedRun, IsExactUnderFaults) {
  expect_shared_runs_exact(
      "scenarios/table7-10.yaml",
      {"duration_s=6", "solver={name: de}",
       "faults={message_loss_probability: 0.3, delay_steps: 1, leader_loss_s: 2, "
       "solver_failure_probability: 0.2}"});
}

// The safety scheme: proposals rolled out on every rank, refusals decided by the
// owner's rank, committed plans kept everywhere.
TEST(SharedRun, IsExactWithTheSafetyScheme) {
  expect_shared_runs_exact("scenarios/crossing-wings.yaml",
                           {"duration_s=6", "safety=verified", "solver={name: de}"});
}

// A mission (guidance laws at 0.1 s, DMPC at 0.5 s) and a range network, on the
// rendezvous double integrators.
TEST(SharedRun, IsExactForAMissionAndARangeNetwork) {
  expect_shared_runs_exact("scenarios/paper-sim3.yaml", {"duration_s=45"});
  expect_shared_runs_exact("scenarios/rendezvous-4.yaml",
                           {"duration_s=6", "network={type: range, range_m: 6}"});
}

// Every rank steps every agent itself, so ranks whose arithmetic differs (another
// processor or libm; here, another speed limit on rank 1) must fail the run, not
// write one rank's view of it. Culling is off so that the ranks, disagreeing about
// where the agents are, still agree about which predictions to send.
TEST(SharedRun, RanksThatStepDifferentlyFailTheRun) {
  const std::vector<std::string> sets = {"duration_s=4", "network.culling=false"};
  std::vector<std::string> slower = sets;
  slower.push_back("problem.max_speed_mps=1.0");
  const std::vector<Scenario> scenarios = {
      load_scenario(testing::source_path("scenarios/rendezvous-4.yaml"), sets),
      load_scenario(testing::source_path("scenarios/rendezvous-4.yaml"), slower)};
  const PluginRegistry plugins = plugins::builtin_plugins();
  const SolverRegistry solvers = solvers::builtin_solvers();
  testing::ThreadRanks group(2);
  std::vector<std::string> errors(2);
  std::vector<std::thread> workers;
  for (int r = 0; r < 2; ++r) {
    workers.emplace_back([&, r] {
      try {
        ScenarioRun(scenarios[static_cast<std::size_t>(r)], plugins, solvers, 1, {}, group.transport(r))
            .run();
      } catch (const Error& error) {
        errors[static_cast<std::size_t>(r)] = error.what();
      }
    });
  }
  for (auto& worker : workers) worker.join();
  for (int r = 0; r < 2; ++r) {
    EXPECT_NE(errors[static_cast<std::size_t>(r)].find("ended the run in other states"), std::string::npos)
        << "rank " << r << ": " << errors[static_cast<std::size_t>(r)];
    EXPECT_NE(errors[static_cast<std::size_t>(r)].find("the same build of skein"), std::string::npos);
  }
}

}  // namespace
}  // namespace skein
