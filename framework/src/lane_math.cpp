// The scalar lane math (SLEEF, chosen once by whether the machine fuses multiply-adds)
// and the dispatch target's lane count, compiled once per Highway target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "lane_math.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "hwy/highway.h"
#include "skein/framework/lanes/lane_ops-inl.hpp"

HWY_BEFORE_NAMESPACE();
namespace skein::lanes::HWY_NAMESPACE {
int CountOfThisTarget() { return count(); }
const char* NameOfThisTarget() { return hwy::TargetName(HWY_TARGET); }
}  // namespace skein::lanes::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <sleef.h>

#include "skein/framework/lanes/lane_math.hpp"

// sleef.h declares the FMA scalar family only where the compiler itself fuses.
extern "C" {
double Sleef_finz_sind1_u35purecfma(double);
double Sleef_finz_cosd1_u35purecfma(double);
Sleef_double_2 Sleef_finz_sincosd1_u35purecfma(double);
double Sleef_finz_atan2d1_u35purecfma(double, double);
}

namespace skein::lanes {
namespace {

// The vector targets (AVX2, AVX-512) fuse multiply-adds, and SLEEF's fused scalar family
// gives their bits. A machine without FMA runs only the fallback target, whose lanes
// call these same scalar functions: there the non-fused family, consistent with itself.
struct ScalarFamily {
  double (*sin)(double);
  double (*cos)(double);
  Sleef_double_2 (*sin_cos)(double);
  double (*atan2)(double, double);
};

ScalarFamily choose_family() {
  if (__builtin_cpu_supports("fma")) {
    return {Sleef_finz_sind1_u35purecfma, Sleef_finz_cosd1_u35purecfma,
            Sleef_finz_sincosd1_u35purecfma, Sleef_finz_atan2d1_u35purecfma};
  }
  ScalarFamily plain;
  plain.sin = [](double x) { return Sleef_cinz_sind1_u35purec(x); };
  plain.cos = [](double x) { return Sleef_cinz_cosd1_u35purec(x); };
  plain.sin_cos = [](double x) { return Sleef_cinz_sincosd1_u35purec(x); };
  plain.atan2 = [](double y, double x) { return Sleef_cinz_atan2d1_u35purec(y, x); };
  return plain;
}

const ScalarFamily& family() {
  static const ScalarFamily chosen = choose_family();
  return chosen;
}

}  // namespace

double sin(double x) { return family().sin(x); }
double cos(double x) { return family().cos(x); }
void sin_cos(double x, double& sine, double& cosine) {
  const Sleef_double_2 pair = family().sin_cos(x);
  sine = pair.x;
  cosine = pair.y;
}
double atan2(double y, double x) { return family().atan2(y, x); }

HWY_EXPORT(CountOfThisTarget);

int lane_count() { return HWY_DYNAMIC_DISPATCH(CountOfThisTarget)(); }

HWY_EXPORT(NameOfThisTarget);

std::string lane_target() { return HWY_DYNAMIC_DISPATCH(NameOfThisTarget)(); }

}  // namespace skein::lanes
#endif  // HWY_ONCE
