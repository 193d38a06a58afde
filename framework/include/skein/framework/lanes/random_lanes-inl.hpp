// Random draws in SIMD lanes for one Highway dispatch target: engine words (from
// Random::next_words) to uniform() values, a lane each. Shifts, masks and xors on 64-bit
// integers and an exact conversion (the 53 bits fit a double), so every target gives
// Random::uniform_of_word's bits.
//
// Per-target header, as lane_ops-inl.hpp: include it after "hwy/highway.h" in a source
// that foreach_target.h compiles once per target.
#if defined(SKEIN_RANDOM_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SKEIN_RANDOM_LANES_INL_H_
#undef SKEIN_RANDOM_LANES_INL_H_
#else
#define SKEIN_RANDOM_LANES_INL_H_
#endif

#include <cstdint>

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace skein::lanes::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using WordTag = hn::ScalableTag<std::uint64_t>;
using Words = hn::Vec<WordTag>;

// Random::uniform_of_word in every lane: Mt19937_64::temper, then the top 53 bits
// scaled by 2^-53.
HWY_INLINE hn::Vec<hn::ScalableTag<double>> uniform_of_words(Words z) {
  const WordTag du;
  const hn::ScalableTag<std::int64_t> di;
  const hn::ScalableTag<double> dd;
  z = hn::Xor(z, hn::And(hn::ShiftRight<29>(z), hn::Set(du, 0x5555555555555555ULL)));
  z = hn::Xor(z, hn::And(hn::ShiftLeft<17>(z), hn::Set(du, 0x71d67fffeda60000ULL)));
  z = hn::Xor(z, hn::And(hn::ShiftLeft<37>(z), hn::Set(du, 0xfff7eee000000000ULL)));
  z = hn::Xor(z, hn::ShiftRight<43>(z));
  const auto top = hn::BitCast(di, hn::ShiftRight<11>(z));  // below 2^53: exact
  return hn::Mul(hn::ConvertTo(dd, top), hn::Set(dd, 0x1.0p-53));
}

}  // namespace skein::lanes::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // SKEIN_RANDOM_LANES_INL_H_
