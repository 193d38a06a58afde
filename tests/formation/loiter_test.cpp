// The fixed wing's tail with a stall speed, a loiter (fixed_wing.hpp), and the closed-form
// bounds on two holding patterns (holding_pattern.hpp) that the safety checks rest on.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "skein/formation/fixed_wing.hpp"
#include "skein/framework/loop/committed_plan.hpp"
#include "skein/framework/loop/safety.hpp"
#include "skein/framework/mpc/holding_pattern.hpp"
#include "skein/framework/random.hpp"

namespace skein::formation {
namespace {

constexpr double kBase = 0.1;

VehicleLimits stalling(double stall_mps) {
  VehicleLimits limits;
  limits.max_speed_mps = 90.0;
  limits.min_speed_mps = stall_mps;
  return limits;
}

Eigen::VectorXd wing_state(Random& random, double min_speed_mps) {
  Eigen::VectorXd s(6);
  s << random.uniform(-1e4, 1e4), random.uniform(-1e4, 1e4), random.uniform(100, 500),
      random.uniform(min_speed_mps, 90), random.uniform(-3.2, 3.2), random.uniform(-0.7, 0.7);
  return s;
}

// A plan that ends in the loiter flies, past its settling tick, the circle the pattern
// gives: the loop's own steps with the holding control meet the closed form to rounding,
// over ten thousand ticks (a quarter of an hour), from random states and plans.
TEST(Loiter, TheStepsFlownMeetThePatternsClosedForm) {
  const auto wing = std::make_shared<const FixedWing>(stalling(30.0));
  Random random(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd start = wing_state(random, 30.0);
    Eigen::VectorXd plan(9);
    for (int q = 0; q < 9; ++q) {
      const int c = q % 3;
      plan[q] = random.uniform(wing->control_lower()[c], wing->control_upper()[c]);
    }
    const CommittedPlan p = CommittedPlan::build(wing, start, 0, plan, 5, kBase);
    ASSERT_GT(p.settled_tick(), 15 - 1);
    ASSERT_TRUE(p.holding_at(p.settled_tick()).moving());
    EXPECT_FALSE(p.control_at(p.settled_tick()).has_value());
    Eigen::VectorXd state = start;
    Eigen::VectorXd next(6);
    double worst_m = 0.0;
    for (int tick = 0; tick < p.settled_tick() + 10'000; ++tick) {
      if (tick <= p.settled_tick()) {
        ASSERT_EQ(wing->position_m(state), p.position_at(tick)) << "tick " << tick;
      } else {
        worst_m = std::max(worst_m, (wing->position_m(state) - p.position_at(tick)).norm());
      }
      const auto control = p.control_at(tick);
      wing->step(state, control ? *control : *wing->holding_control(state, kBase), kBase, next);
      state = next;
    }
    EXPECT_LT(worst_m, 1e-8) << "trial " << trial;
    // The closed-form state agrees with the steps too (the heading to rounding).
    const Eigen::VectorXd held = p.state_at(p.settled_tick() + 10'000);
    EXPECT_LT((held - state).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;
    // Level, at the stall speed or above, on a circle of about V / chi_dot_max.
    EXPECT_EQ(state[FixedWing::flight_path], 0.0);
    EXPECT_GE(state[FixedWing::speed], 30.0);
    const HoldingPattern circle = p.holding_at(p.settled_tick());
    EXPECT_NEAR(circle.radius_m, state[FixedWing::speed] / wing->limits().max_heading_rate_radps,
                0.01 * circle.radius_m);
    // The plan's sphere holds the circle.
    for (int k = 0; k < 200; ++k) {
      const double from_centre_m = (p.position_at(p.settled_tick() + k) - p.bound().center_m).norm();
      ASSERT_LE(from_centre_m, p.bound().radius_m + 1e-9);
    }
  }
}

TEST(Loiter, WithoutAStallSpeedTheTailIsStillTheStop) {
  const auto wing = std::make_shared<const FixedWing>(VehicleLimits{});
  Eigen::VectorXd start(6);
  start << 0, 0, 100, 80, 0, 0;
  const CommittedPlan p = CommittedPlan::build(wing, start, 0, {}, 5, kBase);
  EXPECT_FALSE(p.holding_at(p.settled_tick()).moving());
  // 80 m/s braking at 5 m/s^2: 16 s, 640 m.
  EXPECT_EQ(p.settled_tick(), 160);
  EXPECT_NEAR(p.position_at(p.settled_tick() + 500).x(), 640.0, 5.0);
}

// Random pairs of patterns: every sampled tick and point on the chords between ticks
// lies between the closed-form bounds, and where both turn alike the least bound is
// nearly reached within a few revolutions (it is no looser than it need be).
TEST(HoldingPatterns, BoundTheDistanceOverEveryLaterTickAndChord) {
  Random random(5);
  for (int trial = 0; trial < 400; ++trial) {
    const auto pattern = [&](double turn) {
      HoldingPattern p;
      p.centre_m = Eigen::Vector3d(random.uniform(-300, 300), random.uniform(-300, 300),
                                   random.uniform(0, 30));
      p.radius_m = random.uniform() < 0.2 ? 0.0 : random.uniform(10, 200);
      p.phase_rad = random.uniform(-3.2, 3.2);
      p.turn_rad_per_tick = p.radius_m > 0.0 ? turn : 0.0;
      return p;
    };
    const double turn = random.uniform(0.01, 0.2);
    const HoldingPattern a = pattern(turn);
    const HoldingPattern b = pattern(random.uniform() < 0.5 ? turn : random.uniform(-0.2, 0.2));
    const double least_m = least_distance_m(a, b);
    const double greatest_m = greatest_distance_m(a, b);
    double sampled_min_m = 1e300;
    for (long k = 0; k < 3000; ++k) {
      const Eigen::Vector3d from = a.position_m(k) - b.position_m(k);
      const Eigen::Vector3d to = a.position_m(k + 1) - b.position_m(k + 1);
      for (const double f : {0.0, 0.25, 0.5, 0.75}) {
        const double d = (from + f * (to - from)).norm();
        ASSERT_GE(d, least_m - 1e-9) << "trial " << trial << ", tick " << k;
        ASSERT_LE(d, greatest_m + 1e-9) << "trial " << trial << ", tick " << k;
        sampled_min_m = std::min(sampled_min_m, d);
      }
    }
    if (a.turn_rad_per_tick == b.turn_rad_per_tick && (a.moving() || b.moving())) {
      const double w = (a.position_m(0) - a.centre_m - (b.position_m(0) - b.centre_m)).norm();
      // Some tick's phase comes within half a turn of the closest one, and the distance
      // changes by at most |w| per radian of phase.
      EXPECT_LE(sampled_min_m - least_m, w * turn + 1e-6) << "trial " << trial;
    }
  }
}

// Two wings loitering side by side, as a formation starts: their patterns keep the
// distance they start at, and the check passes them at any separation below it.
TEST(Loiter, TwoWingsSideBySideKeepTheirDistanceForEver) {
  const auto wing = std::make_shared<const FixedWing>(stalling(30.0));
  Eigen::VectorXd a(6), b(6);
  a << 0, 0, 60, 80, 0, 0;
  b << -100, 100, 60, 80, 0, 0;
  const CommittedPlan pa = CommittedPlan::build(wing, a, 0, {}, 5, kBase);
  const CommittedPlan pb = CommittedPlan::build(wing, b, 0, {}, 5, kBase);
  EXPECT_EQ(pa.settled_tick(), 0);
  EXPECT_NEAR(least_distance_m(pa.holding_at(0), pb.holding_at(0)), std::hypot(100.0, 100.0),
              1e-9);
  EXPECT_FALSE(first_conflict(pa, pb, 0, 141.0).has_value());
  const auto c = first_conflict(pa, pb, 0, 142.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->distance_m, std::hypot(100.0, 100.0), 1e-9);
}

}  // namespace
}  // namespace skein::formation
