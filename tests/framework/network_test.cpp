#include <gtest/gtest.h>

#include "skein/framework/error.hpp"
#include "skein/framework/loop/network.hpp"

namespace skein {
namespace {

TEST(Network, AllToAllDeliversEverything) {
  const AllToAllNetwork network;
  EXPECT_TRUE(network.delivers(0, 1, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1e9, 0, 0)));
}

TEST(Network, RangeLimitedDeliversWithinItsRangeOnly) {
  const RangeLimitedNetwork network(50.0);
  EXPECT_TRUE(network.delivers(0, 1, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(30, 40, 0)));
  EXPECT_FALSE(network.delivers(0, 1, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(30, 40, 1)));
  EXPECT_THROW(RangeLimitedNetwork(0.0), InputError);
}

// The same pair asked again and again as they move: each answer is about the positions
// it is given, never remembered from an earlier call.
TEST(Network, RangeLimitedFollowsThePairAsItMoves) {
  const RangeLimitedNetwork network(12.0);
  const Eigen::Vector3d receiver(5, -3, 60);
  // The sender passes the receiver along x at 10 m per step: 30, 20, 10, 0, -10, -20 m off,
  // then climbs straight above it.
  const double along_m[] = {30, 20, 10, 0, -10, -20};
  const bool expected[] = {false, false, true, true, true, false};
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d sender = receiver + Eigen::Vector3d(along_m[k], 0, 0);
    EXPECT_EQ(network.delivers(1, 0, sender, receiver), expected[k]) << "step " << k;
    EXPECT_EQ(network.delivers(0, 1, receiver, sender), expected[k]) << "step " << k;
  }
  EXPECT_TRUE(network.delivers(1, 0, receiver + Eigen::Vector3d(0, 0, 12), receiver));
  EXPECT_FALSE(network.delivers(1, 0, receiver + Eigen::Vector3d(0, 0, 12.001), receiver));
  EXPECT_TRUE(network.delivers(1, 0, receiver + Eigen::Vector3d(0, 0, 11.999), receiver));
}

}  // namespace
}  // namespace skein
