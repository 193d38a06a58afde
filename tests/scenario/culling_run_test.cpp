// Neighbour culling over whole shipped scenarios (ScenarioRun): runs are the same to
// the bit with culling on and off, under faults and a leader takeover, for the formation
// and the planar rendezvous.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "skein/scenario/scenario_run.hpp"
#include "test_support.hpp"

namespace skein {
namespace {

RunOutcome run_scenario(const std::string& file, std::vector<std::string> sets, bool culling) {
  sets.push_back(std::string("network.culling=") + (culling ? "true" : "false"));
  const Scenario scenario = load_scenario(testing::source_path(file), sets);
  return ScenarioRun(scenario, plugins::builtin_plugins(), solvers::builtin_solvers(), 2).run();
}

RunOutcome expect_culling_exact(const std::string& file, const std::vector<std::string>& sets,
                                bool expect_culled = true) {
  RunOutcome on = run_scenario(file, sets, true);
  const RunOutcome off = run_scenario(file, sets, false);
  EXPECT_TRUE(testing::same_run(on.record, off.record, testing::RunComparison::except_culling_tallies))
      << file;
  EXPECT_EQ(off.record.predictions_culled, 0) << file;
  if (expect_culled) {
    EXPECT_GT(on.record.predictions_culled, 0) << file;
  }
  EXPECT_EQ(on.record.predictions_culled + on.record.predictions_delivered,
            off.record.predictions_delivered)
      << file;
  return on;
}

// Table 7's wings start at least 30 m apart and the collision term reaches 2D = 10 m, so
// most predictions are culled, and the runs are the same to the bit.
TEST(NeighbourCulling, Table7RunsAreTheSameToTheBitWithAndWithout) {
  expect_culling_exact("scenarios/table7-10.yaml", {"duration_s=6", "solver={name: pre-dmpc-de}"});
  expect_culling_exact("scenarios/table7-40.yaml", {"duration_s=3", "solver={name: pre-dmpc-de}"});
}

// Lost and late messages: stale predictions the loop extends, and a leader lost so that
// the wings take over the lead, whose prediction they must then be handed.
TEST(NeighbourCulling, IsExactUnderLossDelayAndALeaderTakeover) {
  const RunOutcome outcome = expect_culling_exact(
      "scenarios/table7-10.yaml",
      {"duration_s=8", "faults={message_loss_probability: 0.3, delay_steps: 1, leader_loss_s: 2}"});
  int takeovers = 0;
  for (const DecisionRecord& decision : outcome.record.decisions) {
    for (const std::string& event : decision.events) takeovers += event.starts_with("leader_takeover");
  }
  EXPECT_GT(takeovers, 0);  // the wings did take over the lead
}

// A planar separation term on double integrators (the rendezvous plugin), and a range
// network.
TEST(NeighbourCulling, IsExactForThePlanarRendezvous) {
  expect_culling_exact("scenarios/rendezvous-4.yaml", {"duration_s=6"}, false);
  expect_culling_exact("scenarios/rendezvous-4.yaml",
                       {"duration_s=6", "network={type: range, range_m: 6}"}, false);
}

}  // namespace
}  // namespace skein
