#pragma once
// Lane math: the sine, cosine and arc tangent that give the same bits in a scalar
// evaluation and in every SIMD lane on every machine, and which lanes this machine runs.
//
// Batch evaluation (LaneBlock, lane_block.hpp) runs candidates side by side in SIMD lanes,
// dispatched at run time to the best of AVX-512 (8 lanes of double), AVX2 (4) and a
// portable fallback (Highway's baseline target). A result must not depend on which one
// ran, nor on whether a candidate went through a lane or through the scalar evaluate():
// so every operation a model or term does in lanes is one IEEE 754 operation that every
// target rounds alike (+ - * / sqrt, comparisons, selects; no fused multiply-add that
// the scalar code lacks, hence -ffp-contract=off), and the transcendental functions are
// SLEEF's "finz" family at 3.5 ulp, whose AVX-512, AVX2 and scalar versions are the same
// algorithm with the same fused operations and give bit-identical results. The scalar
// versions below are those, for the double path of a model or term that also has a lane
// version. (On a machine without FMA the scalar version emulates it: slower, the same bits.)
//
// libm's std::sin may differ from these in the last bit; a model that has no lane version
// is free to keep it.
#include <cmath>
#include <string>

namespace skein::lanes {

double sin(double x);
double cos(double x);
// sin and cos of one argument at once: SLEEF's sincos, which is not always bit for bit
// sin(x) and cos(x). A lane version that uses one uses the other.
void sin_cos(double x, double& sine, double& cosine);
double atan2(double y, double x);

namespace detail {
template <class T>
T plain_sin(const T& x) {
  using std::sin;
  return sin(x);
}
template <class T>
T plain_cos(const T& x) {
  using std::cos;
  return cos(x);
}
template <class T>
void plain_sin_cos(const T& x, T& sine, T& cosine) {
  using std::cos;
  using std::sin;
  sine = sin(x);
  cosine = cos(x);
}
template <class T>
T plain_atan2(const T& y, const T& x) {
  using std::atan2;
  return atan2(y, x);
}
}  // namespace detail

// The same on any other scalar a model or term is written for (Dual, Dual2): that type's
// own functions. A template on the scalar calls lanes::sin, lanes::cos, lanes::sin_cos
// and lanes::atan2 and gets the lane bits on double and derivatives on dual numbers.
template <class T>
T sin(const T& x) {
  return detail::plain_sin(x);
}
template <class T>
T cos(const T& x) {
  return detail::plain_cos(x);
}
template <class T>
void sin_cos(const T& x, T& sine, T& cosine) {
  detail::plain_sin_cos(x, sine, cosine);
}
template <class T>
T atan2(const T& y, const T& x) {
  return detail::plain_atan2(y, x);
}

// How many candidates one lane block holds on this machine (the dispatch target's
// doubles per vector): 8 on AVX-512, 4 on AVX2, fewer on the fallback, where
// MpcProblem keeps to the scalar path (the fallback's emulated vectors are slower).
int lane_count();
// The dispatch target's name ("AVX3", "AVX2", "EMU128", ...), for reports and benchmarks.
std::string lane_target();

}  // namespace skein::lanes
