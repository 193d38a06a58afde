// Leaving the orbit (orbit_exit.hpp): phase windows, the fold model on the paper's
// orbit, the predicted exit's decision, and the exit keys of a scenario.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "skein/formation/mission.hpp"
#include "skein/formation/orbit_exit.hpp"
#include "skein/framework/error.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "test_support.hpp"

namespace skein::formation {
namespace {

using ::testing::HasSubstr;

using testing::kDeg;

TEST(OrbitExit, WindowsRunCounterClockwiseAndMayWrapThroughHalfATurn) {
  const PhaseWindow past_bearing{90.0 * kDeg, 135.0 * kDeg};
  EXPECT_NEAR(window_width_rad(past_bearing), 45.0 * kDeg, 1e-12);
  EXPECT_TRUE(in_window(100.0 * kDeg, past_bearing));
  EXPECT_FALSE(in_window(-100.0 * kDeg, past_bearing));
  const PhaseWindow behind{170.0 * kDeg, -170.0 * kDeg};  // through 180
  EXPECT_NEAR(window_width_rad(behind), 20.0 * kDeg, 1e-12);
  EXPECT_TRUE(in_window(179.0 * kDeg, behind));
  EXPECT_TRUE(in_window(-175.0 * kDeg, behind));
  EXPECT_FALSE(in_window(0.0, behind));
  EXPECT_NEAR(window_width_rad(PhaseWindow{}), 2.0 * std::numbers::pi, 1e-12);
  EXPECT_TRUE(in_window(0.3, PhaseWindow{}));
}

TEST(OrbitExit, ThePhaseIsTheLeadersHeadingFromTheBearingCounterClockwise) {
  Eigen::VectorXd leader = Eigen::VectorXd::Zero(6);
  leader[FixedWing::heading] = 90.0 * kDeg;  // north, the destination due east
  EXPECT_NEAR(exit_phase_rad(leader, {1000.0, 0.0}), 90.0 * kDeg, 1e-12);
  leader[FixedWing::heading] = -30.0 * kDeg;
  EXPECT_NEAR(exit_phase_rad(leader, {1000.0, 0.0}), -30.0 * kDeg, 1e-12);
  EXPECT_NEAR(exit_phase_rad(leader, {0.0, -1000.0}), 60.0 * kDeg, 1e-12);
}

// Simulation 1's fleet on its 100 m orbit: five vehicles at 60 m/s (70 at most), 60 m
// apart, into the gable, DMPC's 5 x 0.5 s horizon.
FoldModel paper_sim1_fold() {
  FoldModel model;
  model.orbit.centre_m = {300.0, 100.0};
  model.orbit.radius_m = 100.0;
  model.destination_m = {5000.0, 0.0};
  VehicleLimits limits;
  limits.max_speed_mps = 70.0;
  model.string.push_back({60.0, limits, std::nullopt});
  for (const Eigen::Vector3d& slot : {Eigen::Vector3d(-50, 50, 0), Eigen::Vector3d(-50, -50, 0),
                                     Eigen::Vector3d(-100, 100, 0), Eigen::Vector3d(-100, -100, 0)}) {
    model.string.push_back({60.0, limits, slot});
  }
  model.pursuit_gain_per_s = 1.0 / 2.5;
  return model;
}

// Measured with the mission itself (docs/results.md): leaving at -95 deg, where the
// fleet is first ready, the fold takes 19.9 s; leaving at 94-146 deg, 10.2-11.6 s. The
// model ranks them the same way.
TEST(OrbitExit, TheModelFoldsFasterPastTheBearingThanShortOfIt) {
  const FoldModel model = paper_sim1_fold();
  const double short_of_it = predicted_fold_s(model, -95.2 * kDeg);
  const double past_it = predicted_fold_s(model, 93.6 * kDeg);
  EXPECT_NEAR(short_of_it, 21.2, 0.5);
  EXPECT_NEAR(past_it, 12.1, 0.5);
  const FoldTable table(model, kFoldTableSamples);
  EXPECT_NEAR(table.at(93.6 * kDeg), past_it, 0.2);
  const double best = table.best_phase_rad();
  EXPECT_GT(best, 60.0 * kDeg);
  EXPECT_LT(best, 150.0 * kDeg);
  // Every phase folds within the model's limit on this orbit.
  for (int d = -180; d < 180; d += 5) EXPECT_TRUE(std::isfinite(table.at(d * kDeg))) << d;
}

// The table interpolates across the seam at +-180 deg, and a clockwise orbit mirrors the
// counter-clockwise one: the same fleet mirrored in the runway's line folds in the same
// time from the mirrored phase.
TEST(OrbitExit, TheTableWrapsAndAClockwiseOrbitMirrorsTheModel) {
  const FoldModel ccw = paper_sim1_fold();
  const FoldTable table(ccw, kFoldTableSamples);
  const double below = table.at(179.0 * kDeg);
  const double above = table.at(-180.0 * kDeg);
  const double between = table.at(179.5 * kDeg);
  EXPECT_GE(between, std::min(below, above) - 1e-9);
  EXPECT_LE(between, std::max(below, above) + 1e-9);
  FoldModel cw = ccw;
  cw.orbit.centre_m.y() = -cw.orbit.centre_m.y();
  cw.orbit.counter_clockwise = false;
  cw.destination_m.y() = -cw.destination_m.y();
  for (auto& vehicle : cw.string) {
    if (vehicle.slot_m) vehicle.slot_m->y() = -vehicle.slot_m->y();
  }
  for (const double phase_deg : {-95.2, 0.0, 93.6, 146.0}) {
    EXPECT_NEAR(predicted_fold_s(cw, -phase_deg * kDeg), predicted_fold_s(ccw, phase_deg * kDeg),
                0.11)
        << phase_deg;
  }
  // On the clockwise orbit the phase falls: the rule looks the other way round.
  const FoldTable mirrored(cw, kFoldTableSamples);
  EXPECT_FALSE(leave_now_is_best(mirrored, 95.2 * kDeg, -0.6, 0.5));
  EXPECT_TRUE(leave_now_is_best(mirrored, -93.6 * kDeg, -0.6, 0.5));
}

TEST(OrbitExit, ThePredictedRuleWaitsForAShorterFoldOnlyWhenItPaysForTheWait) {
  const FoldTable table(paper_sim1_fold(), kFoldTableSamples);
  const double rate = 60.0 / 100.0;  // rad/s, counter-clockwise
  // Ready at -95 deg: waiting 5.5 s for about 94 deg saves more than it costs.
  EXPECT_FALSE(leave_now_is_best(table, -95.2 * kDeg, rate, 0.5));
  EXPECT_TRUE(leave_now_is_best(table, 93.6 * kDeg, rate, 0.5));
  // A stopped leader never gets anywhere by waiting.
  EXPECT_TRUE(leave_now_is_best(table, -95.2 * kDeg, 0.0, 0.5));
}

using testing::run_shipped;

// Simulation 1 with the predicted exit: ready at 20.5 s with the leader at -95 deg, the
// fleet circles on to 26 s and leaves at 94 deg; stable at 37.6 s against 40.4 s when it
// leaves at once (seeds 1-5 the same to 0.1 s). Two seeds here.
TEST(OrbitExit, ThePredictedExitFormsSoonerOnThePapersOrbit) {
  for (const std::string seed : {"1", "2"}) {
    const RunOutcome ready = run_shipped("scenarios/paper-sim1-circular.yaml", {"seed=" + seed});
    const RunOutcome predicted = run_shipped("scenarios/paper-sim1-circular.yaml",
                                             {"seed=" + seed, "problem.mission.exit_phase=auto"});
    EXPECT_DOUBLE_EQ(testing::metric(ready, "assembly_end_time_s"), 20.5);
    EXPECT_NEAR(testing::metric(ready, "exit_phase_deg"), -95.2, 0.5);
    EXPECT_DOUBLE_EQ(testing::metric(predicted, "assembly_end_time_s"), 26.0);
    EXPECT_NEAR(testing::metric(predicted, "exit_phase_deg"), 93.6, 0.5);
    EXPECT_LT(testing::metric(predicted, "fold_time_s"), 13.0) << "seed " << seed;
    EXPECT_GT(testing::metric(ready, "fold_time_s"), 18.0) << "seed " << seed;
    EXPECT_LT(testing::metric(predicted, "stable_time_s"),
              testing::metric(ready, "stable_time_s") - 2.0)
        << "seed " << seed;
    EXPECT_EQ(testing::metric(predicted, "ticks_below_D"), 0.0);
    EXPECT_LT(testing::metric(predicted, "max_wing_error_after_stable_m"), 5.0);
  }
}

TEST(OrbitExit, AWindowIsWhereTheFleetLeaves) {
  const RunOutcome outcome = run_shipped("scenarios/paper-sim1-circular.yaml",
                                         {"problem.mission.exit_phase_deg=[120, 140]"});
  const double phase = testing::metric(outcome, "exit_phase_deg");
  EXPECT_GE(phase, 120.0);
  EXPECT_LE(phase, 140.0);
  EXPECT_LT(testing::metric(outcome, "fold_time_s"), 13.0);
}

std::string exit_error(const std::vector<std::string>& sets,
                       const std::string& file = "scenarios/paper-sim1-circular.yaml") {
  return testing::error_of([&] { run_shipped(file, sets); });
}

TEST(OrbitExit, ExitKeysThatCannotWorkAreRefusedByName) {
  EXPECT_THAT(exit_error({"problem.mission.exit_phase_deg=[90, 100]"}),
              HasSubstr("key 'problem.mission.exit_phase_deg': the window is 10 deg wide, but "
                        "the leader's exit phase turns up to 17.5623 deg between two DMPC "
                        "steps"));
  EXPECT_THAT(exit_error({"problem.mission.exit_heading_tolerance_deg=5"}),
              HasSubstr("key 'problem.mission.exit_heading_tolerance_deg': the window is 10 deg "
                        "wide"));
  EXPECT_THAT(exit_error({"problem.mission.exit_phase_deg=[90, 135]",
                          "problem.mission.exit_phase=auto"}),
              HasSubstr("give one of exit_heading_tolerance_deg, exit_phase_deg and "
                        "exit_phase: auto"));
  EXPECT_THAT(exit_error({"problem.mission.exit_phase_deg=[90, 90]"}),
              HasSubstr("key 'problem.mission.exit_phase_deg': [from, to] must differ"));
  EXPECT_THAT(exit_error({"problem.mission.exit_phase=auto", "problem.destination_m=[400, 100]"}),
              HasSubstr("key 'problem.mission.exit_phase': an exit phase needs the destination "
                        "more than 2 R (200 m) from the orbit's centre; it is 100 m"));
  EXPECT_THAT(exit_error({"problem.mission.exit_phase=soon"}),
              HasSubstr("key 'problem.mission.exit_phase': unknown"));
  EXPECT_THAT(exit_error({"problem.mission.exit_phase_deg=[90, 200]"}),
              HasSubstr("key 'problem.mission.exit_phase_deg': must be two angles in [-180, "
                        "180] deg, [from, to] counter-clockwise; got 200"));
  EXPECT_THAT(exit_error({"problem.mission.exit_phase_deg=[90]"}),
              HasSubstr("key 'problem.mission.exit_phase_deg'"));
  EXPECT_THAT(exit_error({"problem.mission.exit_phase=auto"}, "scenarios/paper-sim1-linear.yaml"),
              HasSubstr("'exit_phase' applies to circle assembly only"));
}

}  // namespace
}  // namespace skein::formation
