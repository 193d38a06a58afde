#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "skein/framework/error.hpp"
#include "skein/framework/mpc/prediction.hpp"
#include "skein/framework/mpc/horizon.hpp"
#include "test_model.hpp"

namespace skein {
namespace {

using testing::PlanarDoubleIntegrator;

TEST(Rollout, MatchesStepsComputedByHand) {
  const PlanarDoubleIntegrator dynamics(3.0, 10.0);
  Eigen::VectorXd x0(4);
  x0 << 0.0, 0.0, 1.0, 0.0;  // at the origin, 1 m/s east
  Eigen::MatrixXd u(2, 2);
  u << 1.0, 0.0,  //
      0.0, 2.0;   // column 0: (1, 0), column 1: (0, 2)
  const Prediction p = rollout(dynamics, x0, ControlSequence(u), 0.5, 10.0);

  ASSERT_EQ(p.count(), 3);
  EXPECT_DOUBLE_EQ(p.start_time_s, 10.0);
  // Step 1: p = v dt + a dt^2 / 2 = 0.5 + 0.125; v = 1 + 0.5.
  EXPECT_NEAR(p.states(0, 1), 0.625, 1e-12);
  EXPECT_NEAR(p.states(1, 1), 0.0, 1e-12);
  EXPECT_NEAR(p.states(2, 1), 1.5, 1e-12);
  EXPECT_NEAR(p.states(3, 1), 0.0, 1e-12);
  // Step 2: x = 0.625 + 1.5 * 0.5; y = 2 * 0.25 / 2; vy = 2 * 0.5.
  EXPECT_NEAR(p.states(0, 2), 1.375, 1e-12);
  EXPECT_NEAR(p.states(1, 2), 0.25, 1e-12);
  EXPECT_NEAR(p.states(2, 2), 1.5, 1e-12);
  EXPECT_NEAR(p.states(3, 2), 1.0, 1e-12);
}

// A different acceleration every step from a moving start, against the closed form:
// control a_j acts for one step from t_j, so at t_k
//   v = v0 + sum_{j<k} a_j dt,   p = p0 + v0 t_k + sum_{j<k} a_j (dt^2 / 2 + dt (t_k - t_{j+1}))
// (the speed stays under the cap).
TEST(Rollout, IntoAPreallocatedBufferMatchesTheClosedForm) {
  const PlanarDoubleIntegrator dynamics(3.0, 10.0);
  const Eigen::Vector2d p0(1.0, -2.0);
  const Eigen::Vector2d v0(0.5, 0.25);
  const Eigen::VectorXd x0 = Eigen::Vector4d(p0.x(), p0.y(), v0.x(), v0.y());
  Eigen::MatrixXd u(2, 4);
  u << 0.3, 0.2, 0.1, 0.0,  //
      -0.6, -0.35, -0.1, 0.15;
  const double dt = 0.2;
  // Filled with NaN first: every column must be written.
  Eigen::MatrixXd states = Eigen::MatrixXd::Constant(4, 5, std::nan(""));
  rollout_into(dynamics, x0, u, dt, states);
  const Prediction p = rollout(dynamics, x0, ControlSequence(u), dt, 3.0);
  ASSERT_EQ(p.count(), 5);
  EXPECT_DOUBLE_EQ(p.start_time_s, 3.0);
  EXPECT_DOUBLE_EQ(p.dt_s, dt);
  for (int k = 0; k <= 4; ++k) {
    const double t_k = dt * k;
    Eigen::Vector2d position = p0 + v0 * t_k;
    Eigen::Vector2d velocity = v0;
    for (int j = 0; j < k; ++j) {
      velocity += u.col(j) * dt;
      position += u.col(j) * (0.5 * dt * dt + dt * (t_k - dt * (j + 1)));
    }
    for (const Eigen::MatrixXd* m : {&std::as_const(states), &p.states}) {
      EXPECT_NEAR((*m)(0, k), position.x(), 1e-12) << "k=" << k;
      EXPECT_NEAR((*m)(1, k), position.y(), 1e-12) << "k=" << k;
      EXPECT_NEAR((*m)(2, k), velocity.x(), 1e-12) << "k=" << k;
      EXPECT_NEAR((*m)(3, k), velocity.y(), 1e-12) << "k=" << k;
    }
  }
  // At t = 0.8 s by hand: x = 1.4 + 0.04 (0.3 * 3.5 + 0.2 * 2.5 + 0.1 * 1.5),
  // y = -1.8 + 0.04 (-0.6 * 3.5 - 0.35 * 2.5 - 0.1 * 1.5 + 0.15 * 0.5), v = v0 + 0.2 sum a.
  EXPECT_NEAR(states(0, 4), 1.468, 1e-12);
  EXPECT_NEAR(states(1, 4), -1.922, 1e-12);
  EXPECT_NEAR(states(2, 4), 0.62, 1e-12);
  EXPECT_NEAR(states(3, 4), 0.07, 1e-12);
}

TEST(ControlSequence, ShiftDropsTheFirstAndHoldsTheLast) {
  Eigen::MatrixXd u(2, 3);
  u << 1, 2, 3,  //
      4, 5, 6;
  const ControlSequence shifted = ControlSequence(u).shifted();
  Eigen::MatrixXd expected(2, 3);
  expected << 2, 3, 3,  //
      5, 6, 6;
  EXPECT_EQ(shifted.values(), expected);
}

TEST(ControlSequence, FlatLayoutIsStepAfterStep) {
  Eigen::VectorXd flat(6);
  flat << 1, 4, 2, 5, 3, 6;  // u0 = (1, 4), u1 = (2, 5), u2 = (3, 6)
  const auto sequence = ControlSequence::from_flat(flat, 2);
  EXPECT_EQ(sequence.steps(), 3);
  EXPECT_EQ(sequence.at(1), Eigen::Vector2d(2, 5));
  EXPECT_EQ(sequence.flat(), flat);
  Eigen::VectorXd expected(6);
  expected << 2, 5, 3, 6, 3, 6;
  EXPECT_EQ(shift_held(flat, 2), expected);
}

TEST(Prediction, ExtendHeldAddsOneStepWithTheLastControl) {
  const PlanarDoubleIntegrator dynamics(3.0, 10.0);
  const Eigen::VectorXd x0 = Eigen::Vector4d(0.0, 0.0, 0.0, 0.0);
  Eigen::MatrixXd u(2, 2);
  u << 1.0, 2.0,  //
      0.0, 0.0;
  const Prediction p = rollout(dynamics, x0, ControlSequence(u), 1.0, 0.0);
  const Prediction extended = extend_held(dynamics, p);
  ASSERT_EQ(extended.count(), 4);
  EXPECT_TRUE(extended.states.leftCols(3).isApprox(p.states));
  // x: 0 -> 0.5 (a = 1) -> 2.5 (v = 1, a = 2); the third step repeats a = 2 from
  // v = 3: x -> 2.5 + 3 + 1 = 6.5, v -> 5.
  EXPECT_NEAR(extended.states(0, 2), 2.5, 1e-12);
  EXPECT_NEAR(extended.states(2, 3), 5.0, 1e-12);
  EXPECT_NEAR(extended.states(0, 3), 6.5, 1e-12);
}

TEST(Prediction, WindowAlignsByTime) {
  Prediction p;
  p.start_time_s = 1.0;
  p.dt_s = 0.5;
  p.states = Eigen::MatrixXd(1, 4);
  p.states << 10, 11, 12, 13;
  EXPECT_EQ(p.window(1.5, 3), (Eigen::MatrixXd(1, 3) << 11, 12, 13).finished());
  EXPECT_THROW(p.window(1.5, 4), Error);   // runs past the end
  EXPECT_THROW(p.window(1.25, 2), Error);  // between columns
  EXPECT_THROW(p.window(0.5, 2), Error);   // before the start
}

TEST(Dynamics, NeutralControlIsZeroClampedIntoTheBounds) {
  const PlanarDoubleIntegrator dynamics(3.0, 2.0);
  EXPECT_EQ(dynamics.neutral_control(), Eigen::Vector2d::Zero());
}

TEST(Horizon, StepsPerPeriodRefusesRatiosPastInt) {
  EXPECT_EQ(steps_per_period(1e300, 0.1), std::nullopt);
  EXPECT_EQ(steps_per_period(std::numeric_limits<double>::infinity(), 1.0), std::nullopt);
  EXPECT_EQ(steps_per_period(0.5, 0.1), 5);
}

}  // namespace
}  // namespace skein
