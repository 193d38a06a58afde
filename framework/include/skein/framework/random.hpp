#pragma once
// Seeded random streams. Every stochastic draw in a run comes from a stream whose seed
// is derived from (scenario seed, agent id, controller step), so a run is identical
// from run to run and for any thread count: no stream is shared between agents.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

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
// the twist constant with a mask instead, in SIMD lanes (random_lanes.cpp).
class Mt19937_64 {
 public:
  using result_type = std::uint64_t;
  static constexpr std::size_t state_size = 312;

  explicit Mt19937_64(std::uint64_t seed);

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  result_type operator()() {
    if (next_ >= state_size) refill();
    return temper(state_[next_++]);
  }

  // The output function: operator() returns the next state word tempered.
  static result_type temper(result_type z) {
    z ^= (z >> 29) & 0x5555555555555555ULL;
    z ^= (z << 17) & 0x71d67fffeda60000ULL;
    z ^= (z << 37) & 0xfff7eee000000000ULL;
    return z ^ (z >> 43);
  }

  // For draws in SIMD lanes: the next state words, untempered, at least one and at most
  // `max` (> 0), refilling first when none is left. They are consumed: tempered, they
  // are the outputs operator() would have given, in order.
  std::span<const std::uint64_t> take_untempered(std::size_t max) {
    if (next_ >= state_size) refill();
    const std::size_t count = std::min(max, state_size - next_);
    const std::span<const std::uint64_t> words(state_.data() + next_, count);
    next_ += count;
    return words;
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
  double uniform() { return unit(engine_()); }
  double uniform(double low, double high) { return low + (high - low) * uniform(); }

  // For draws in SIMD lanes (lanes/random_lanes-inl.hpp): the next `count` engine words,
  // untempered and contiguous. uniform_of_word() of each, in order, is what `count`
  // calls of uniform() would have returned. A view of the engine's state, valid until
  // the next draw, or the words copied into `spill` (room for `count`) when they
  // straddle a refill.
  const std::uint64_t* next_words(std::size_t count, std::uint64_t* spill) {
    if (count == 0) return spill;
    std::span<const std::uint64_t> words = engine_.take_untempered(count);
    if (words.size() == count) return words.data();
    std::uint64_t* out = std::copy(words.begin(), words.end(), spill);
    for (std::size_t left = count - words.size(); left > 0; left -= words.size()) {
      words = engine_.take_untempered(left);
      out = std::copy(words.begin(), words.end(), out);
    }
    return spill;
  }
  // uniform() of an untempered engine word (next_words).
  static double uniform_of_word(std::uint64_t untempered) {
    return unit(Mt19937_64::temper(untempered));
  }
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
  // An output's top 53 bits as a double in [0, 1).
  static double unit(std::uint64_t word) { return static_cast<double>(word >> 11) * 0x1.0p-53; }

  Mt19937_64 engine_;
};

}  // namespace skein
