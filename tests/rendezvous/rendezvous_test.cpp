#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "skein/framework/error.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "skein/rendezvous/double_integrator.hpp"
#include "skein/rendezvous/rendezvous_costs.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "test_support.hpp"

namespace skein::rendezvous {
namespace {

using ::testing::HasSubstr;

// Own plan: at rest at the origin then (1, 0), (2, 0); one neighbour predicted at
// (3, 0) throughout. Horizon N = 2.
struct TinyCase {
  Horizon horizon{2, 1.0};
  DoubleIntegrator dynamics{5.0, 10.0};
  Eigen::MatrixXd states = (Eigen::MatrixXd(4, 3) << 0, 1, 2,  //
                            0, 0, 0,                           //
                            0, 1, 1,                           //
                            0, 0, 0)
                               .finished();
  Eigen::MatrixXd controls = (Eigen::MatrixXd(2, 2) << 1, 0,  //
                              0.5, 0)
                                 .finished();
  std::vector<NeighbourPrediction> neighbours{
      {1, Eigen::MatrixXd::Zero(4, 3),
       (Eigen::Matrix3Xd(3, 3) << 3, 3, 3, 0, 0, 0, 0, 0, 0).finished()}};
  Eigen::MatrixXd previous = (Eigen::MatrixXd(4, 3) << 0, 1, 1,  //
                              0, 1, 0,                           //
                              0, 0, 0,                           //
                              0, 0, 0)
                                 .finished();
  Eigen::Ref<const Eigen::MatrixXd> states_view{states};
  Eigen::Ref<const Eigen::MatrixXd> controls_view{controls};
  CostContext context(bool with_previous) const {
    return {0,           0.0,           horizon,    dynamics,
            states_view, controls_view, neighbours, with_previous ? &previous : nullptr};
  }
};

TEST(RendezvousCosts, EachTermMatchesAHandComputedValue) {
  const TinyCase c;
  const Eigen::Vector2d goal(2.0, 1.0);
  EXPECT_DOUBLE_EQ(TerminalTerm(goal).value(c.context(false)), 1.0);        // (2,0)->(2,1)
  EXPECT_DOUBLE_EQ(TerminalSpeedTerm().value(c.context(false)), 1.0);       // v = (1, 0)
  EXPECT_DOUBLE_EQ(TrackingTerm(goal).value(c.context(false)), 2.0 + 1.0);  // q = 1, 2
  EXPECT_DOUBLE_EQ(EffortTerm().value(c.context(false)), 1.0 + 0.25);
  // Distances to the neighbour at (3, 0): 2 after q = 1, 1 after q = 2; activation 2.5
  // gives intrusions 0.5 and 1.5.
  EXPECT_DOUBLE_EQ(CollisionTerm(2.5).value(c.context(false)), 0.25 + 2.25);
  EXPECT_DOUBLE_EQ(CollisionTerm(0.5).value(c.context(false)), 0.0);
  // Deviation from the previous prediction: (1,0) vs (1,1) and (2,0) vs (1,0).
  EXPECT_DOUBLE_EQ(ConsistencyTerm().value(c.context(true)), 1.0 + 1.0);
  EXPECT_DOUBLE_EQ(ConsistencyTerm().value(c.context(false)), 0.0);
}

TEST(RendezvousCosts, ClosestApproachSeesPassingBetweenSamples) {
  // Offsets (-2, 0.5) then (2, 0.5): the pair passes 0.5 m apart halfway.
  using V = Eigen::Vector2d;
  EXPECT_NEAR(closest_approach_m(V(-2.0, 0.5), V(2.0, 0.5)), 0.5, 1e-12);
  EXPECT_NEAR(closest_approach_m(V(3.0, 4.0), V(6.0, 8.0)), 5.0, 1e-12);  // receding
  EXPECT_NEAR(closest_approach_m(V(1.0, 0.0), V(1.0, 0.0)), 1.0, 1e-12);  // no relative motion
}

const std::string kScenario = testing::source_path("scenarios/rendezvous-4.yaml");

RunOutcome run_rendezvous(const std::vector<std::string>& sets, int threads = 1) {
  const Scenario scenario = load_scenario(kScenario, sets);
  ScenarioRun run(scenario, plugins::builtin_plugins(), solvers::builtin_solvers(), threads);
  return run.run();
}

// The paths of all four cross the centre. Measured over seeds 1-12: every run arrives
// (within 0.5 m) by 30.4 s and no pair comes closer than 4.5 m; the safety distance is 2 m.
TEST(Rendezvous, FourAgentsSwapCornersWithoutComingCloserThanTheSafetyDistance) {
  for (const std::string seed : {"1", "4", "7"}) {
    const RunOutcome outcome = run_rendezvous({"seed=" + seed});
    EXPECT_LT(testing::metric(outcome, "final_max_goal_error_m"), 0.5) << "seed " << seed;
    EXPECT_FALSE(std::isnan(testing::metric(outcome, "arrival_time_s"))) << "seed " << seed;
    EXPECT_LT(testing::metric(outcome, "arrival_time_s"), 35.0) << "seed " << seed;
    EXPECT_GE(min_separation(outcome.record).min_distance_m, 2.0) << "seed " << seed;
    EXPECT_EQ(testing::metric(outcome, "ticks_below_safety"), 0.0) << "seed " << seed;
    for (const auto& d : outcome.record.decisions) EXPECT_FALSE(d.fell_back);
  }
}

// swap-8: eight robots cross the centre at once to the point opposite, under
// `safety: verified` (the scenario's default, D the plugin's 2 m safety distance, margin
// 0.25 m). Each seed finishes: no deadlock in the symmetric encounter, the rotating
// priority breaks the tie. `scripts/safety-liveness --scenario scenarios/swap-8.yaml
// --keep-safety --metric arrival_time_s` runs 20 seeds (docs/reliability.md).
TEST(Rendezvous, EightRobotsSwapThroughTheCentreInEverySeedUnderTheSafetyScheme) {
#ifdef __SANITIZE_ADDRESS__
  // A seed takes about 100 s under AddressSanitizer (2 s in Release): one is enough
  // there to catch a memory error, and the Release stage runs all three.
  const std::vector<std::string> seeds{"1"};
#else
  const std::vector<std::string> seeds{"1", "2", "3"};
#endif
  for (const std::string& seed : seeds) {
    const Scenario scenario =
        load_scenario(testing::source_path("scenarios/swap-8.yaml"), {"seed=" + seed});
    const RunOutcome outcome =
        ScenarioRun(scenario, plugins::builtin_plugins(), solvers::builtin_solvers(), 2).run();
    EXPECT_TRUE(outcome.safety.starts_with("verified: separation 2 m, no floor, margin 0.25 m"))
        << outcome.safety;
    EXPECT_FALSE(std::isnan(testing::metric(outcome, "arrival_time_s"))) << "seed " << seed;
    EXPECT_LT(testing::metric(outcome, "final_max_goal_error_m"), 0.5) << "seed " << seed;
    EXPECT_GE(min_separation(outcome.record).min_distance_m, 2.0) << "seed " << seed;
  }
}

TEST(Rendezvous, TheSameSeedGivesIdenticalTrajectoriesForAnyThreadCount) {
  const std::vector<std::string> shorter{"duration_s=6"};
  const RunOutcome one = run_rendezvous(shorter, 1);
  const RunOutcome again = run_rendezvous(shorter, 1);
  const RunOutcome two = run_rendezvous(shorter, 2);
  ASSERT_EQ(one.record.tick_count(), 61);
  ASSERT_EQ(one.record.decisions.size(), 4u * 12u);  // every 0.5 s for t < 6 s
  EXPECT_TRUE(testing::same_run(one.record, again.record));
  EXPECT_TRUE(testing::same_run(one.record, two.record));
  std::vector<std::string> other_seed = shorter;
  other_seed.push_back("seed=8");
  const RunOutcome different = run_rendezvous(other_seed, 1);
  EXPECT_FALSE(testing::same_run(one.record, different.record));
  EXPECT_NE(one.record.states[0].back(), different.record.states[0].back());
}

// NLopt's random generator is per thread and seeded per solve: a stochastic NLopt
// algorithm repeats for any thread count too.
TEST(Rendezvous, AStochasticNloptRunIsTheSameForAnyThreadCount) {
  const std::vector<std::string> sets{
      "duration_s=3", "solver={name: nlopt:isres, options: {max_evaluations: 400}}"};
  const RunOutcome one = run_rendezvous(sets, 1);
  const RunOutcome two = run_rendezvous(sets, 2);
  ASSERT_EQ(one.record.decisions.size(), 4u * 6u);
  EXPECT_TRUE(testing::same_run(one.record, two.record));
}

TEST(Rendezvous, ScenarioErrorsNameTheKey) {
  const auto message = [](const std::vector<std::string>& sets) {
    try {
      run_rendezvous(sets);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(
      message({"problem.goal.shape=triangle"}),
      HasSubstr("key 'problem.goal.shape': unknown shape 'triangle'; valid: point, polygon"));
  EXPECT_THAT(
      message({"problem.agents=[{position_m: [0, 0], slot: 0}, {position_m: [5, 0], slot: 0}]"}),
      HasSubstr("slot 0 is taken by another agent"));
  EXPECT_THAT(message({"problem.max_speed_mps=0"}),
              HasSubstr("key 'problem.max_speed_mps': must be > 0"));
  EXPECT_THAT(message({"problem.speed=3"}), HasSubstr("key 'problem.speed': unknown key"));
  EXPECT_THAT(message({"problem.agents[2].speed=3"}),
              HasSubstr("key 'problem.agents[2].speed': unknown key; valid keys here: name, "
                        "position_m, velocity_mps, slot"));
  EXPECT_THAT(message({"problem.agents[1].slot=-1"}),
              HasSubstr("key 'problem.agents[1].slot': must be >= 0 (got -1)"));
  EXPECT_THAT(message({"problem.agents[1].slot=4"}),
              HasSubstr("key 'problem.agents[1].slot': must be in [0, 3]"));
  EXPECT_THAT(message({"problem.agents=[]"}),
              HasSubstr("key 'problem.agents': needs at least one agent"));
  EXPECT_THAT(message({"problem.goal={shape: point, center_m: [0, 0], radius_m: 3}"}),
              HasSubstr("key 'problem.goal.radius_m': only a polygon goal takes this key"));
  EXPECT_THAT(message({"problem.goal={shape: polygon, center_m: [0, 0]}"}),
              HasSubstr("key 'problem.goal': missing required key 'radius_m'"));
  EXPECT_THAT(
      message({"costs.rendezvous.colision=3"}),
      HasSubstr("unknown cost term 'rendezvous.colision'; valid terms: rendezvous.terminal"));
  EXPECT_THAT(message({"solver.options.population=2"}),
              HasSubstr("rendezvous-4.yaml:12: key 'solver': option 'population' of solver 'de' "
                        "must be in [4, 100000]"));
  EXPECT_THAT(
      message({"plugin=swarm"}),
      HasSubstr("key 'plugin': unknown plugin 'swarm'; valid plugins: formation, rendezvous"));
}

// The declared keys, as `skein plugins` lists them.
TEST(Rendezvous, PluginListsItsKeysWithDefaults) {
  const auto keys = plugins::builtin_plugins().get("rendezvous").keys();
  const auto find = [&](const std::string& name) {
    for (const auto& key : keys) {
      if (key.key == name) return key;
    }
    ADD_FAILURE() << "no key " << name;
    return ScenarioKey{};
  };
  EXPECT_EQ(find("max_speed_mps").default_value, "5");
  EXPECT_EQ(find("max_speed_mps").valid, "> 0");
  EXPECT_EQ(find("collision_activation_m").default_value, "2 x safety_distance_m");
  EXPECT_EQ(find("goal.shape").valid, "point, polygon");
  EXPECT_EQ(find("goal.shape").default_value, "required");
  EXPECT_EQ(find("agents[].velocity_mps").default_value, "[0, 0]");
  EXPECT_EQ(find("agents[].slot").default_value, "its index");
  EXPECT_EQ(keys.size(), 15u);  // 13 keys, and the goal map and agents list themselves
}

}  // namespace
}  // namespace skein::rendezvous
