// Lane operations for one Highway dispatch target: the vector of candidates a model or
// term computes on, and the functions that give lane_math.hpp's bits in it.
//
// Per-target header (Highway's -inl convention): include it after "hwy/highway.h" in a
// source that foreach_target.h compiles once per target, and write the lane code inside
// HWY_BEFORE_NAMESPACE() / namespace ...::HWY_NAMESPACE { } / HWY_AFTER_NAMESPACE(). Its
// include guard toggles with HWY_TARGET_TOGGLE, so each target gets its own copy.
// examples/plugin-unicycle/unicycle_lanes.cpp shows the whole pattern.
//
// Only + - * / Sqrt, comparisons and IfThenElse on Vec, and the functions below: each
// rounds alike on every target (lane_math.hpp). Never MulAdd: the scalar double path
// has no fused multiply-add, and a fused one rounds differently.

// Declarations of SLEEF's vector functions, once: sleef.h declares the AVX2 and AVX-512
// ones only in code compiled for those instruction sets as a whole, and Highway compiles
// per function. The layouts are SLEEF's (two vectors, x then y).
#ifndef SKEIN_LANE_OPS_SLEEF_DECLARED
#define SKEIN_LANE_OPS_SLEEF_DECLARED
#include <immintrin.h>

#include "skein/framework/lanes/lane_math.hpp"

// Each declared for the instruction set it is built for, so that a compiler that checks
// the vector calling convention at both ends of a call (clang) accepts the calls.
extern "C" {
struct SkeinSleefPair4 {
  __m256d x, y;
};
struct SkeinSleefPair8 {
  __m512d x, y;
};
#define SKEIN_SLEEF_AVX2 __attribute__((target("avx2,fma")))
#define SKEIN_SLEEF_AVX512 __attribute__((target("avx512f")))
SKEIN_SLEEF_AVX2 __m256d Sleef_finz_sind4_u35avx2(__m256d x);
SKEIN_SLEEF_AVX2 __m256d Sleef_finz_cosd4_u35avx2(__m256d x);
SKEIN_SLEEF_AVX2 SkeinSleefPair4 Sleef_finz_sincosd4_u35avx2(__m256d x);
SKEIN_SLEEF_AVX2 __m256d Sleef_finz_atan2d4_u35avx2(__m256d y, __m256d x);
SKEIN_SLEEF_AVX512 __m512d Sleef_finz_sind8_u35avx512f(__m512d x);
SKEIN_SLEEF_AVX512 __m512d Sleef_finz_cosd8_u35avx512f(__m512d x);
SKEIN_SLEEF_AVX512 SkeinSleefPair8 Sleef_finz_sincosd8_u35avx512f(__m512d x);
SKEIN_SLEEF_AVX512 __m512d Sleef_finz_atan2d8_u35avx512f(__m512d y, __m512d x);
#undef SKEIN_SLEEF_AVX2
#undef SKEIN_SLEEF_AVX512
}
#endif

#if defined(SKEIN_LANE_OPS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SKEIN_LANE_OPS_INL_H_
#undef SKEIN_LANE_OPS_INL_H_
#else
#define SKEIN_LANE_OPS_INL_H_
#endif

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace skein::lanes::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using LaneTag = hn::ScalableTag<double>;
using Lanes = hn::Vec<LaneTag>;
using LaneMask = hn::Mask<LaneTag>;

// The lane count this target runs: LaneBlock::lanes must equal it.
HWY_INLINE int count() { return static_cast<int>(hn::Lanes(LaneTag())); }

HWY_INLINE Lanes load(const double* p) { return hn::LoadU(LaneTag(), p); }
HWY_INLINE void store(Lanes v, double* p) { hn::StoreU(v, LaneTag(), p); }
HWY_INLINE Lanes all(double x) { return hn::Set(LaneTag(), x); }
HWY_INLINE Lanes select(LaneMask m, Lanes yes, Lanes no) { return hn::IfThenElse(m, yes, no); }
HWY_INLINE Lanes sqrt(Lanes x) { return hn::Sqrt(x); }

// std::clamp(x, lower, upper) exactly: lower if x < lower, else upper if upper < x, else x.
HWY_INLINE Lanes clamp(Lanes x, double lower, double upper) {
  const Lanes lo = all(lower);
  const Lanes hi = all(upper);
  return select(hn::Lt(x, lo), lo, select(hn::Lt(hi, x), hi, x));
}

// A scalar function of one argument in every lane: the fallback for what a target has
// no vector version of, and for lanes outside a vector version's exact range.
template <class Function>
HWY_INLINE Lanes each_lane(Lanes x, Function function) {
  HWY_ALIGN double buffer[hn::MaxLanes(LaneTag())];
  store(x, buffer);
  for (int l = 0; l < count(); ++l) buffer[l] = function(buffer[l]);
  return load(buffer);
}

HWY_INLINE Lanes sin(Lanes x) {
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
  x.raw = Sleef_finz_sind8_u35avx512f(x.raw);
  return x;
#elif HWY_TARGET == HWY_AVX2
  x.raw = Sleef_finz_sind4_u35avx2(x.raw);
  return x;
#else
  return each_lane(x, [](double a) { return skein::lanes::sin(a); });
#endif
}

HWY_INLINE Lanes cos(Lanes x) {
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
  x.raw = Sleef_finz_cosd8_u35avx512f(x.raw);
  return x;
#elif HWY_TARGET == HWY_AVX2
  x.raw = Sleef_finz_cosd4_u35avx2(x.raw);
  return x;
#else
  return each_lane(x, [](double a) { return skein::lanes::cos(a); });
#endif
}

// sin_cos(x) is one function: its bits are not always sin(x)'s and cos(x)'s.
HWY_INLINE void sin_cos(Lanes x, Lanes& sine, Lanes& cosine) {
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
  const SkeinSleefPair8 pair = Sleef_finz_sincosd8_u35avx512f(x.raw);
  sine.raw = pair.x;
  cosine.raw = pair.y;
#elif HWY_TARGET == HWY_AVX2
  const SkeinSleefPair4 pair = Sleef_finz_sincosd4_u35avx2(x.raw);
  sine.raw = pair.x;
  cosine.raw = pair.y;
#else
  HWY_ALIGN double sines[hn::MaxLanes(LaneTag())];
  HWY_ALIGN double cosines[hn::MaxLanes(LaneTag())];
  store(x, sines);
  for (int l = 0; l < count(); ++l) skein::lanes::sin_cos(sines[l], sines[l], cosines[l]);
  sine = load(sines);
  cosine = load(cosines);
#endif
}

HWY_INLINE Lanes atan2(Lanes y, Lanes x) {
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
  Lanes out;
  out.raw = Sleef_finz_atan2d8_u35avx512f(y.raw, x.raw);
  return out;
#elif HWY_TARGET == HWY_AVX2
  Lanes out;
  out.raw = Sleef_finz_atan2d4_u35avx2(y.raw, x.raw);
  return out;
#else
  HWY_ALIGN double ys[hn::MaxLanes(LaneTag())];
  HWY_ALIGN double xs[hn::MaxLanes(LaneTag())];
  store(y, ys);
  store(x, xs);
  for (int l = 0; l < count(); ++l) ys[l] = skein::lanes::atan2(ys[l], xs[l]);
  return load(ys);
#endif
}

}  // namespace skein::lanes::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // SKEIN_LANE_OPS_INL_H_
