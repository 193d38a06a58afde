// Runs shared between processes (transport.hpp): the spatial partition that assigns the
// agents.
#include <gtest/gtest.h>

#include <algorithm>

#include "skein/framework/error.hpp"
#include "skein/framework/random.hpp"
#include "spatial_partition.hpp"

namespace skein {
namespace {

TEST(SpatialPartition, GivesPartsThatDifferByAtMostOneAgent) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    Random random(seed);
    const int count = 1 + static_cast<int>(random.index(200));
    std::vector<Eigen::Vector3d> positions;
    for (int i = 0; i < count; ++i) {
      positions.emplace_back(random.uniform(-1e3, 1e3), random.uniform(-1e3, 1e3), random.uniform(0, 100));
    }
    for (const int parts : {1, 2, 3, 5, 8}) {
      const std::vector<int> owner = spatial_partition(positions, parts);
      std::vector<int> sizes(static_cast<std::size_t>(parts), 0);
      for (const int p : owner) {
        ASSERT_GE(p, 0);
        ASSERT_LT(p, parts);
        ++sizes[static_cast<std::size_t>(p)];
      }
      const auto [low, high] = std::minmax_element(sizes.begin(), sizes.end());
      EXPECT_LE(*high - *low, 1) << "seed " << seed << ", " << parts << " parts, " << count << " agents";
      EXPECT_EQ(owner, spatial_partition(positions, parts));  // the positions decide it
    }
  }
}

TEST(SpatialPartition, KeepsClustersTogether) {
  // Two groups of ten, far apart along y: two parts are the two groups.
  std::vector<Eigen::Vector3d> positions;
  for (int i = 0; i < 20; ++i) positions.emplace_back(i % 10, i < 10 ? 0.0 : 5000.0, 50.0);
  const std::vector<int> owner = spatial_partition(positions, 2);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(owner[static_cast<std::size_t>(i)], owner[i < 10 ? 0 : 10]);
  EXPECT_NE(owner[0], owner[10]);
  // More parts than agents: some parts are empty, none has two.
  const std::vector<int> sparse = spatial_partition({positions[0], positions[1]}, 3);
  EXPECT_NE(sparse[0], sparse[1]);
}

}  // namespace
}  // namespace skein
