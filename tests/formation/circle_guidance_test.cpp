// CTFAP circle guidance (SPEC section 2): the adaptive lambda interval against its
// formula, the empty-interval reading, a vehicle that reaches the orbit within 1 % and
// stays, and Fig. 2's story — fixed lambda 0.1 makes the 200 m/s vehicle oscillate
// where the adaptive law settles.
#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "skein/formation/circle_guidance.hpp"
#include "skein/framework/error.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "test_support.hpp"

namespace skein::formation {
namespace {

using ::testing::HasSubstr;

TEST(LambdaInterval, MatchesTheFormula) {
  // 100 m/s, 0.1 s, R = 100 m, a = 1 %: [2 asin(0.05), 2 asin(sqrt(1 - 0.99^2))].
  const LambdaInterval i = lambda_interval(100.0, 0.1, 100.0, 0.01);
  EXPECT_NEAR(i.lower_rad, 2.0 * std::asin(0.05), 1e-15);
  EXPECT_NEAR(i.lower_rad, 0.1000417, 1e-7);  // Fig. 2's fixed 0.1 is this bound
  EXPECT_NEAR(i.upper_rad, 2.0 * std::asin(std::sqrt(1.0 - 0.99 * 0.99)), 1e-15);
  EXPECT_NEAR(i.upper_rad, 0.2831, 1e-4);
  EXPECT_FALSE(i.empty());
  EXPECT_DOUBLE_EQ(i.choice_rad(), 0.5 * (i.lower_rad + i.upper_rad));
  // At 200 m/s the lower bound doubles, past Fig. 2's fixed 0.1.
  EXPECT_NEAR(lambda_interval(200.0, 0.1, 100.0, 0.01).lower_rad, 2.0 * std::asin(0.1), 1e-15);
}

TEST(LambdaInterval, AnEmptyIntervalFallsBackToItsLowerBound) {
  // SPEC: with dt = 0.5 s, 60 m/s and R = 100 m the interval is empty.
  const LambdaInterval i = lambda_interval(60.0, 0.5, 100.0, 0.01);
  EXPECT_TRUE(i.empty());
  EXPECT_DOUBLE_EQ(i.choice_rad(), i.lower_rad);
  EXPECT_NEAR(i.lower_rad, 2.0 * std::asin(0.15), 1e-15);
  // A step longer than the diameter: the lower bound is half a turn.
  EXPECT_DOUBLE_EQ(lambda_interval(300.0, 1.0, 100.0, 0.01).lower_rad, std::numbers::pi);
  try {
    lambda_interval(60.0, 0.1, 100.0, 1.5);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("tolerance in (0, 1)"));
  }
}

RunOutcome run_fig2(const std::vector<std::string>& sets) {
  const Scenario scenario =
      load_scenario(testing::source_path("scenarios/fig2-fixed-vs-adaptive.yaml"), sets);
  ScenarioRun run(scenario, plugins::builtin_plugins(), solvers::builtin_solvers(), 1);
  return run.run();
}

// A vehicle at the mission's 60 m/s, from the ground, 36 deg/s: measured, it climbs and
// joins the 100 m orbit within 1 % at 10.6 s and stays (final error 0.07 %).
TEST(CircleGuidance, AVehicleReachesTheOrbitWithinOnePercentAndStays) {
  const RunOutcome outcome =
      run_fig2({"problem.vehicles=[{name: v60, start_m: [-300, -200, 0], expected_speed_mps: 60}]",
                "problem.vehicle_defaults.max_heading_rate_dps=36"});
  const double converged = testing::metric(outcome, "circle_converged_time_s.v60");
  EXPECT_LT(converged, 20.0);
  EXPECT_LT(testing::metric(outcome, "tracking_error_final.v60"), 0.01);
  EXPECT_LT(testing::metric(outcome, "tracking_error_spread_last_10s.v60"), 1e-6);
  EXPECT_EQ(testing::metric(outcome, "lambda_interval_empty_ticks.v60"), 0.0);
  // The controller reported reaching the orbit once, when the metric says it converged.
  std::vector<std::pair<double, std::string>> events;
  for (const auto& d : outcome.record.decisions) {
    for (const auto& e : d.events) events.emplace_back(d.time_s, e);
  }
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().second, "orbit_reached");
  EXPECT_NEAR(events.back().first, converged, 0.15);
}

// Measured (seed-free: guidance is deterministic), over the last 10 s of 60:
//   fixed 0.1, 200 m/s: tracking error swings by 0.67 (0.7 % to 67 %), never converges;
//   adaptive, 200 m/s: settles on a circle 4.2 % off R, spread 7e-16;
//   adaptive, 100 m/s: settles 1.02 % off R; fixed 0.1, 100 m/s: 0.98 %, converged.
TEST(CircleGuidance, FixedLambdaMakesTheFastVehicleOscillateWhereTheAdaptiveLawSettles) {
  const RunOutcome fixed = run_fig2({"problem.assembly.lambda=0.1"});
  EXPECT_GT(testing::metric(fixed, "tracking_error_spread_last_10s.v200"), 0.3);
  EXPECT_TRUE(std::isnan(testing::metric(fixed, "circle_converged_time_s.v200")));

  const RunOutcome adaptive = run_fig2({});
  EXPECT_LT(testing::metric(adaptive, "tracking_error_spread_last_10s.v200"), 1e-6);
  EXPECT_LT(testing::metric(adaptive, "tracking_error_final.v200"), 0.05);
  EXPECT_LT(testing::metric(adaptive, "tracking_error_spread_last_10s.v100"), 1e-6);
  EXPECT_LT(testing::metric(adaptive, "tracking_error_final.v100"), 0.011);
}

// Aiming from the position one guidance step ahead removes the model's one-step lag:
// measured, both vehicles converge within 1 % (v100 at 2.9 s, v200 at 1.5 s).
TEST(CircleGuidance, AimingAheadBringsBothFig2VehiclesWithinOnePercent) {
  const RunOutcome outcome = run_fig2({"problem.assembly.aim_ahead=true"});
  EXPECT_LT(testing::metric(outcome, "circle_converged_time_s.v100"), 10.0);
  EXPECT_LT(testing::metric(outcome, "circle_converged_time_s.v200"), 10.0);
}

TEST(CircleGuidance, BadAssemblySettingsNameTheirKey) {
  const auto message = [](const std::vector<std::string>& sets) {
    try {
      run_fig2(sets);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message({"problem.assembly.lambda=fast"}),
              HasSubstr("key 'problem.assembly.lambda': expected 'adaptive' or a real number in "
                        "(0, pi), got 'fast'"));
  EXPECT_THAT(message({"problem.assembly.lambda=4"}),
              HasSubstr("key 'problem.assembly.lambda': must be in (0, pi) (got 4)"));
  EXPECT_THAT(message({"problem.assembly.orbit.direction=up"}),
              HasSubstr("unknown direction 'up'; valid: ccw, cw"));
  EXPECT_THAT(message({"problem.destination_m=[5000, 0]"}),
              HasSubstr("'destination_m' does not apply with 'assembly'"));
}

}  // namespace
}  // namespace skein::formation
