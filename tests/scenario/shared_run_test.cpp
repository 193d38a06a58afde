// Whole shipped scenarios (ScenarioRun) shared by 2 or 3 ranks (threads here; MPI
// ranks in tests/mpi): rank 0 records exactly what one process records, with faults and
// the safety scheme too, the others their own agents' decisions of it, and ranks that
// step differently fail the run.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "skein/framework/error.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "test_support.hpp"
#include "thread_ranks.hpp"

namespace skein {
namespace {

struct SharedRun {
  RunOutcome outcome;
  long long bytes_exchanged = 0;
};

// Rank r's record (r > 0) against rank 0's: its part of the run (part_of_run), with
// no metrics. `others` collects the places (agent, time) of the decisions the ranks
// other than 0 recorded, which no two may share.
void expect_part_of_run(const RunOutcome& rank0, const RunOutcome& part, int r,
                        std::set<std::pair<int, double>>& others) {
  const std::string what = "rank " + std::to_string(r) + " against rank 0";
  EXPECT_TRUE(testing::part_of_run(rank0.record, part.record)) << what;
  EXPECT_TRUE(part.metrics.empty()) << what;
  for (const DecisionRecord& d : part.record.decisions) {
    EXPECT_TRUE(others.insert({d.agent_id, d.time_s}).second) << what;
  }
}

// The scenario run by `ranks` threads, each a rank of one shared run with `threads`
// solver threads; rank 0's outcome is returned, and the others hold their parts of it.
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
  std::set<std::pair<int, double>> others;
  for (int r = 1; r < ranks; ++r) {
    expect_part_of_run(outcomes[0], outcomes[static_cast<std::size_t>(r)], r, others);
  }
  // Rank 0 decided some agents too, and recorded their decisions alone.
  EXPECT_LT(others.size(), outcomes[0].record.decisions.size());
  return {outcomes[0], outcomes[0].record.bytes_exchanged};
}

// The same record (same_run: everything but wall-clock times and the bytes exchanged)
// and the same plugin metrics; one process sends nothing.
void expect_same_outcome(const RunOutcome& shared, const RunOutcome& alone, const std::string& what) {
  EXPECT_TRUE(testing::same_run(shared.record, alone.record)) << what;
  ASSERT_EQ(shared.metrics.size(), alone.metrics.size()) << what;
  for (std::size_t m = 0; m < shared.metrics.size(); ++m) {
    const double x = shared.metrics[m].value;
    const double y = alone.metrics[m].value;
    EXPECT_TRUE(x == y || (std::isnan(x) && std::isnan(y))) << what << ": " << shared.metrics[m].name;
  }
  EXPECT_EQ(alone.record.bytes_exchanged, 0) << what;
}

// Each rank's share (RunRecord::process_shares): one a rank, owning every agent between
// them at the end, sending the bytes of the run between them, the records (decisions and
// samples) at the end among them. Returns the halo received.
long long expect_shares_add_up(const RunRecord& record, int ranks, const std::string& what) {
  EXPECT_EQ(record.process_shares.size(), static_cast<std::size_t>(ranks)) << what;
  int agents = 0;
  long long bytes = 0;
  long long halo = 0;
  for (std::size_t r = 0; r < record.process_shares.size(); ++r) {
    const auto& share = record.process_shares[r];
    EXPECT_GT(share.agents_at_end, 0) << what;
    // Each rank but 0 sends rank 0 its agents' decisions and samples at the end, as part
    // of what it sends; rank 0 sends the others only how many rounds and records of
    // decisions it has to send (two 8-byte counts to each).
    if (r == 0) {
      EXPECT_EQ(share.record_bytes_sent, 16LL * (ranks - 1)) << what;
    } else {
      EXPECT_GT(share.record_bytes_sent, 0) << what << ", rank " << r;
      EXPECT_LT(share.record_bytes_sent, share.bytes_sent) << what << ", rank " << r;
    }
    agents += share.agents_at_end;
    bytes += share.bytes_sent;
    halo += share.halo_predictions;
  }
  EXPECT_EQ(agents, record.agent_count()) << what;
  EXPECT_EQ(bytes, record.bytes_exchanged) << what;
  return halo;
}

using Shapes = std::vector<std::pair<int, int>>;  // ranks x threads

// Whether agents must move between ranks during the run (the partition is redone).
enum class Moves { any, some };

// Returns the halo predictions the ranks received, over the shapes.
long long expect_shared_runs_exact(const std::string& file, const std::vector<std::string>& sets,
                                   const Shapes& shapes = {{2, 1}, {3, 2}},
                                   Moves moves = Moves::any) {
  const Scenario scenario = load_scenario(testing::source_path(file), sets);
  const RunOutcome alone =
      ScenarioRun(scenario, plugins::builtin_plugins(), solvers::builtin_solvers(), 2).run();
  EXPECT_EQ(alone.record.agents_moved, 0) << "one process moves nothing";
  EXPECT_TRUE(alone.record.process_shares.empty());
  long long halo = 0;
  for (const auto& [ranks, threads] : shapes) {
    const SharedRun shared = run_shared(scenario, ranks, threads);
    const std::string what = file + " on " + std::to_string(ranks) + " ranks x " +
                             std::to_string(threads) + " threads";
    expect_same_outcome(shared.outcome, alone, what);
    EXPECT_GT(shared.bytes_exchanged, 0) << what;
    halo += expect_shares_add_up(shared.outcome.record, ranks, what);
    if (moves == Moves::some) {
      EXPECT_GT(shared.outcome.record.agents_moved, 0) << what;
    }
  }
  return halo;
}

// The partition redone every decision period, so that agents move between ranks many
// times a run, each with its controller's state: warm starts and populations, whom a wing
// follows after the leader is lost (its cost swapped), a mission's phase and plan, the
// committed plans of the safety scheme. 2, 3 and 4 ranks; each must be one process's run.
const Shapes kMovingShapes = {{2, 1}, {3, 1}, {4, 1}};

TEST(SharedRun, IsExactWhileAgentsMoveBetweenRanksUnderFaults) {
  expect_shared_runs_exact(
      "scenarios/table7-10.yaml",
      {"duration_s=10", "solver={name: pre-dmpc-de}", "processes.repartition_every_s=0.5",
       "problem.leader_timeout_s=1",
       "faults={message_loss_probability: 0.3, delay_steps: 1, leader_loss_s: 1}"},
      kMovingShapes, Moves::some);
}

TEST(SharedRun, IsExactWhileAgentsMoveBetweenRanksOnAMission) {
  expect_shared_runs_exact("scenarios/paper-sim3.yaml",
                           {"duration_s=45", "processes.repartition_every_s=0.5"}, kMovingShapes,
                           Moves::some);
}

TEST(SharedRun, IsExactWhileAgentsMoveBetweenRanksWithTheSafetyScheme) {
  expect_shared_runs_exact(
      "scenarios/crossing-wings.yaml",
      {"duration_s=6", "safety=verified", "processes.repartition_every_s=0.5"},
      kMovingShapes, Moves::some);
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

// A hundred vehicles on a range network with lost and late messages: every rank finds
// who can hear whom through its own spatial index (reach_index.hpp), and all must agree
// with one process about every pair, heard or out of range.
TEST(SharedRun, IsExactForAFleetOnALossyRangeNetwork) {
  // Wings near a cut read neighbours of another rank: those predictions are its halo.
  const long long halo = expect_shared_runs_exact("scenarios/fleet-100.yaml",
                           {"duration_s=2", "network={type: range, range_m: 400}",
                            "faults={message_loss_probability: 0.2, delay_steps: 1}"});
  EXPECT_GT(halo, 0);
}

// A local run (dmpc_loop.cpp): on a range network each rank steps and hears for its own
// wings alone and learns only the wings within range of its own, its halo. Here the
// wings move between ranks (two groups swap sides) with their controllers, their
// broadcasts and what they heard, under lost and late messages and the leader lost;
// on 2, 3 and 4 ranks it is one process's run.
TEST(SharedRun, IsExactWhileAgentsMoveBetweenRanksOfALocalRun) {
  const long long halo = expect_shared_runs_exact(
      "scenarios/group-swap.yaml",
      {"duration_s=12", "safety=none", "network={type: range, range_m: 120}",
       "processes.repartition_every_s=0.5", "problem.leader_timeout_s=1",
       "faults={message_loss_probability: 0.2, delay_steps: 1, leader_loss_s: 1}"},
      kMovingShapes, Moves::some);
  EXPECT_GT(halo, 0);
}

// In a fleet spread wider than the network's range, each rank learns the broadcasts of
// the others' wings near its own only: fewer than half of what it would learn of all.
TEST(SharedRun, ALocalRunLearnsTheBroadcastsOfItsHaloOnly) {
  const Scenario scenario =
      load_scenario(testing::source_path("scenarios/fleet-100.yaml"),
                    {"duration_s=2", "network={type: range, range_m: 120}",
                     "faults={message_loss_probability: 0.2, delay_steps: 1}"});
  const RunOutcome alone =
      ScenarioRun(scenario, plugins::builtin_plugins(), solvers::builtin_solvers(), 2).run();
  // Every decision publishes a broadcast.
  const auto published = static_cast<long long>(alone.record.decisions.size());
  for (const int ranks : {2, 4}) {
    const SharedRun shared = run_shared(scenario, ranks, 1);
    const std::string what = "fleet-100 on " + std::to_string(ranks) + " ranks";
    expect_same_outcome(shared.outcome, alone, what);
    for (const auto& share : shared.outcome.record.process_shares) {
      EXPECT_GT(share.halo_predictions, 0) << what;
      EXPECT_LT(share.halo_predictions, published / 2) << what;
    }
  }
}

// On an all-to-all network every rank steps every agent itself, so ranks whose
// arithmetic differs (another processor or libm; here, another speed limit on rank 1)
// must fail the run, not write one rank's view of it. Culling is off so that the ranks, disagreeing
// about where the agents are, still agree about which predictions to send.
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
