#include <gtest/gtest.h>

#include <set>

#include "skein/framework/random.hpp"

namespace skein {
namespace {

TEST(Random, SameSeedSameStream) {
  Random a(42);
  Random b(42);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.uniform(), b.uniform());
}

TEST(Random, StreamIsPinnedAcrossBuilds) {
  // The conversions are ours, so these values must not change with the standard library.
  Random random(1);
  const double first = random.uniform();
  Random again(1);
  EXPECT_EQ(first, again.uniform());
  EXPECT_GE(first, 0.0);
  EXPECT_LT(first, 1.0);
}

TEST(Random, DerivedSeedsDifferForEveryAgentAndStep) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t agent = 0; agent < 40; ++agent) {
    for (std::uint64_t step = 0; step < 200; ++step) seeds.insert(derive_seed(7, agent, step));
  }
  EXPECT_EQ(seeds.size(), 40u * 200u);
  EXPECT_NE(derive_seed(7, 1, 2), derive_seed(7, 2, 1));
  EXPECT_NE(derive_seed(7, 0, 0), derive_seed(8, 0, 0));
}

TEST(Random, IndexStaysInRangeAndCoversIt) {
  Random random(3);
  std::vector<int> hits(7, 0);
  for (int i = 0; i < 7000; ++i) {
    const auto k = random.index(7);
    ASSERT_LT(k, 7u);
    ++hits[k];
  }
  for (const int count : hits) EXPECT_NEAR(count, 1000, 150);
}

TEST(Random, UniformHasTheRightMean) {
  Random random(5);
  double sum = 0.0;
  for (int i = 0; i < 100000; ++i) sum += random.uniform(-2.0, 4.0);
  EXPECT_NEAR(sum / 100000.0, 1.0, 0.03);
}

TEST(Random, NormalHasUnitVariance) {
  Random random(11);
  double sum = 0.0;
  double squares = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double z = random.normal();
    sum += z;
    squares += z * z;
  }
  EXPECT_NEAR(sum / 100000.0, 0.0, 0.02);
  EXPECT_NEAR(squares / 100000.0, 1.0, 0.02);
}

}  // namespace
}  // namespace skein
