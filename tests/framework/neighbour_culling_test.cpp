// Neighbour culling (neighbour_interest.hpp, dmpc_loop.hpp): what a term declares it can
// feel, the dynamics' travel bounds it rests on, and that runs are the same to the bit
// with culling on and off.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "skein/formation/fixed_wing.hpp"
#include "skein/formation/formation_costs.hpp"
#include "skein/framework/random.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "skein/framework/mpc/terms/separation_term.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "skein/rendezvous/double_integrator.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "test_support.hpp"

namespace skein {
namespace {

TEST(NeighbourInterest, MergeTakesTheLargerReachOnTheAxesBothMeasure) {
  NeighbourInterest interest = NeighbourInterest::nobody();
  interest.merge(NeighbourInterest::within(10.0, {true, true, false}));
  EXPECT_DOUBLE_EQ(interest.reach_m, 10.0);
  EXPECT_FALSE(interest.axes[2]);  // a planar reach stays planar
  interest.merge(NeighbourInterest::within(4.0));
  EXPECT_DOUBLE_EQ(interest.reach_m, 10.0);
  EXPECT_TRUE(interest.axes[0] && interest.axes[1]);
  EXPECT_FALSE(interest.axes[2]);  // fewer axes: never a longer distance
  interest.merge(NeighbourInterest::only({3, 0}));
  EXPECT_TRUE(interest.reads_always(0) && interest.reads_always(3));
  EXPECT_FALSE(interest.reads_always(1));
  EXPECT_DOUBLE_EQ(interest.reach_m, 10.0);
  interest.merge(NeighbourInterest::everyone());
  EXPECT_TRUE(interest.everyone_matters());
}

TEST(NeighbourInterest, TermsDeclareWhatTheyRead) {
  EXPECT_TRUE(NeighbourInterest{}.everyone_matters());  // a term that says nothing
  const formation::CollisionTerm collision(5.0);
  EXPECT_DOUBLE_EQ(collision.neighbour_interest().reach_m, 10.0);  // 2D
  const formation::TerminalSlotTerm slot(0, Eigen::Vector3d(-50, 50, 0));
  EXPECT_DOUBLE_EQ(slot.neighbour_interest().reach_m, 0.0);
  EXPECT_TRUE(slot.neighbour_interest().reads_always(0));
  const SeparationTerm planar("x.separation", {0, 1}, {.activation_distance_m = 3.0});
  EXPECT_DOUBLE_EQ(planar.neighbour_interest().reach_m, 3.0);
  EXPECT_FALSE(planar.neighbour_interest().axes[2]);
}

// The bound must hold for every control in the box, including the extremes, from any
// speed: random states and controls, many seeds, every prefix of the horizon.
template <class MakeState>
void expect_travel_within_bound(const Dynamics& dynamics, MakeState make_state) {
  const Eigen::VectorXd lower = dynamics.control_lower();
  const Eigen::VectorXd upper = dynamics.control_upper();
  Eigen::VectorXd next(dynamics.state_dim());
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    Random random(seed);
    const Eigen::VectorXd start = make_state(random);
    Eigen::VectorXd state = start;
    const double dt_s = random.uniform() < 0.5 ? 0.5 : 0.1;
    for (int q = 1; q <= 8; ++q) {
      Eigen::VectorXd control(lower.size());
      for (Eigen::Index c = 0; c < control.size(); ++c) {
        const double pick = random.uniform();
        control[c] = pick < 0.3 ? lower[c] : pick < 0.6 ? upper[c] : random.uniform(lower[c], upper[c]);
      }
      dynamics.step(state, control, dt_s, next);
      state = next;
      const double moved_m = (dynamics.position_m(state) - dynamics.position_m(start)).norm();
      const auto bound_m = dynamics.travel_bound_m(start, q, dt_s);
      ASSERT_TRUE(bound_m.has_value());
      ASSERT_LE(moved_m, *bound_m + 1e-9) << "seed " << seed << ", step " << q;
    }
  }
}

TEST(TravelBound, HoldsForTheFixedWingWhateverTheControls) {
  const formation::FixedWing wing(formation::VehicleLimits{});
  expect_travel_within_bound(wing, [](Random& random) {
    Eigen::VectorXd s(6);
    // Speeds up to twice V_max: a start may exceed the limit the first step clamps.
    s << random.uniform(-1e4, 1e4), random.uniform(-1e4, 1e4), random.uniform(0, 500),
        random.uniform(0, 160), random.uniform(-3.2, 3.2), random.uniform(-0.8, 0.8);
    return s;
  });
}

TEST(TravelBound, HoldsForTheDoubleIntegratorWhateverTheControls) {
  const rendezvous::DoubleIntegrator cart(2.0, 4.0);
  expect_travel_within_bound(cart, [](Random& random) {
    Eigen::VectorXd s(4);
    s << random.uniform(-100, 100), random.uniform(-100, 100), random.uniform(-6, 6),
        random.uniform(-6, 6);
    return s;
  });
}

RunOutcome run_scenario(const std::string& file, std::vector<std::string> sets, bool culling) {
  sets.push_back(std::string("network.culling=") + (culling ? "true" : "false"));
  const Scenario scenario = load_scenario(testing::source_path(file), sets);
  return ScenarioRun(scenario, plugins::builtin_plugins(), solvers::builtin_solvers(), 2).run();
}

RunOutcome expect_culling_exact(const std::string& file, const std::vector<std::string>& sets,
                                bool expect_culled = true) {
  RunOutcome on = run_scenario(file, sets, true);
  const RunOutcome off = run_scenario(file, sets, false);
  EXPECT_TRUE(testing::same_run(on.record, off.record)) << file;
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
