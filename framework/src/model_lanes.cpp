// The core's models in SIMD lanes, compiled once per Highway target (foreach_target.h):
// the planar double integrator's advance() with the same operations in the same order,
// so every lane gets the scalar bits (lane_ops-inl.hpp).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "model_lanes.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "hwy/highway.h"
#include "skein/framework/lanes/lane_ops-inl.hpp"
#include "skein/framework/mpc/models/planar_double_integrator.hpp"

HWY_BEFORE_NAMESPACE();
namespace skein::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace lanes = skein::lanes::HWY_NAMESPACE;
using lanes::Lanes;

// p' = p + v dt + 0.5 a dt^2, v' = v + a dt, then v' scaled back to the speed cap.
bool RollOutPlanarDoubleIntegrator(const double* start, double max_speed_mps, double dt_s,
                                   const LaneBlock& block) {
  if (block.lanes != lanes::count()) return false;
  for (int r = 0; r < 4; ++r) lanes::store(lanes::all(start[r]), block.state(r, 0));
  const Lanes dt = lanes::all(dt_s);
  const Lanes cap = lanes::all(max_speed_mps);
  for (int q = 0; q < block.steps; ++q) {
    Lanes velocity[2];
    for (int i = 0; i < 2; ++i) {
      const Lanes p = lanes::load(block.state(i, q));
      const Lanes v = lanes::load(block.state(2 + i, q));
      const Lanes a = lanes::load(block.control(i, q));
      lanes::store(p + v * dt + lanes::all(0.5) * a * dt * dt, block.state(i, q + 1));
      velocity[i] = v + a * dt;
    }
    const Lanes speed = lanes::sqrt(velocity[0] * velocity[0] + velocity[1] * velocity[1]);
    const auto over = hn::Gt(speed, cap);
    const Lanes scale = cap / speed;
    for (int i = 0; i < 2; ++i) {
      lanes::store(lanes::select(over, velocity[i] * scale, velocity[i]),
                   block.state(2 + i, q + 1));
    }
  }
  return true;
}

}  // namespace skein::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace skein {

HWY_EXPORT(RollOutPlanarDoubleIntegrator);

bool PlanarDoubleIntegrator::roll_out_lanes(const Eigen::Ref<const Eigen::VectorXd>& start,
                                            double dt_s, const LaneBlock& block) const {
  const Eigen::Vector4d plain = start;  // contiguous, whatever start's stride
  return HWY_DYNAMIC_DISPATCH(RollOutPlanarDoubleIntegrator)(plain.data(), max_speed_mps_, dt_s,
                                                             block);
}

}  // namespace skein
#endif  // HWY_ONCE
