#pragma once
// Seeded random streams. Every stochastic draw in a run comes from a stream whose seed
// is derived from (scenario seed, agent id, controller step), so a run is identical
// from run to run and for any thread count: no stream is shared between agents.
#include <array>
#include <cstdint>
#include <limits>

#include "skein/framework/error.hpp"

namespace skein {

// splitmix64 finaliser: a bijective 64-bit mix with good avalanche.
std::uint64_t mix_seed(std::uint64_t value);

// Seed of the stream agent `agent_id` uses at its controller step `step`.
std::uint64_t derive_seed(std::uint64_t scenario_seed, std::uint64_t agent_id, std::uint64_t step);

// The 64-bit Mersenne Twister, output for output std::mt19937_64 (the standard fixes
// its parameters, seeding and output bit for bit; a test compares the two over many
// refills). Ours because libstdc++'s refill branches on a random bit of every word, a
// branch no predictor can learn: about half of the refill's 312 words mispredict,
// which cost more than everything else in a DE trial's draws. The refill here selects
// the twist constant with a mask instead.
class Mt19937_64 {
 public:
  using result_type = std::uint64_t;
  static constexpr std::size_t state_size = 312;

  explicit Mt19937_64(std::uint64_t seed);

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  result_type operator()() {
    if (next_ >= state_size) refill();
    result_type z = state_[next_++];
    z ^= (z >> 29) & 0x5555555555555555ULL;
    z ^= (z << 17) & 0x71d67fffeda60000ULL;
    z ^= (z << 37) & 0xfff7eee000000000ULL;
    return z ^ (z >> 43);
  }

 private:
  void refill();  // the twist: the next 312 words of state

  std::array<std::uint64_t, state_size> state_;
  std::size_t next_ = state_size;
};

// A portable random stream: the mt19937_64 engine is specified bit-for-bit by the
// standard; the conversions below are ours (std:: distributions differ between
// standard libraries), so the same seed gives the same numbers everywhere.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(mix_seed(seed)) {}

  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double low, double high) { return low + (high - low) * uniform(); }
  // Uniform integer in [0, count), count > 0 (Lemire's unbiased multiply-shift).
  // Inline: the evolutionary solvers draw several per trial.
  std::uint64_t index(std::uint64_t count) {
    SKEIN_ASSERT(count > 0, "Random::index needs a positive count");
    __extension__ using Wide = unsigned __int128;  // GCC/Clang extension; 64x64 -> 128 bits
    Wide product = static_cast<Wide>(engine_()) * count;
    auto low = static_cast<std::uint64_t>(product);
    // Rejection on the low product keeps the result unbiased. The threshold
    // 2^64 mod count is below count, so a low product at or above count is accepted
    // without the division that computes it (the same draws are accepted either way).
    if (low < count) {
      const std::uint64_t threshold = (0 - count) % count;
      while (low < threshold) {
        product = static_cast<Wide>(engine_()) * count;
        low = static_cast<std::uint64_t>(product);
      }
    }
    return static_cast<std::uint64_t>(product >> 64);
  }
  // Standard normal (Box-Muller; one value per call, portable).
  double normal();

  Mt19937_64& engine() { return engine_; }

 private:
  Mt19937_64 engine_;
};

}  // namespace skein
