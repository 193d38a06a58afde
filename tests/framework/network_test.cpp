#include <gtest/gtest.h>

#include "skein/framework/error.hpp"
#include "skein/framework/network.hpp"
#include "skein/framework/scenario.hpp"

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

TEST(Network, MadeFromTheScenarioSetting) {
  EXPECT_EQ(make_network({"all-to-all", 0.0})->describe(), "all-to-all");
  EXPECT_EQ(make_network({"range", 25.0})->describe(), "range-limited (25.000000 m)");
}

}  // namespace
}  // namespace skein
