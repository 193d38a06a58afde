#include <gtest/gtest.h>

#include "skein/framework/error.hpp"
#include "skein/solvers/bounds_policy.hpp"

namespace skein::solvers {
namespace {

Eigen::VectorXd repaired(BoundsPolicy policy, double value, double parent) {
  Eigen::VectorXd trial = Eigen::VectorXd::Constant(1, value);
  Random random(1);
  repair(policy, trial, Eigen::VectorXd::Constant(1, parent), Eigen::VectorXd::Zero(1),
         Eigen::VectorXd::Ones(1), random);
  return trial;
}

TEST(BoundsPolicy, EachPolicyRepairsAsDocumented) {
  EXPECT_DOUBLE_EQ(repaired(BoundsPolicy::clip, 1.4, 0.5)[0], 1.0);
  EXPECT_DOUBLE_EQ(repaired(BoundsPolicy::clip, -0.4, 0.5)[0], 0.0);
  EXPECT_DOUBLE_EQ(repaired(BoundsPolicy::reflect, 1.25, 0.5)[0], 0.75);
  EXPECT_DOUBLE_EQ(repaired(BoundsPolicy::reflect, -0.25, 0.5)[0], 0.25);
  EXPECT_DOUBLE_EQ(repaired(BoundsPolicy::reflect, 3.5, 0.5)[0], 0.0);  // overshoot: clipped
  EXPECT_DOUBLE_EQ(repaired(BoundsPolicy::midpoint, 1.4, 0.5)[0], 0.75);
  EXPECT_DOUBLE_EQ(repaired(BoundsPolicy::midpoint, -3.0, 0.2)[0], 0.1);
  const double resampled = repaired(BoundsPolicy::resample, 7.0, 0.5)[0];
  EXPECT_GE(resampled, 0.0);
  EXPECT_LE(resampled, 1.0);
  EXPECT_DOUBLE_EQ(repaired(BoundsPolicy::midpoint, 0.3, 0.9)[0], 0.3);  // inside: untouched
}

TEST(BoundsPolicy, ParsesNamesAndRejectsOthers) {
  EXPECT_EQ(parse_bounds_policy("reflect", "x"), BoundsPolicy::reflect);
  EXPECT_THROW(parse_bounds_policy("bounce", "x"), InputError);
}

}  // namespace
}  // namespace skein::solvers
