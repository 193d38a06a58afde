#include <gtest/gtest.h>

#include <random>
#include <set>
#include <string>
#include <vector>

#include "lane_support.hpp"
#include "skein/framework/random.hpp"

namespace skein {
namespace {

TEST(Random, SameSeedSameStream) {
  Random a(42);
  Random b(42);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.uniform(), b.uniform());
}

// The literals below were computed outside skein (splitmix64 and mt19937_64 written out
// in Python from their definitions), so a change of engine, seeding, mixing or of our
// conversions fails here rather than silently changing every run.
TEST(Random, StreamIsPinnedAcrossBuilds) {
  EXPECT_EQ(mix_seed(1), 10451216379200822465ULL);
  Random raw(1);  // the engine is seeded with mix_seed(1)
  EXPECT_EQ(raw.engine()(), 9822250072823399003ULL);
  EXPECT_EQ(raw.engine()(), 16467381930425171000ULL);
  Random random(1);
  EXPECT_EQ(random.uniform(), 0.5324652433825516);  // 9822250072823399003 >> 11, * 2^-53
  EXPECT_EQ(random.uniform(), 0.8926985632057755);
  EXPECT_EQ(random.uniform(), 0.8904958874189624);
  EXPECT_EQ(random.uniform(), 0.5553191281704938);
  Random indices(3);
  const std::uint64_t expected_indices[] = {0, 6, 1, 4, 1, 4};
  for (const std::uint64_t expected : expected_indices) EXPECT_EQ(indices.index(7), expected);
  // Box-Muller through the C library's log and cos: equal to the last bit or two.
  Random normals(11);
  EXPECT_NEAR(normals.normal(), 0.11488167137263662, 1e-15);
  EXPECT_NEAR(normals.normal(), 0.7872828532631091, 1e-15);
  EXPECT_NEAR(normals.normal(), -0.10448151338878346, 1e-15);
}

// skein's engine is the standard's mt19937_64, output for output: across many refills
// (312 outputs each, refilled in SIMD lanes) and seeds, including 0 and all ones, on
// every dispatch target.
TEST(Random, EngineMatchesTheStandardMt19937_64) {
  testing::on_every_target([](const std::string&) {
    for (const std::uint64_t seed : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{5489},
                                     mix_seed(7), ~std::uint64_t{0}}) {
      Mt19937_64 ours(seed);
      std::mt19937_64 standard(seed);
      for (int i = 0; i < 20 * 312 + 5; ++i) ASSERT_EQ(ours(), standard()) << seed << " " << i;
    }
  });
}

// next_words hands out the words uniform() would have drawn, in order: as a view of the
// engine's state, or spilled into the caller's buffer where they straddle a refill.
TEST(Random, NextWordsAreTheDrawsUniformWouldHaveMade) {
  Random words(21);
  Random draws(21);
  std::vector<std::uint64_t> spill(40);
  int spilled = 0;
  for (std::size_t count = 1, total = 0; total < 5 * 312; count = count % 40 + 1) {
    const std::uint64_t* taken = words.next_words(count, spill.data());
    spilled += taken == spill.data() ? 1 : 0;
    for (std::size_t k = 0; k < count; ++k) {
      ASSERT_EQ(Random::uniform_of_word(taken[k]), draws.uniform()) << total + k;
    }
    total += count;
  }
  EXPECT_GE(spilled, 3);  // every refill but the first, when a take straddles it
  EXPECT_EQ(words.uniform(), draws.uniform());  // and the streams go on together
}

TEST(Random, DerivedSeedsArePinnedAndTellTheAgentFromTheStep) {
  // Agent != step throughout, so a seed that swapped them (or dropped one) fails.
  EXPECT_EQ(derive_seed(7, 1, 2), 1650069959653123811ULL);
  EXPECT_EQ(derive_seed(7, 2, 1), 7657004998645395394ULL);
  EXPECT_EQ(derive_seed(7, 3, 11), 8055240834621979715ULL);
  EXPECT_EQ(derive_seed(7, 11, 3), 8548497205895631766ULL);
  EXPECT_EQ(derive_seed(99, 0, 1), 4366331385193625680ULL);
  EXPECT_EQ(derive_seed(99, 1, 0), 17460244432007188681ULL);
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
