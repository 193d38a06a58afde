// The core's lane versions (model_lanes.cpp, term_lanes.cpp, constraint_lanes.cpp)
// against the scalar path on every Highway dispatch target this machine runs: the
// planar double integrator with every core term and constraint that has a lane version,
// in every variant (weighted or not, moving reference, sampled or interval separation,
// squared or linear penalty), and a term without one beside them.
#include <gtest/gtest.h>

#include "lane_support.hpp"
#include "skein/framework/lanes/lane_math.hpp"
#include "skein/framework/mpc/constraints/floor_constraint.hpp"
#include "skein/framework/mpc/constraints/separation_constraint.hpp"
#include "skein/framework/mpc/models/planar_double_integrator.hpp"
#include "skein/framework/mpc/mpc_problem.hpp"
#include "skein/framework/mpc/terms/consistency_term.hpp"
#include "skein/framework/mpc/terms/effort_term.hpp"
#include "skein/framework/mpc/terms/separation_term.hpp"
#include "skein/framework/mpc/terms/terminal_term.hpp"
#include "skein/framework/mpc/terms/tracking_term.hpp"

namespace skein {
namespace {

// A term with no lane version: the batch evaluates it lane by lane on the lane rollout.
class DistanceFromOriginTerm final : public CostTerm {
 public:
  std::string name() const override { return "t.origin"; }
  std::string description() const override { return "sum of |p(k+q)|"; }
  double value(const CostContext& c) const override {
    double sum = 0.0;
    for (Eigen::Index q = 0; q < c.states.cols(); ++q) sum += c.states.col(q).head<2>().norm();
    return sum;
  }
};

NeighbourPrediction crossing(int id, const Horizon& horizon, double offset_m) {
  NeighbourPrediction n;
  n.agent_id = id;
  n.states = Eigen::MatrixXd::Zero(4, horizon.steps + 1);
  n.positions_m = Eigen::Matrix3Xd::Zero(3, horizon.steps + 1);
  for (int q = 0; q <= horizon.steps; ++q) {
    n.positions_m.col(q) << 1.0 - 0.4 * q, offset_m + 0.3 * q, 0.0;
    n.states.col(q).head<2>() = n.positions_m.col(q).head<2>();
  }
  return n;
}

std::shared_ptr<Cost> every_core_term() {
  using Sampling = SeparationSampling;
  using Penalty = SeparationPenalty;
  auto cost = std::make_shared<Cost>();
  cost->add(std::make_shared<TerminalTerm>("t.terminal", PositionSelector{0, 1},
                                           Reference::fixed(Eigen::Vector2d(3.0, -1.0))),
            10.0);
  cost->add(std::make_shared<TerminalTerm>("t.terminal_speed", PositionSelector{2, 3},
                                           Reference::fixed(Eigen::Vector2d::Zero()),
                                           Eigen::Vector2d(2.0, 0.5)),
            3.0);
  cost->add(std::make_shared<TrackingTerm>(
                "t.tracking", PositionSelector{0, 1},
                Reference(2, [](double t,
                                Eigen::Ref<Eigen::VectorXd> r) { r << std::cos(t), std::sin(t); })),
            1.0);
  cost->add(std::make_shared<TrackingTerm>("t.speed", PositionSelector{2},
                                           Reference::fixed(Eigen::VectorXd::Constant(1, 0.4))),
            0.7);
  cost->add(std::make_shared<EffortTerm>("t.effort"), 1.0);
  cost->add(std::make_shared<EffortTerm>("t.weighted_effort", Eigen::Vector2d(1.0, 3.0)), 0.2);
  cost->add(std::make_shared<ConsistencyTerm>("t.consistency", PositionSelector{0, 1}), 5.0);
  cost->add(
      std::make_shared<SeparationTerm>("t.collision", PositionSelector{0, 1},
                                       SeparationTerm::Settings{.activation_distance_m = 1.5}),
      1e4);
  cost->add(std::make_shared<SeparationTerm>(
                "t.collision_sampled", PositionSelector{0, 1},
                SeparationTerm::Settings{.activation_distance_m = 2.5,
                                         .sampling = Sampling::samples,
                                         .penalty = Penalty::linear,
                                         .steps = StepRange{.first = 0, .end_offset = 1}}),
            30.0);
  cost->add(std::make_shared<DistanceFromOriginTerm>(), 0.1);
  return cost;
}

TEST(CoreLanes, EveryTargetGivesTheScalarBitsForTheDoubleIntegratorAndEveryCoreTerm) {
  const auto dynamics = std::make_shared<PlanarDoubleIntegrator>(1.0, 1.2);
  const Horizon horizon{6, 0.5};
  Eigen::MatrixXd previous(4, horizon.steps + 1);
  for (int q = 0; q <= horizon.steps; ++q) previous.col(q) << 0.2 * q, -0.1 * q, 0.4, -0.2;
  const std::vector<std::shared_ptr<const PlanConstraint>> constraints = {
      std::make_shared<SeparationConstraint>("t.separation", PositionSelector{0, 1},
                                             SeparationConstraint::Settings{.distance_m = 1.0}),
      std::make_shared<FloorConstraint>("t.floor", PositionSelector{1},
                                        FloorConstraint::Settings{.floor_m = -0.5})};
  for (const double speed_mps : {0.0, 1.1}) {
    SCOPED_TRACE("start speed " + std::to_string(speed_mps));
    const MpcProblem problem(
        0, 2.0, dynamics, horizon, Eigen::Vector4d(0.0, 0.0, speed_mps, 0.3), every_core_term(),
        {crossing(4, horizon, -0.3), crossing(7, horizon, 0.6)}, previous, constraints);
    testing::expect_lanes_give_scalar_bits(problem, 41);
  }
}

// The comparison above would pass on the scalar path too: every lane version must also
// answer, or the batch silently gives up its lanes.
TEST(CoreLanes, EveryLaneVersionAnswersOnEveryTarget) {
  const PlanarDoubleIntegrator dynamics(1.0, 1.2);
  const Horizon horizon{6, 0.5};
  const auto cost = every_core_term();
  const std::vector<NeighbourPrediction> neighbours = {crossing(4, horizon, -0.3)};
  const Eigen::MatrixXd previous = Eigen::MatrixXd::Zero(4, horizon.steps + 1);
  const SeparationConstraint separation("t.separation", PositionSelector{0, 1},
                                        SeparationConstraint::Settings{.distance_m = 1.0});
  const FloorConstraint floor("t.floor", PositionSelector{1}, FloorConstraint::Settings{});
  testing::on_every_target([&](const std::string&) {
    const int lanes = skein::lanes::lane_count();
    std::vector<double> controls(static_cast<std::size_t>(2 * horizon.steps * lanes), 0.3);
    std::vector<double> states(static_cast<std::size_t>(4 * (horizon.steps + 1) * lanes));
    const LaneBlock block{lanes, 4, 2, horizon.steps, controls.data(), states.data()};
    ASSERT_TRUE(dynamics.roll_out_lanes(Eigen::Vector4d(0.0, 0.0, 0.5, 0.0), 0.5, block));
    const LaneCostContext context{0, 0.0, horizon, dynamics, block, neighbours, &previous};
    std::vector<double> values(static_cast<std::size_t>(64 * lanes));
    for (const auto& entry : cost->entries()) {
      EXPECT_EQ(entry.term->value_lanes(context, values.data()), entry.term->name() != "t.origin")
          << entry.term->name();
    }
    EXPECT_TRUE(separation.values_lanes(context, values.data()));
    EXPECT_TRUE(floor.values_lanes(context, values.data()));
  });
}

}  // namespace
}  // namespace skein
