// The engine's twist in SIMD lanes, compiled once per Highway target (foreach_target.h):
// shifts, masks and xors on 64-bit integers, so every target gives the standard's words.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "random_lanes.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include <cstddef>

#include "hwy/highway.h"
#include "skein/framework/random.hpp"

HWY_BEFORE_NAMESPACE();
namespace skein::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The twist's word: y from the upper bits of one and the lower bits of the next,
// shifted, with the constant entering where y's low bit is set.
constexpr std::uint64_t kUpperBits = ~std::uint64_t{0} << 31;
constexpr std::uint64_t kTwist = 0xb5026f5aa96619e9ULL;

std::uint64_t mixed(std::uint64_t high, std::uint64_t low) {
  const std::uint64_t y = (high & kUpperBits) | (low & ~kUpperBits);
  return (y >> 1) ^ ((0 - (y & 1)) & kTwist);
}

// state[k] = state[far(k)] ^ mixed(state[k], state[k + 1]) for k in [from, to), where
// far(k) = k + offset. Each block reads the next word before any block writes it, and
// far words either not yet rewritten (offset 156) or already rewritten (offset -156) as
// the recurrence wants: blocks of up to 8 lanes stay within the 156 between them.
void TwistRange(std::uint64_t* state, std::size_t from, std::size_t to, std::ptrdiff_t offset) {
  const hn::ScalableTag<std::uint64_t> du;
  const std::size_t n = hn::Lanes(du);
  const auto upper = hn::Set(du, kUpperBits);
  const auto lower = hn::Set(du, ~kUpperBits);
  const auto one = hn::Set(du, 1);
  const auto twist = hn::Set(du, kTwist);
  std::size_t k = from;
  for (; k + n <= to; k += n) {
    const auto y = hn::Or(hn::And(hn::LoadU(du, state + k), upper),
                          hn::And(hn::LoadU(du, state + k + 1), lower));
    const auto odd = hn::Sub(hn::Zero(du), hn::And(y, one));
    const auto word = hn::Xor(hn::ShiftRight<1>(y), hn::And(odd, twist));
    hn::StoreU(hn::Xor(hn::LoadU(du, state + k + offset), word), du, state + k);
  }
  for (; k < to; ++k) state[k] = state[k + offset] ^ mixed(state[k], state[k + 1]);
}

// The next 312 words of state (the standard's mt19937_64 twist).
void Twist(std::uint64_t* state) {
  constexpr std::size_t n = Mt19937_64::state_size;
  constexpr std::ptrdiff_t m = 156;
  TwistRange(state, 0, n - m, m);
  TwistRange(state, n - m, n - 1, m - static_cast<std::ptrdiff_t>(n));
  state[n - 1] = state[m - 1] ^ mixed(state[n - 1], state[0]);
}

}  // namespace skein::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace skein {

HWY_EXPORT(Twist);

void Mt19937_64::refill() {
  HWY_DYNAMIC_DISPATCH(Twist)(state_.data());
  next_ = 0;
}

}  // namespace skein
#endif  // HWY_ONCE
