#pragma once
// Seeded random streams. Every stochastic draw in a run comes from a stream whose seed
// is derived from (scenario seed, agent id, controller step), so a run is identical
// from run to run and for any thread count: no stream is shared between agents.
#include <cstdint>
#include <random>

#include "skein/framework/error.hpp"

namespace skein {

// splitmix64 finaliser: a bijective 64-bit mix with good avalanche.
std::uint64_t mix_seed(std::uint64_t value);

// Seed of the stream agent `agent_id` uses at its controller step `step`.
std::uint64_t derive_seed(std::uint64_t scenario_seed, std::uint64_t agent_id, std::uint64_t step);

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

  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace skein
