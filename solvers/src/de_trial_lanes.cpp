// build_de_trial in SIMD lanes, compiled once per Highway target (foreach_target.h): the
// same operations in the same order (a subtraction, a product and a sum, never fused;
// the coins' exact integer steps; comparisons and selects), so every lane gets
// build_de_trial's bits.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "de_trial_lanes.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include <algorithm>
#include <cstdint>

#include "hwy/highway.h"
#include "skein/framework/lanes/lane_ops-inl.hpp"
#include "skein/framework/lanes/random_lanes-inl.hpp"
#include "skein/solvers/de_trial.hpp"

HWY_BEFORE_NAMESPACE();
namespace skein::solvers::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace lanes = skein::lanes::HWY_NAMESPACE;
using lanes::LaneMask;
using lanes::Lanes;
using lanes::LaneTag;

// repaired_without_draws on the lanes outside [lo, hi] (or NaN); the others keep v.
template <BoundsPolicy policy>
HWY_INLINE Lanes within_box(Lanes v, Lanes parent, Lanes lo, Lanes hi) {
  const LaneMask inside = hn::And(hn::Ge(v, lo), hn::Le(v, hi));
  const LaneMask below = hn::Lt(v, lo);
  Lanes fixed = v;
  if constexpr (policy == BoundsPolicy::clip) {
    fixed = lanes::select(below, lo, lanes::select(hn::Lt(hi, v), hi, v));  // std::clamp
  } else if constexpr (policy == BoundsPolicy::reflect) {
    const Lanes mirrored = lanes::select(below, lo + (lo - v), hi - (v - hi));
    fixed =
        lanes::select(hn::Lt(mirrored, lo), lo, lanes::select(hn::Lt(hi, mirrored), hi, mirrored));
  } else if constexpr (policy == BoundsPolicy::midpoint) {
    const Lanes half = lanes::all(0.5);
    fixed = lanes::select(below, half * (lo + parent), half * (hi + parent));
  }
  return lanes::select(inside, v, fixed);
}

// Components [d, d + count) of the trial, count at most a vector: the other lanes are
// neither read nor written (masked).
using IndexTag = hn::RebindToSigned<LaneTag>;
using Indices = hn::Vec<IndexTag>;

// Components [d, d + count) of the trial, count at most a vector: the other lanes are
// neither read nor written (masked). Returns how many it left outside the box, and
// marks them in p.outside: none with a repair policy; with `resample`, whose draws are
// the caller's, every one.
// `lane_numbers` is 0, 1, 2, ... (Iota, made once: it goes through memory).
template <BoundsPolicy policy>
HWY_INLINE int build_block(const DeTrialParts& p, int d, int count, Indices lane_numbers) {
  const LaneTag tag;
  const lanes::WordTag du;
  const IndexTag di;
  const LaneMask m = hn::FirstN(tag, static_cast<std::size_t>(count));
  const auto load = [&](const double* a) { return hn::MaskedLoad(m, tag, a + d); };
  const Lanes target = load(p.target);
  const Lanes mutant = load(p.x1) + lanes::all(p.weight) * (load(p.x2) - load(p.x3));
  // Component c's coin is word c below the forced component and word c - 1 above it:
  // two loads of the words, one lane apart (lanes past the last word are masked off).
  const auto component = hn::Add(lane_numbers, hn::Set(di, d));
  const auto forced = hn::Set(di, p.forced);
  const auto same_word = hn::RebindMask(du, hn::Lt(component, hn::Set(di, p.dimension - 1)));
  const auto word_before = hn::RebindMask(
      du, hn::And(hn::Gt(component, hn::Zero(di)), hn::Lt(component, hn::Set(di, p.dimension))));
  const auto* at_d = reinterpret_cast<const std::uint64_t*>(
      reinterpret_cast<std::uintptr_t>(p.coin_words) +
      sizeof(std::uint64_t) * static_cast<std::uintptr_t>(d));
  const Lanes coin_here = lanes::uniform_of_words(hn::MaskedLoad(same_word, du, at_d));
  // Reads no word before the first: lane 0 of the block at d = 0 is masked off. The
  // address is made from an integer, since the pointer one before an array (or null,
  // at one component) may not be formed.
  const auto* before_d = reinterpret_cast<const std::uint64_t*>(
      reinterpret_cast<std::uintptr_t>(p.coin_words) +
      sizeof(std::uint64_t) * static_cast<std::uintptr_t>(d) - sizeof(std::uint64_t));
  const Lanes coin_after = lanes::uniform_of_words(hn::MaskedLoad(word_before, du, before_d));
  const Lanes coin =
      lanes::select(hn::RebindMask(tag, hn::Lt(component, forced)), coin_here, coin_after);
  const LaneMask from_mutant =
      hn::Or(hn::Lt(coin, lanes::all(p.rate)), hn::RebindMask(tag, hn::Eq(component, forced)));
  Lanes v = lanes::select(from_mutant, mutant, target);
  int outside = 0;
  if constexpr (policy == BoundsPolicy::resample) {
    const LaneMask inside = hn::And(hn::Ge(v, load(p.lower)), hn::Le(v, load(p.upper)));
    const LaneMask left = hn::AndNot(inside, m);
    outside = static_cast<int>(hn::CountTrue(tag, left));
    if (outside > 0) {
      // A block never straddles a word of bits: 64 is a multiple of every lane count.
      std::uint8_t bytes[8] = {};
      hn::StoreMaskBits(tag, left, bytes);
      std::uint64_t bits = 0;
      for (int b = 0; b < (count + 7) / 8; ++b) bits |= std::uint64_t{bytes[b]} << (8 * b);
      p.outside[d / 64] |= bits << (d % 64);
    }
  } else {
    v = within_box<policy>(v, target, load(p.lower), load(p.upper));
  }
  hn::BlendedStore(v, m, tag, p.trial + d);
  return outside;
}

template <BoundsPolicy policy>
int build_trial(const DeTrialParts& p) {
  const int n = lanes::count();
  const Indices lane_numbers = hn::Iota(IndexTag(), 0);
  int outside = 0;
  for (int d = 0; d < p.dimension; d += n) {
    outside += build_block<policy>(p, d, std::min(n, p.dimension - d), lane_numbers);
  }
  return outside;
}

int BuildDeTrial(const DeTrialParts& parts) {
  if (lanes::count() < 4) return kNoLanes;
  switch (parts.repair.value_or(BoundsPolicy::resample)) {
    case BoundsPolicy::clip:
      return build_trial<BoundsPolicy::clip>(parts);
    case BoundsPolicy::reflect:
      return build_trial<BoundsPolicy::reflect>(parts);
    case BoundsPolicy::midpoint:
      return build_trial<BoundsPolicy::midpoint>(parts);
    case BoundsPolicy::resample:  // draws: the caller's pass
      break;
  }
  return build_trial<BoundsPolicy::resample>(parts);
}

}  // namespace skein::solvers::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace skein::solvers {

HWY_EXPORT(BuildDeTrial);

int build_de_trial_lanes(const DeTrialParts& parts) {
  return HWY_DYNAMIC_DISPATCH(BuildDeTrial)(parts);
}

}  // namespace skein::solvers
#endif  // HWY_ONCE
