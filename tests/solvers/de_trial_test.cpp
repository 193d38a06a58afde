// DE's trial in SIMD lanes gives the component-by-component build's bits on every
// dispatch target: every bounds policy, dimensions around every lane count and past 64
// (the outside bits' second word), components outside the box, NaN, signed zeros, and
// crossover rates 0 and 1.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "lane_support.hpp"
#include "skein/framework/lanes/lane_math.hpp"
#include "skein/framework/random.hpp"
#include "skein/solvers/de_trial.hpp"

namespace skein::solvers {
namespace {

// The arrays behind one DeTrialParts.
struct TrialInputs {
  std::vector<double> target, x1, x2, x3, lower, upper;
  std::vector<std::uint64_t> words;
  int forced = 0;

  TrialInputs(int dimension, std::uint64_t seed) {
    Random random(seed);
    for (int d = 0; d < dimension; ++d) {
      lower.push_back(-1.0 - 0.1 * d);
      upper.push_back(1.0 + 0.05 * d);
      target.push_back(random.uniform(lower.back(), upper.back()));
      // Mutants x1 + 0.8 (x2 - x3) leave the box on either side about half the time.
      x1.push_back(random.uniform(-2.0, 2.0));
      x2.push_back(random.uniform(-2.0, 2.0));
      x3.push_back(random.uniform(-2.0, 2.0));
    }
    Mt19937_64 engine(seed);
    for (int d = 0; d + 1 < dimension; ++d) words.push_back(engine());
    forced = static_cast<int>(seed * 7 % static_cast<std::uint64_t>(dimension));
    // The edges: a NaN mutant, a mutant exactly on a bound, a negative zero target.
    if (seed % 4 == 1) x1[dimension / 2] = std::numeric_limits<double>::quiet_NaN();
    if (seed % 4 == 2) {
      x1[0] = upper[0];
      x2[0] = x3[0];
    }
    if (seed % 4 == 3) target[dimension - 1] = -0.0;
  }

  DeTrialParts parts(double rate, std::optional<BoundsPolicy> repair, double* trial,
                     std::uint64_t* outside) const {
    return {.dimension = static_cast<int>(target.size()),
            .forced = forced,
            .coin_words = words.data(),
            .target = target.data(),
            .x1 = x1.data(),
            .x2 = x2.data(),
            .x3 = x3.data(),
            .lower = lower.data(),
            .upper = upper.data(),
            .weight = 0.8,
            .rate = rate,
            .repair = repair,
            .trial = trial,
            .outside = outside};
  }
};

TEST(DeTrial, LanesGiveTheScalarBuildsBitsOnEveryTarget) {
  const std::optional<BoundsPolicy> repairs[] = {BoundsPolicy::clip, BoundsPolicy::reflect,
                                                 BoundsPolicy::midpoint, BoundsPolicy::resample,
                                                 std::nullopt};
  int answered = 0;
  for (const int dimension : {1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 64, 65, 70}) {
    for (const double rate : {0.0, 0.6, 1.0}) {
      for (const std::optional<BoundsPolicy>& repair : repairs) {
        for (std::uint64_t seed = 1; seed <= 4; ++seed) {
          SCOPED_TRACE("dimension " + std::to_string(dimension) + ", rate " + std::to_string(rate) +
                       ", seed " + std::to_string(seed));
          const TrialInputs inputs(dimension, seed);
          const std::size_t words = (dimension + 63) / 64;
          std::vector<double> scalar(dimension);
          std::vector<std::uint64_t> scalar_outside(words, 0);
          const int scalar_count =
              build_de_trial(inputs.parts(rate, repair, scalar.data(), scalar_outside.data()));
          testing::on_every_target([&](const std::string&) {
            std::vector<double> lanes(dimension, 12345.0);
            std::vector<std::uint64_t> lanes_outside(words, 0);
            const int count = build_de_trial_lanes(
                inputs.parts(rate, repair, lanes.data(), lanes_outside.data()));
            if (count == kNoLanes) {
              EXPECT_LT(lanes::lane_count(), 4);
              for (const double v : lanes) EXPECT_EQ(v, 12345.0) << "written without lanes";
              return;
            }
            ++answered;
            EXPECT_EQ(count, scalar_count);
            EXPECT_EQ(lanes_outside, scalar_outside);
            for (int d = 0; d < dimension; ++d) {
              EXPECT_EQ(std::bit_cast<std::uint64_t>(lanes[d]),
                        std::bit_cast<std::uint64_t>(scalar[d]))
                  << "component " << d << ": " << lanes[d] << " against " << scalar[d];
            }
          });
        }
      }
    }
  }
  // This machine has AVX2 or AVX-512 (CI's does): then some target must have answered.
  if (lanes::lane_count() >= 4) {
    EXPECT_GT(answered, 0);
  }
}

// What the scalar build leaves outside is what a resample pass must redraw: exactly the
// components outside their box (NaN among them), and none with a repair policy.
TEST(DeTrial, LeftOutsideAreExactlyTheComponentsOutsideTheirBox) {
  const TrialInputs inputs(70, 1);  // a NaN mutant at component 35
  std::vector<double> trial(70);
  std::vector<std::uint64_t> outside(2, 0);
  const int count = build_de_trial(inputs.parts(1.0, std::nullopt, trial.data(), outside.data()));
  int marked = 0;
  for (int d = 0; d < 70; ++d) {
    const bool inside = trial[d] >= inputs.lower[d] && trial[d] <= inputs.upper[d];
    const bool bit = ((outside[d / 64] >> (d % 64)) & 1) != 0;
    EXPECT_EQ(bit, !inside) << "component " << d;
    marked += bit ? 1 : 0;
  }
  EXPECT_EQ(count, marked);
  EXPECT_GT(count, 10);
  EXPECT_TRUE(std::isnan(trial[35]));
  std::vector<std::uint64_t> none(2, 0);
  EXPECT_EQ(build_de_trial(inputs.parts(1.0, BoundsPolicy::clip, trial.data(), none.data())), 0);
  EXPECT_EQ(none, std::vector<std::uint64_t>(2, 0));
}

}  // namespace
}  // namespace skein::solvers
