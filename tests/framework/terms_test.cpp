// The reusable cost terms, constraints and metrics of the core: values on hand-computed
// cases, exact derivatives against central differences, metrics on a synthetic record,
// and the fixes for what trips a first term (a sum started at 0, a gradient backend's
// refusal, --set solver=NAME).
#include <cmath>
#include <limits>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework_support.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/metrics/closest_pair.hpp"
#include "skein/framework/metrics/formation_error.hpp"
#include "skein/framework/metrics/settled_time.hpp"
#include "skein/framework/mpc/constraints/floor_constraint.hpp"
#include "skein/framework/mpc/constraints/separation_constraint.hpp"
#include "skein/framework/mpc/differentiable_dynamics.hpp"
#include "skein/framework/mpc/mpc_problem.hpp"
#include "skein/framework/mpc/terms/consistency_term.hpp"
#include "skein/framework/mpc/terms/effort_term.hpp"
#include "skein/framework/mpc/terms/separation_term.hpp"
#include "skein/framework/mpc/terms/terminal_term.hpp"
#include "skein/framework/mpc/terms/tracking_term.hpp"
#include "skein/framework/optimization/solver.hpp"
#include "skein/framework/random.hpp"
#include "term_without_derivatives.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::ThrowsMessage;

// A planar point mass: state [x, y, vx, vy], control [ax, ay].
class PointMass final : public DifferentiableDynamics<PointMass> {
 public:
  int state_dim() const override { return 4; }
  int control_dim() const override { return 2; }
  std::vector<std::string> state_names() const override { return {"x", "y", "vx", "vy"}; }
  std::vector<std::string> control_names() const override { return {"ax", "ay"}; }
  Eigen::VectorXd control_lower() const override { return Eigen::VectorXd::Constant(2, -3.0); }
  Eigen::VectorXd control_upper() const override { return Eigen::VectorXd::Constant(2, 3.0); }
  Eigen::Vector3d position_m(const Eigen::Ref<const Eigen::VectorXd>& x) const override {
    return {x[0], x[1], 0.0};
  }
  template <class State, class Control, class Next>
  void advance(const State& x, const Control& u, double dt, Next& next) const {
    next.template head<2>() = x.template head<2>() + x.template tail<2>() * dt + 0.5 * u * dt * dt;
    next.template tail<2>() = x.template tail<2>() + u * dt;
  }
};

const Horizon kHorizon{1, 1.0};

// A plain context over hand-set states and controls.
struct Plan {
  Eigen::MatrixXd states;
  Eigen::MatrixXd controls;
  std::vector<NeighbourPrediction> neighbours;
  std::optional<Eigen::MatrixXd> previous;
  Horizon horizon = kHorizon;
  double time_s = 0.0;
  PointMass dynamics;
  std::optional<Eigen::Ref<const Eigen::MatrixXd>> states_ref, controls_ref;

  // Views of the members: valid until the plan is moved or context() is called again.
  CostContext context() {
    states_ref.emplace(states);
    controls_ref.emplace(controls);
    return {0,           time_s,        horizon,    dynamics,
            *states_ref, *controls_ref, neighbours, previous ? &*previous : nullptr};
  }
};

NeighbourPrediction neighbour(int id, const Eigen::MatrixXd& xy) {
  NeighbourPrediction n;
  n.agent_id = id;
  n.states = Eigen::MatrixXd::Zero(4, xy.cols());
  n.states.topRows(2) = xy;
  n.positions_m = Eigen::Matrix3Xd::Zero(3, xy.cols());
  n.positions_m.topRows(2) = xy;
  return n;
}

// Two agents cross on parallel lines 0.1 m apart: 20 m apart at both samples, 0.1 m
// apart half way between them.
Plan crossing() {
  Plan p;
  p.states = Eigen::MatrixXd::Zero(4, 2);
  p.states.col(0) << -10.0, 0.0, 20.0, 0.0;
  p.states.col(1) << 10.0, 0.0, 20.0, 0.0;
  p.controls = Eigen::MatrixXd::Zero(2, 1);
  Eigen::MatrixXd other(2, 2);
  other << 10.0, -10.0, 0.1, 0.1;
  p.neighbours.push_back(neighbour(7, other));
  return p;
}

TEST(ClosestApproach, FindsThePassBetweenSamples) {
  const Eigen::Vector2d start(-20.0, -0.1), end(20.0, -0.1);
  EXPECT_NEAR(closest_approach_m(start, end), 0.1, 1e-12);
  // Moving apart: the start is the closest.
  EXPECT_NEAR(closest_approach_m(Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(3.0, 4.0)), 1.0, 1e-12);
  // Approaching without passing: the end.
  EXPECT_NEAR(closest_approach_m(Eigen::Vector2d(5.0, 0.0), Eigen::Vector2d(2.0, 0.0)), 2.0, 1e-12);
  // 3-D, not moving.
  EXPECT_NEAR(closest_approach_m(Eigen::Vector3d(1.0, 2.0, 2.0), Eigen::Vector3d(1.0, 2.0, 2.0)),
              3.0, 1e-12);
}

// The screen the separation family runs before the exact closest approach: it may
// only reject intervals that the exact test would reject too, or results would move.
TEST(ClosestApproach, TheScreenRejectsOnlyIntervalsThatStayApart) {
  EXPECT_TRUE(certainly_apart(Eigen::Vector2d(10.0, 0.0), Eigen::Vector2d(10.0, 1.0), 5.0));
  EXPECT_FALSE(certainly_apart(Eigen::Vector2d(-2.0, 0.5), Eigen::Vector2d(2.0, 0.5), 1.0));
  std::mt19937_64 engine(20261215);
  std::uniform_real_distribution<double> coordinate(-12.0, 12.0), radius(0.5, 10.0);
  long long rejected = 0;
  for (int i = 0; i < 100000; ++i) {
    const double r = radius(engine);
    const Eigen::Vector3d a(coordinate(engine), coordinate(engine), coordinate(engine) * 0.1);
    const Eigen::Vector3d b(coordinate(engine), coordinate(engine), coordinate(engine) * 0.1);
    if (!certainly_apart(a, b, r)) continue;
    ++rejected;
    ASSERT_GE(closest_approach_m(a, b), r) << "a = " << a.transpose() << ", b = " << b.transpose();
  }
  // The screen does reject a good share, or it would save nothing.
  EXPECT_GT(rejected, 20000);
}

TEST(SeparationTerm, ChargesTheClosestApproachWithinAnInterval) {
  Plan p = crossing();
  const SeparationTerm intervals("t.sep", {0, 1}, {.activation_distance_m = 1.0});
  EXPECT_NEAR(intervals.value(p.context()), 0.9 * 0.9, 1e-12);
  const SeparationTerm linear("t.sep", {0, 1},
                              {.activation_distance_m = 1.0, .penalty = SeparationPenalty::linear});
  EXPECT_NEAR(linear.value(p.context()), 0.9, 1e-12);
  // Sampled distances miss it.
  const SeparationTerm samples(
      "t.sep", {0, 1}, {.activation_distance_m = 1.0, .sampling = SeparationSampling::samples});
  EXPECT_EQ(samples.value(p.context()), 0.0);
  EXPECT_THROW(SeparationTerm("t.sep", {0, 1}, {.activation_distance_m = 0.0}), Error);
}

TEST(SeparationConstraint, ForbidsTheClosestApproachWithinAnInterval) {
  Plan p = crossing();
  const SeparationConstraint constraint("t.separation", {0, 1}, {.distance_m = 0.5});
  ASSERT_EQ(constraint.count(p.horizon, p.neighbours), 1);
  Eigen::VectorXd out(1);
  constraint.values(p.context(), out);
  EXPECT_NEAR(out[0], 0.5 - 0.1, 1e-12);
  EXPECT_EQ(constraint.label(0, p.horizon, p.neighbours), "separation from agent 7 at k+1");
  const SeparationConstraint sampled("t.separation", {0, 1},
                                     {.distance_m = 0.5, .sampling = SeparationSampling::samples});
  sampled.values(p.context(), out);
  EXPECT_NEAR(out[0], 0.5 - std::hypot(20.0, 0.1), 1e-12);
}

TEST(FloorConstraint, KeepsTheVerticalComponentAboveTheFloorAtEveryPlannedStep) {
  // The point mass's y read as the height: 5, 3, 1.5, -2 m at q = 0 .. 3.
  Plan p;
  p.horizon = Horizon{3, 0.5};
  p.states = Eigen::MatrixXd::Zero(4, 4);
  p.states.row(1) << 5.0, 3.0, 1.5, -2.0;
  p.controls = Eigen::MatrixXd::Zero(2, 3);
  const FloorConstraint floor("t.floor", {1}, {.floor_m = 2.0});
  ASSERT_EQ(floor.count(p.horizon, p.neighbours), 3);
  Eigen::VectorXd out(3);
  floor.values(p.context(), out);
  EXPECT_NEAR(out[0], 2.0 - 3.0, 1e-12);  // q = 0 (5 m) is not constrained
  EXPECT_NEAR(out[1], 2.0 - 1.5, 1e-12);
  EXPECT_NEAR(out[2], 2.0 + 2.0, 1e-12);
  EXPECT_EQ(floor.label(0, p.horizon, p.neighbours), "floor at k+1");
  EXPECT_EQ(floor.label(2, p.horizon, p.neighbours), "floor at k+3");
  EXPECT_EQ(floor.floor_m(), 2.0);
  EXPECT_EQ(floor.vertical(), 1);
  EXPECT_EQ(floor.description(), "state 1 >= 2 m, q = 1..N");

  // A range q = 2 .. N-1 sets one value, for k+2.
  const FloorConstraint middle("t.floor", {1},
                               {.floor_m = 2.0, .steps = {.first = 2, .end_offset = 1}});
  ASSERT_EQ(middle.count(p.horizon, p.neighbours), 1);
  Eigen::VectorXd one(1);
  middle.values(p.context(), one);
  EXPECT_NEAR(one[0], 0.5, 1e-12);
  EXPECT_EQ(middle.label(0, p.horizon, p.neighbours), "floor at k+2");
  EXPECT_EQ(middle.description(), "state 1 >= 2 m, q = 2..N-1");

  // A negative floor (ground below the datum) is a floor like any other.
  const FloorConstraint below("t.floor", {1}, {.floor_m = -3.0});
  below.values(p.context(), out);
  EXPECT_NEAR(out[2], -3.0 + 2.0, 1e-12);
}

TEST(FloorConstraint, RefusesWhatIsNotOneComponentAFiniteFloorAndAPositiveTolerance) {
  EXPECT_THAT(
      [] {
        FloorConstraint("t.floor", {0, 1}, {});
      },
      ThrowsMessage<Error>(HasSubstr("t.floor: the floor reads one vertical state "
                                     "component (got 2)")));
  EXPECT_THAT(
      [] {
        FloorConstraint("t.floor", {1}, {.floor_m = std::numeric_limits<double>::quiet_NaN()});
      },
      ThrowsMessage<Error>(HasSubstr("the floor must be finite")));
  EXPECT_THAT([] { FloorConstraint("t.floor", {1}, {.tolerance_m = 0.0}); },
              ThrowsMessage<Error>(HasSubstr("the tolerance must be positive (got 0)")));
  EXPECT_THAT([] { FloorConstraint("t.floor", {1}, {.steps = {.first = -1}}); },
              ThrowsMessage<Error>(HasSubstr("the step range must not be negative")));
  // The selector is checked against the dynamics on evaluation.
  Plan p;
  p.states = Eigen::MatrixXd::Zero(4, 2);
  p.controls = Eigen::MatrixXd::Zero(2, 1);
  const FloorConstraint beyond("t.floor", {4}, {});
  Eigen::VectorXd out(1);
  EXPECT_THROW(beyond.values(p.context(), out), Error);
}

TEST(TrackingTerm, FollowsAMovingReferenceWithAnOffset) {
  Plan p;
  p.horizon = {2, 0.5};
  p.time_s = 1.0;
  p.states = Eigen::MatrixXd::Zero(4, 3);
  p.states.col(1) << 2.0, 3.0, 0.0, 0.0;
  p.states.col(2) << 4.0, 1.0, 0.0, 0.0;
  p.controls = Eigen::MatrixXd::Zero(2, 2);
  // r(t) = (t, 2t), offset (1, 0): targets (2.5, 3) at t = 1.5 and (3, 4) at t = 2.
  const Reference moving(
      2, [](double t, Eigen::Ref<Eigen::VectorXd> r) { r << t, 2.0 * t; },
      Eigen::Vector2d(1.0, 0.0));
  const TrackingTerm term("t.track", {0, 1}, moving);
  EXPECT_NEAR(term.value(p.context()), 0.25 + 0.0 + 1.0 + 9.0, 1e-12);
  // q = 0 .. N-1 instead: (0, 0) against (2, 2) at t = 1, and (2.5, 3) at t = 1.5.
  const TrackingTerm early("t.track", {0, 1}, moving, {.first = 0, .end_offset = 1});
  EXPECT_NEAR(early.value(p.context()), 8.0 + 0.25, 1e-12);
  EXPECT_THROW(TrackingTerm("t.track", {0, 1, 2}, moving), Error);
}

TEST(TerminalEffortConsistency, HandComputedValues) {
  Plan p;
  p.horizon = {2, 0.5};
  p.states = Eigen::MatrixXd::Zero(4, 3);
  p.states.col(1) << 1.0, 1.0, 1.0, 1.0;
  p.states.col(2) << 3.0, 4.0, 0.5, -0.5;
  p.controls.resize(2, 2);
  p.controls << 1.0, 2.0, -1.0, 0.5;
  const TerminalTerm position("t.end", {0, 1}, Reference::fixed(Eigen::Vector2d(0.0, 0.0)));
  EXPECT_NEAR(position.value(p.context()), 25.0, 1e-12);
  const TerminalTerm weighted("t.end", {0, 1}, Reference::fixed(Eigen::Vector2d(0.0, 0.0)),
                              Eigen::Vector2d(2.0, 0.5));
  EXPECT_NEAR(weighted.value(p.context()), 2.0 * 9.0 + 0.5 * 16.0, 1e-12);
  const TerminalTerm speed("t.speed", {2, 3}, Reference::fixed(Eigen::Vector2d::Zero()));
  EXPECT_NEAR(speed.value(p.context()), 0.5, 1e-12);

  EXPECT_NEAR(EffortTerm("t.effort").value(p.context()), 1.0 + 4.0 + 1.0 + 0.25, 1e-12);
  EXPECT_NEAR(EffortTerm("t.effort", Eigen::Vector2d(1.0, 4.0)).value(p.context()),
              1.0 + 4.0 + 4.0 * (1.0 + 0.25), 1e-12);

  const ConsistencyTerm consistency("t.consistency", {0, 1});
  EXPECT_EQ(consistency.value(p.context()), 0.0);  // no previous plan yet
  p.previous = Eigen::MatrixXd::Zero(4, 3);
  p.previous->col(2) << 3.0, 2.0, 0.0, 0.0;
  EXPECT_NEAR(consistency.value(p.context()), 2.0 + 4.0, 1e-12);

  EXPECT_THROW(PositionSelector({}), Error);
  EXPECT_THROW(PositionSelector({0, 0}), Error);
  p.states = Eigen::MatrixXd::Zero(2, 3);  // a state with no component 2
  EXPECT_THROW(speed.value(p.context()), Error);
}

// A sum started the documented way, in a template term.
class SumOfSquaredPositions final : public DifferentiableTerm<SumOfSquaredPositions> {
 public:
  std::string name() const override { return "t.sum"; }
  std::string description() const override { return "sum of x^2 over the horizon"; }
  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    typename Context::Scalar sum = zero(c);
    for (Eigen::Index q = 1; q < c.states.cols(); ++q) sum += c.states(0, q) * c.states(0, q);
    return sum;
  }
};

// Why the helper: `Scalar sum = 0.0;` is fine for double and Dual but cannot compile for
// Dual2 (two user-defined conversions).
static_assert(std::is_convertible_v<double, Dual>);
static_assert(!std::is_convertible_v<double, Dual2>);

// Value, gradient and Hessian of one cost at `z`, against central differences.
void expect_exact_derivatives(const MpcProblem& problem, const Eigen::VectorXd& z,
                              const std::string& what) {
  ASSERT_TRUE(problem.has_gradient()) << what;
  const int n = problem.dimension();
  Eigen::VectorXd gradient(n), hessian_gradient(n);
  Eigen::MatrixXd hessian(n, n);
  const double value = problem.evaluate_with_gradient(z, gradient);
  EXPECT_NEAR(value, problem.evaluate(z), 1e-12 * std::max(1.0, std::abs(value))) << what;
  problem.evaluate_with_hessian(z, hessian_gradient, hessian);
  EXPECT_LT((hessian_gradient - gradient).cwiseAbs().maxCoeff(), 1e-9) << what;
  const double h = 1e-6;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd up = z, down = z;
    up[i] += h;
    down[i] -= h;
    const double fd = (problem.evaluate(up) - problem.evaluate(down)) / (2.0 * h);
    EXPECT_NEAR(gradient[i], fd, 1e-5 * std::max(1.0, std::abs(fd))) << what << " d/dz" << i;
    Eigen::VectorXd g_up(n), g_down(n);
    problem.evaluate_with_gradient(up, g_up);
    problem.evaluate_with_gradient(down, g_down);
    const Eigen::VectorXd fd_row = (g_up - g_down) / (2.0 * h);
    EXPECT_LT((hessian.row(i).transpose() - fd_row).cwiseAbs().maxCoeff(),
              1e-4 * std::max(1.0, fd_row.cwiseAbs().maxCoeff()))
        << what << " Hessian row " << i;
  }
}

struct TermCase {
  std::shared_ptr<const CostTerm> term;
};

TEST(TermDerivatives, MatchCentralDifferences) {
  const auto dynamics = std::make_shared<PointMass>();
  const Horizon horizon{4, 0.5};
  Eigen::VectorXd state(4);
  state << 0.0, 0.0, 1.0, 0.5;
  // A neighbour crossing the agent's path, and the agent's own previous plan.
  Eigen::MatrixXd other(2, horizon.steps + 1);
  for (int q = 0; q <= horizon.steps; ++q) other.col(q) << 1.6 - 0.4 * q, -0.5 + 0.5 * q;
  Eigen::MatrixXd previous = Eigen::MatrixXd::Zero(4, horizon.steps + 1);
  for (int q = 0; q <= horizon.steps; ++q) previous.col(q) << 0.4 * q, 0.3 * q, 0.0, 0.0;
  const Reference circling(
      2, [](double t, Eigen::Ref<Eigen::VectorXd> r) { r << std::cos(t), std::sin(t); },
      Eigen::Vector2d(0.5, -0.5));
  const std::vector<std::shared_ptr<const CostTerm>> terms{
      std::make_shared<SeparationTerm>("t.sep", PositionSelector{0, 1},
                                       SeparationTerm::Settings{.activation_distance_m = 3.0}),
      std::make_shared<SeparationTerm>(
          "t.sep_linear_samples", PositionSelector{0, 1},
          SeparationTerm::Settings{.activation_distance_m = 3.0,
                                   .sampling = SeparationSampling::samples,
                                   .penalty = SeparationPenalty::linear}),
      std::make_shared<TrackingTerm>("t.track", PositionSelector{0, 1}, circling),
      std::make_shared<TerminalTerm>("t.end", PositionSelector{0, 1, 2, 3},
                                     Reference::fixed(Eigen::Vector4d(2.0, 1.0, 0.0, 0.0)),
                                     Eigen::Vector4d(1.0, 2.0, 0.5, 0.5)),
      std::make_shared<EffortTerm>("t.effort", Eigen::Vector2d(1.0, 3.0)),
      std::make_shared<ConsistencyTerm>("t.consistency", PositionSelector{0, 1}),
      std::make_shared<SumOfSquaredPositions>(),
  };
  for (const auto& term : terms) {
    auto cost = std::make_shared<Cost>();
    cost->add(term);
    const MpcProblem problem(0, 0.3, dynamics, horizon, state, cost, {neighbour(1, other)},
                             previous);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      Random random(seed);
      Eigen::VectorXd z(problem.dimension());
      for (int i = 0; i < z.size(); ++i) z[i] = 2.0 * random.uniform() - 1.0;
      expect_exact_derivatives(problem, z, term->name() + " seed " + std::to_string(seed));
    }
  }
}

TEST(TermDerivatives, TheSumHelperGivesTheRightGradient) {
  // x(k+q) for a point mass at rest, u = (a, .) held: x = a (q dt)^2 / 2 ... summed as
  // below; checked in closed form at one plan.
  const auto dynamics = std::make_shared<PointMass>();
  const Horizon horizon{1, 1.0};
  auto cost = std::make_shared<Cost>();
  cost->add(std::make_shared<SumOfSquaredPositions>());
  const MpcProblem problem(0, 0.0, dynamics, horizon, Eigen::Vector4d(1.0, 0.0, 0.0, 0.0), cost,
                           {});
  // x(k+1) = 1 + a/2, so J = (1 + a/2)^2 and dJ/da = 1 + a/2.
  Eigen::VectorXd gradient(2);
  const double value = problem.evaluate_with_gradient(Eigen::Vector2d(2.0, 0.0), gradient);
  EXPECT_NEAR(value, 4.0, 1e-12);
  EXPECT_NEAR(gradient[0], 2.0, 1e-12);
  EXPECT_NEAR(gradient[1], 0.0, 1e-12);
}

// Agent 4, crossing the plane of the constraint tests over the horizon.
NeighbourPrediction crossing_agent_4(const Horizon& horizon) {
  Eigen::MatrixXd xy(2, horizon.steps + 1);
  for (int q = 0; q <= horizon.steps; ++q) xy.col(q) << 1.0 - 0.5 * q, -0.3 + 0.4 * q;
  return neighbour(4, xy);
}

TEST(ConstraintDerivatives, SeparationJacobianMatchesCentralDifferences) {
  const auto dynamics = std::make_shared<PointMass>();
  const Horizon horizon{3, 0.5};
  auto cost = std::make_shared<Cost>();
  cost->add(std::make_shared<EffortTerm>("t.effort"));
  const MpcProblem problem(
      0, 0.0, dynamics, horizon, Eigen::Vector4d(0.0, 0.0, 1.0, 0.0), cost,
      {crossing_agent_4(horizon)}, std::nullopt,
      {std::make_shared<SeparationConstraint>("t.separation", PositionSelector{0, 1},
                                              SeparationConstraint::Settings{.distance_m = 1.0})});
  ASSERT_EQ(problem.inequality_constraint_count(), 3);
  const int n = problem.dimension();
  Random random(5);
  Eigen::VectorXd z(n);
  for (int i = 0; i < n; ++i) z[i] = 2.0 * random.uniform() - 1.0;
  Eigen::VectorXd values(3), up_values(3), down_values(3);
  Eigen::MatrixXd jacobian(3, n);
  problem.evaluate_constraint_jacobian(z, values, jacobian);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd up = z, down = z;
    up[i] += 1e-6;
    down[i] -= 1e-6;
    problem.evaluate_constraints(up, up_values);
    problem.evaluate_constraints(down, down_values);
    const Eigen::VectorXd fd = (up_values - down_values) / 2e-6;
    EXPECT_LT((jacobian.col(i) - fd).cwiseAbs().maxCoeff(), 1e-5) << "column " << i;
  }
  EXPECT_EQ(problem.constraint_label(2), "separation from agent 4 at k+3 of agent 0 at t = 0 s");
}

// The batch path (LocalProblem::evaluate_batch) rolls each candidate out once for its
// cost and its constraints; it must give the scalar calls' values bit for bit, whatever
// the batch's size and a candidate's column, so that the population backends' results
// do not depend on it.
TEST(MpcProblemBatch, GivesTheScalarValuesBitForBitInAnyColumn) {
  const auto dynamics = std::make_shared<PointMass>();
  const Horizon horizon{4, 0.5};
  auto cost = std::make_shared<Cost>();
  cost->add(std::make_shared<EffortTerm>("t.effort", Eigen::Vector2d(1.0, 3.0)));
  cost->add(std::make_shared<SeparationTerm>(
      "t.sep", PositionSelector{0, 1}, SeparationTerm::Settings{.activation_distance_m = 3.0}));
  const MpcProblem problem(
      0, 0.0, dynamics, horizon, Eigen::Vector4d(0.0, 0.0, 1.0, 0.4), cost,
      {crossing_agent_4(horizon)}, std::nullopt,
      {std::make_shared<SeparationConstraint>("t.separation", PositionSelector{0, 1},
                                              SeparationConstraint::Settings{.distance_m = 1.0}),
       std::make_shared<FloorConstraint>("t.floor", PositionSelector{1},
                                         FloorConstraint::Settings{.floor_m = 0.2})});
  const int n = problem.dimension();
  const int m = problem.constraint_count();
  ASSERT_EQ(m, 8);
  Random random(11);
  Eigen::MatrixXd decisions(n, 9);
  for (Eigen::Index k = 0; k < decisions.cols(); ++k) {
    for (int i = 0; i < n; ++i) decisions(i, k) = 6.0 * random.uniform() - 3.0;
  }
  Eigen::VectorXd costs(decisions.cols());
  Eigen::MatrixXd values(m, decisions.cols());
  problem.evaluate_batch(decisions, costs, values);
  // The same candidates one at a time, and as batches of one in reverse order.
  Eigen::VectorXd scalar_values(m);
  Eigen::VectorXd one_cost(1);
  Eigen::MatrixXd one_values(m, 1);
  for (Eigen::Index k = decisions.cols() - 1; k >= 0; --k) {
    problem.evaluate_constraints(decisions.col(k), scalar_values);
    EXPECT_EQ(costs[k], problem.evaluate(decisions.col(k))) << "candidate " << k;
    EXPECT_EQ(values.col(k), scalar_values) << "candidate " << k;
    problem.evaluate_batch(decisions.col(k), one_cost, one_values);
    EXPECT_EQ(one_cost[0], costs[k]) << "candidate " << k;
    EXPECT_EQ(one_values.col(0), values.col(k)) << "candidate " << k;
  }
  // Some candidate breaks some constraint, so the values are not all trivially equal.
  EXPECT_GT(values.maxCoeff(), 0.0);
}

TEST(ConstraintDerivatives, FloorJacobianMatchesCentralDifferences) {
  // Rising through the floor at 0.2 m: some steps violate it, some keep it.
  const auto dynamics = std::make_shared<PointMass>();
  const Horizon horizon{4, 0.5};
  auto cost = std::make_shared<Cost>();
  cost->add(std::make_shared<EffortTerm>("t.effort"));
  const MpcProblem problem(
      0, 0.0, dynamics, horizon, Eigen::Vector4d(0.0, 0.0, 1.0, 0.4), cost, {}, std::nullopt,
      {std::make_shared<FloorConstraint>("t.floor", PositionSelector{1},
                                         FloorConstraint::Settings{.floor_m = 0.2})});
  ASSERT_EQ(problem.inequality_constraint_count(), 4);
  const int n = problem.dimension();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    Random random(seed);
    Eigen::VectorXd z(n);
    for (int i = 0; i < n; ++i) z[i] = 2.0 * random.uniform() - 1.0;
    Eigen::VectorXd values(4), up_values(4), down_values(4), plain(4);
    Eigen::MatrixXd jacobian(4, n);
    problem.evaluate_constraint_jacobian(z, values, jacobian);
    problem.evaluate_constraints(z, plain);
    EXPECT_LT((values - plain).cwiseAbs().maxCoeff(), 1e-12);
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd up = z, down = z;
      up[i] += 1e-6;
      down[i] -= 1e-6;
      problem.evaluate_constraints(up, up_values);
      problem.evaluate_constraints(down, down_values);
      const Eigen::VectorXd fd = (up_values - down_values) / 2e-6;
      EXPECT_LT((jacobian.col(i) - fd).cwiseAbs().maxCoeff(), 1e-5)
          << "seed " << seed << " column " << i;
    }
    // y(k+1) = 0.4 dt + a_y dt^2 / 2: its row is a_y(k)'s alone, -dt^2 / 2.
    EXPECT_NEAR(jacobian(0, 1), -0.125, 1e-12);
    EXPECT_NEAR(jacobian(0, 0), 0.0, 1e-12);
  }
  EXPECT_EQ(problem.constraint_label(3), "floor at k+4 of agent 0 at t = 0 s");
}

class NeedsGradient final : public Solver {
 public:
  std::string name() const override { return "needs-gradient"; }
  SolverCapabilities capabilities() const override {
    SolverCapabilities c;
    c.needs_gradient = true;
    return c;
  }

 protected:
  SolveResult do_solve(const LocalProblem&, const WarmStart&, std::uint64_t) override { return {}; }
};

TEST(GradientRefusal, NamesTheTermWithoutDerivatives) {
  auto cost = std::make_shared<Cost>();
  cost->add(std::make_shared<EffortTerm>("user.effort"));
  cost->add(std::make_shared<testing::TermWithoutDerivatives>());
  const MpcProblem problem(2, 0.0, std::make_shared<PointMass>(), {2, 0.5}, Eigen::Vector4d::Zero(),
                           cost, {});
  NeedsGradient solver;
  try {
    solver.solve(problem, {}, 1);
    FAIL() << "solved a problem without derivatives";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_THAT(message, HasSubstr("this solver needs gradients and the problem offers none: "
                                   "cost term 'test.plain' offers no derivatives"));
    EXPECT_THAT(message, Not(HasSubstr("user.effort")));
  }
  // A switched-off plain term does not count.
  cost->set_enabled("test.plain", false);
  const MpcProblem fixed(2, 0.0, std::make_shared<PointMass>(), {2, 0.5}, Eigen::Vector4d::Zero(),
                         cost, {});
  EXPECT_TRUE(fixed.has_gradient());
  EXPECT_EQ(fixed.missing_derivatives(), "");
}

TEST(GradientRefusal, NamesDynamicsWithoutDerivatives) {
  class PlainCart final : public Dynamics {
   public:
    int state_dim() const override { return 2; }
    int control_dim() const override { return 1; }
    std::vector<std::string> state_names() const override { return {"x_m", "v_mps"}; }
    std::vector<std::string> control_names() const override { return {"a_mps2"}; }
    Eigen::VectorXd control_lower() const override { return Eigen::VectorXd::Constant(1, -1.0); }
    Eigen::VectorXd control_upper() const override { return Eigen::VectorXd::Constant(1, 1.0); }
    void step(const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& u, double dt,
              Eigen::Ref<Eigen::VectorXd> next) const override {
      next << x[0] + x[1] * dt, x[1] + u[0] * dt;
    }
    Eigen::Vector3d position_m(const Eigen::Ref<const Eigen::VectorXd>& x) const override {
      return {x[0], 0.0, 0.0};
    }
  };
  auto cost = std::make_shared<Cost>();
  cost->add(std::make_shared<EffortTerm>("user.effort"));
  const MpcProblem problem(0, 0.0, std::make_shared<PlainCart>(), {2, 0.5}, Eigen::Vector2d::Zero(),
                           cost, {});
  NeedsGradient solver;
  try {
    solver.solve(problem, {}, 1);
    FAIL() << "solved a problem without derivatives";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("offers none: the dynamics (state x_m, v_mps) offer no "
                                        "derivatives"));
  }
}

// Three agents on a line over four ticks: agents 1 and 2 close in on their slots beside
// agent 0, and agents 0 and 2 pass closest at t = 2.
RunRecord synthetic_record() {
  RunRecord r;
  r.agents.resize(3);
  r.times_s = {0.0, 1.0, 2.0, 3.0};
  const double x[3][4] = {{0, 0, 0, 0}, {10, 6, 4.5, 5.2}, {-4, -2, -0.5, -4.9}};
  r.positions_m.resize(3);
  r.states.resize(3);
  for (int a = 0; a < 3; ++a) {
    for (int t = 0; t < 4; ++t) {
      r.positions_m[a].push_back(Eigen::Vector3d(x[a][t], 0.0, 0.0));
      r.states[a].push_back(Eigen::Vector2d(x[a][t], 0.0));
    }
  }
  return r;
}

TEST(Metrics, FormationErrorAndFormedAt) {
  const RunRecord r = synthetic_record();
  // Slots 5 m either side of agent 0.
  const SlotFunction slot = [](const RunRecord& record, int agent, int tick) {
    return Eigen::Vector3d(record.positions_m[0][tick] +
                           Eigen::Vector3d(agent == 1 ? 5.0 : -5.0, 0.0, 0.0));
  };
  const FormationError error = formation_error(r, {1, 2}, slot);
  ASSERT_EQ(error.summed.size(), 4u);
  EXPECT_NEAR(error.summed[0], 5.0 + 1.0, 1e-12);
  EXPECT_NEAR(error.summed[1], 1.0 + 3.0, 1e-12);
  EXPECT_NEAR(error.summed[2], 0.5 + 4.5, 1e-12);
  EXPECT_NEAR(error.summed[3], 0.2 + 0.1, 1e-12);
  EXPECT_NEAR(error.largest[2], 4.5, 1e-12);
  const FormationSummary summary = summarise(error, r, 5.5);
  EXPECT_NEAR(summary.initial_summed_m, 6.0, 1e-12);
  EXPECT_NEAR(summary.final_summed_m, 0.3, 1e-12);
  EXPECT_NEAR(summary.final_largest_m, 0.2, 1e-12);
  EXPECT_EQ(summary.formed_at_s, 1.0);                   // below 5.5 from t = 1 on (6 at t = 0)
  EXPECT_EQ(summarise(error, r, 5.0).formed_at_s, 3.0);  // 5.0 at t = 2 is not below
  EXPECT_EQ(summarise(error, r, 5.0, FormationMeasure::summed, Bound::at_or_below).formed_at_s,
            1.0);
  EXPECT_EQ(summarise(error, r, 4.0, FormationMeasure::largest).formed_at_s, 3.0);
  EXPECT_TRUE(std::isnan(summarise(error, r, 0.1).formed_at_s));
  EXPECT_THROW(formation_error(r, {3}, slot), Error);
}

TEST(Metrics, ClosestPair) {
  const RunRecord r = synthetic_record();
  const ClosestApproach closest = closest_pair(r);
  EXPECT_NEAR(closest.distance_m, 0.5, 1e-12);
  EXPECT_EQ(closest.time_s, 2.0);
  EXPECT_EQ(closest.tick, 2);
  EXPECT_EQ(closest.agent_a, 0);
  EXPECT_EQ(closest.agent_b, 2);
  // The same as the unfiltered min_separation.
  EXPECT_EQ(min_separation(r).min_distance_m, closest.distance_m);
  const auto per_tick = closest_pair_per_tick(r);
  EXPECT_NEAR(per_tick[3].distance_m, 4.9, 1e-12);
  EXPECT_EQ(per_tick[3].agent_b, 2);
  // Agent 2 not counted before t = 3: the closest is then 4.5 (agents 0 and 1 at t = 2).
  const ClosestApproach late =
      closest_pair(r, [&](int agent, int tick) { return agent != 2 || r.times_s[tick] >= 3.0; });
  EXPECT_NEAR(late.distance_m, 4.5, 1e-12);
  EXPECT_EQ(late.agent_b, 1);
  // Nobody counted.
  const ClosestApproach none = closest_pair(r, [](int, int) { return false; });
  EXPECT_TRUE(std::isinf(none.distance_m));
  EXPECT_TRUE(std::isnan(none.time_s));
  EXPECT_EQ(none.agent_a, -1);
}

}  // namespace
}  // namespace skein
