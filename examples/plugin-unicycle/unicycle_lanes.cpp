// The unicycle and its heading term in SIMD lanes: each candidate of a block in its own
// lane, the code written once on skein::lanes::Lanes and compiled by Highway for every
// dispatch target (AVX-512, AVX2, a portable baseline), the best chosen at run time.
//
// The pattern: foreach_target.h re-includes this file once per target; the lane code
// sits between HWY_BEFORE_NAMESPACE() and HWY_AFTER_NAMESPACE() in the target's own
// namespace; HWY_EXPORT and HWY_DYNAMIC_DISPATCH (once, under HWY_ONCE) call the best.
// Each kernel does its scalar counterpart's operations in the same order, with the
// functions of skein/framework/lanes/lane_ops-inl.hpp, so each lane has the scalar bits.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "unicycle_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>
#include <skein/framework/lanes/lane_ops-inl.hpp>

#include "heading_term.hpp"
#include "unicycle.hpp"

HWY_BEFORE_NAMESPACE();
namespace unicycle::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace lanes = skein::lanes::HWY_NAMESPACE;
using lanes::Lanes;

// Unicycle::advance, block.steps times from `start` in every lane.
bool RollOut(const double* start, double dt_s, const skein::LaneBlock& block) {
  if (block.lanes != lanes::count()) return false;  // another width: the scalar path
  for (int r = 0; r < 3; ++r) lanes::store(lanes::all(start[r]), block.state(r, 0));
  for (int q = 0; q < block.steps; ++q) {
    const Lanes speed = lanes::load(block.control(Unicycle::speed, q));
    const Lanes turn_rate = lanes::load(block.control(Unicycle::turn_rate, q));
    const Lanes heading = lanes::load(block.state(Unicycle::heading, q));
    const Lanes half_turn = lanes::all(0.5 * dt_s) * turn_rate;
    // sinc: both branches, then a select where the scalar code branches.
    const Lanes series = lanes::all(1.0) - half_turn * half_turn / lanes::all(6.0);
    const Lanes quotient = lanes::sin(half_turn) / half_turn;
    const Lanes sinc =
        lanes::select(hn::Lt(hn::Abs(half_turn), lanes::all(1e-4)), series, quotient);
    const Lanes chord = lanes::all(dt_s) * speed * sinc;
    Lanes sine, cosine;
    lanes::sin_cos(heading + half_turn, sine, cosine);
    lanes::store(lanes::load(block.state(Unicycle::x, q)) + chord * cosine,
                 block.state(Unicycle::x, q + 1));
    lanes::store(lanes::load(block.state(Unicycle::y, q)) + chord * sine,
                 block.state(Unicycle::y, q + 1));
    lanes::store(heading + lanes::all(2.0) * half_turn, block.state(Unicycle::heading, q + 1));
  }
  return true;
}

// HeadingTerm::compute: sum over q = 1 .. N of 1 - cos(heading - direction).
bool Heading(const skein::LaneBlock& block, double direction_rad, double* values) {
  if (block.lanes != lanes::count()) return false;
  Lanes sum = lanes::all(0.0);
  for (int q = 1; q <= block.steps; ++q) {
    const Lanes misalignment =
        lanes::load(block.state(Unicycle::heading, q)) - lanes::all(direction_rad);
    sum = sum + (lanes::all(1.0) - lanes::cos(misalignment));
  }
  lanes::store(sum, values);
  return true;
}

}  // namespace unicycle::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace unicycle {

HWY_EXPORT(RollOut);
HWY_EXPORT(Heading);

bool Unicycle::roll_out_lanes(const Eigen::Ref<const Eigen::VectorXd>& start, double dt_s,
                              const skein::LaneBlock& block) const {
  const Eigen::Vector3d plain = start;  // contiguous, whatever start's stride
  return HWY_DYNAMIC_DISPATCH(RollOut)(plain.data(), dt_s, block);
}

bool HeadingTerm::value_lanes(const skein::LaneCostContext& c, double* values) const {
  return HWY_DYNAMIC_DISPATCH(Heading)(c.block, direction_rad_, values);
}

}  // namespace unicycle
#endif  // HWY_ONCE
