// The formation's lane kernels (formation_lanes.cpp) against the scalar path, on every
// Highway dispatch target this machine runs: each lane must give the scalar evaluate()'s
// bits, so that a result depends on the seed alone, not on the machine's vectors, the
// batch's size or a candidate's lane.
#include <gtest/gtest.h>

#include "lane_support.hpp"
#include "skein/formation/fixed_wing.hpp"
#include "skein/framework/lanes/lane_math.hpp"
#include "skein/framework/mpc/constraints/floor_constraint.hpp"
#include "skein/framework/mpc/constraints/separation_constraint.hpp"
#include "skein/framework/mpc/mpc_problem.hpp"
#include "skein/framework/random.hpp"
#include "test_support.hpp"

namespace skein::formation {
namespace {

using testing::expect_lanes_give_scalar_bits;
using testing::on_every_target;

// Agent `self`'s local problem at the start of a scenario, hearing every other vehicle.
MpcProblem hearing_everyone(const std::vector<AgentSetup>& agents, int self, const Horizon& horizon,
                        std::vector<std::shared_ptr<const PlanConstraint>> constraints = {}) {
  return MpcProblem(self, 0.0, agents[self].dynamics, horizon, agents[self].initial_state,
                    agents[self].cost, testing::neighbours_of(agents, self, horizon), std::nullopt,
                    std::move(constraints));
}

TEST(FormationLanes, EveryTargetGivesTheScalarBitsOnPaperSim2Wings) {
  Horizon horizon;
  const auto agents = testing::agents_of("scenarios/paper-sim2.yaml", &horizon);
  for (int self = 0; self < static_cast<int>(agents.size()); ++self) {
    SCOPED_TRACE("agent " + std::to_string(self));
    expect_lanes_give_scalar_bits(hearing_everyone(agents, self, horizon),
                                  100 + static_cast<std::uint64_t>(self));
  }
}

// table7-40 packs 40 vehicles, so the collision term is awake for some of them.
TEST(FormationLanes, EveryTargetGivesTheScalarBitsOnTable7Wings) {
  Horizon horizon;
  const auto agents = testing::agents_of("scenarios/table7-40.yaml", &horizon);
  for (const int self : {0, 5, 17, 39}) {
    SCOPED_TRACE("agent " + std::to_string(self));
    expect_lanes_give_scalar_bits(hearing_everyone(agents, self, horizon),
                                  200 + static_cast<std::uint64_t>(self));
  }
}

// The safety scheme's constraints (separation over each interval and at the samples, in
// 3-D and in the plane, and the floor) in lanes, on table7-40's crowded start.
TEST(FormationLanes, EveryTargetGivesTheScalarConstraintValues) {
  Horizon horizon;
  const auto agents = testing::agents_of("scenarios/table7-40.yaml", &horizon);
  using Sampling = SeparationSampling;
  const std::vector<std::shared_ptr<const PlanConstraint>> constraints = {
      std::make_shared<SeparationConstraint>(
          "t.separation", PositionSelector{0, 1, 2},
          SeparationConstraint::Settings{.distance_m = 5.0, .sampling = Sampling::intervals}),
      std::make_shared<SeparationConstraint>(
          "t.planar", PositionSelector{0, 1},
          SeparationConstraint::Settings{.distance_m = 8.0,
                                         .sampling = Sampling::samples,
                                         .steps = StepRange{.first = 0, .end_offset = 1}}),
      std::make_shared<FloorConstraint>("t.floor", PositionSelector{2},
                                        FloorConstraint::Settings{.floor_m = 55.0})};
  for (const int self : {3, 21}) {
    SCOPED_TRACE("agent " + std::to_string(self));
    const MpcProblem problem = hearing_everyone(agents, self, horizon, constraints);
    ASSERT_GT(problem.constraint_count(), 100);
    expect_lanes_give_scalar_bits(problem, 300 + static_cast<std::uint64_t>(self));
  }
}

// Every formation cost term of a wing has a lane version, and it answers on every
// target (the bit comparisons above would also pass on the scalar path).
TEST(FormationLanes, EveryWingTermAnswersOnEveryTarget) {
  Horizon horizon;
  const auto agents = testing::agents_of("scenarios/paper-sim2.yaml", &horizon);
  const auto neighbours = testing::neighbours_of(agents, 1, horizon);
  on_every_target([&](const std::string&) {
    const int lanes = skein::lanes::lane_count();
    std::vector<double> controls(static_cast<std::size_t>(3 * horizon.steps * lanes), 0.1);
    std::vector<double> states(static_cast<std::size_t>(6 * (horizon.steps + 1) * lanes));
    const LaneBlock block{lanes, 6, 3, horizon.steps, controls.data(), states.data()};
    ASSERT_TRUE(agents[1].dynamics->roll_out_lanes(agents[1].initial_state, horizon.dt_s, block));
    const LaneCostContext context{1, 0.0, horizon, *agents[1].dynamics, block, neighbours};
    std::vector<double> values(static_cast<std::size_t>(lanes));
    for (const auto& entry : agents[1].cost->entries()) {
      EXPECT_TRUE(entry.term->value_lanes(context, values.data())) << entry.term->name();
    }
  });
}

// Headings given far outside [-pi, pi), speeds at both limits: the lane wrap and clamps
// against FixedWing::step, state by state.
TEST(FormationLanes, RolloutGivesTheScalarStatesWhereWrapsAndClampsBite) {
  const FixedWing wing(VehicleLimits{.min_speed_mps = 20.0});
  const int steps = 6;
  const double dt_s = 0.5;
  Random random(7);
  for (const double heading_rad : {0.3, 3.1, -3.1, 20.0, -9.0}) {
    const Eigen::VectorXd start =
        (Eigen::VectorXd(6) << 10.0, -5.0, 60.0, 21.0, heading_rad, 0.7).finished();
    on_every_target([&](const std::string&) {
      const int lanes = skein::lanes::lane_count();
      std::vector<double> controls(static_cast<std::size_t>(3 * steps * lanes));
      for (double& u : controls) u = 40.0 * random.uniform() - 20.0;
      std::vector<double> states(static_cast<std::size_t>(6 * (steps + 1) * lanes));
      const LaneBlock block{lanes, 6, 3, steps, controls.data(), states.data()};
      ASSERT_TRUE(wing.roll_out_lanes(start, dt_s, block));
      for (int l = 0; l < lanes; ++l) {
        Eigen::MatrixXd plan(3, steps);
        for (int q = 0; q < steps; ++q) {
          for (int i = 0; i < 3; ++i) plan(i, q) = block.control(i, q)[l];
        }
        Eigen::MatrixXd expected(6, steps + 1);
        rollout_into(wing, start, plan, dt_s, expected);
        for (int q = 0; q <= steps; ++q) {
          for (int r = 0; r < 6; ++r) {
            EXPECT_EQ(block.state(r, q)[l], expected(r, q))
                << "heading " << heading_rad << ", lane " << l << ", state " << r << " at " << q;
          }
        }
      }
    });
  }
}

// The scalar lane math is SLEEF's, not libm's: sin_cos is one call, and a model that
// uses it in lanes uses it in its scalar path too.
TEST(LaneMath, SinCosIsOneFunctionAndAtan2KeepsItsQuadrants) {
  double sine = 0.0, cosine = 0.0;
  skein::lanes::sin_cos(0.5, sine, cosine);
  EXPECT_NEAR(sine, std::sin(0.5), 1e-15);
  EXPECT_NEAR(cosine, std::cos(0.5), 1e-15);
  EXPECT_NEAR(skein::lanes::atan2(-1.0, -1.0), -0.75 * std::numbers::pi, 1e-15);
  EXPECT_EQ(skein::lanes::atan2(0.0, -1.0), std::numbers::pi);
  EXPECT_GE(skein::lanes::lane_count(), 1);
  EXPECT_FALSE(skein::lanes::lane_target().empty());
}

}  // namespace
}  // namespace skein::formation
