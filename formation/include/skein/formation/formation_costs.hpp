#pragma once
// The cost of eq. 3-10 as named terms. For vehicle i at step k, with q over the horizon,
// p the position (x, y, h), and the leader's step-(k-1) prediction giving the slots
// slot_i(k+q) = p_1(k+q|k-1) + R(chi_1(k+q|k-1)) L_i:
//
//   formation.terminal       ||p_i(k+N|k) - slot_i(k+N)||^2                    (weight 1)
//   formation.slot_tracking  sum_{q=0}^{N-1} ||p_i(k+q|k) - slot_i(k+q)||^2     (alpha)
//   formation.effort         sum_{q=0}^{N-1} ||u_i(k+q|k)||^2                   (beta)
//   formation.heading        sum_{q=0}^{N-1} wrap(chi_i(k+q|k) - bearing to the
//                            destination from p_i(k+q|k))^2                     (r)
//   formation.speed          sum_{q=0}^{N-1} (V_i(k+q|k) - V_0)^2               (h)
//   formation.collision      sum_{j != i} [len(p_i(k), p_j(k|k-1))
//                            + sum_{m=1}^{N-2} len(p_i(k+m|k), p_j(k+m|k-1))]   (eta)
//                            len(d) = 2D - d if d < 2D, else 0                  (eq. 3-9)
//   formation.altitude_hold  sum_{q=1}^{N} (h_1(k+q|k) - h_ref)^2, leader only    (w_h)
//
// The leader carries no slot terms. formation.altitude_hold is not in eq. 3-10, which
// leaves altitude free: with nothing to hold it the leader drifts, its wings follow their
// slots down with it, and table7-40 (pre-dmpc-de) sank from 60 m to -16 m in 80 s. It is
// on by default (problem.leader_holds_altitude) and off in the scenarios that reproduce
// the paper's figures (docs/formation.md). Readings (SPEC, docs/formation.md): the terminal
// slot is built on the leader's prediction at k+N (its step-(k-1) prediction extended by
// one held step), not on its state at k; the effort term sums the controls in their SI
// units (m/s^2, rad/s) unscaled; a wing that does not hear the leader has slot terms 0.
// Effort and speed are the core's reusable terms (framework/*_term.hpp) under the
// formation's names. The collision term equals the core SeparationTerm (linear, sampled,
// activation 2D, q = 0 .. N-2) for N >= 2 but stays hand-written: on paper-sim2 (de) the
// core term cost about 8 % more CPU.
#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "skein/formation/fixed_wing.hpp"
#include "skein/framework/mpc/differentiable_term.hpp"
#include "skein/framework/mpc/terms/effort_term.hpp"
#include "skein/framework/mpc/terms/tracking_term.hpp"

namespace skein::formation {

// The slot terms share how a slot is found from the leader's prediction.
class SlotTerm : public CostTerm {
 public:
  SlotTerm(int leader_id, Eigen::Vector3d offset_m) : leader_id_(leader_id), offset_m_(offset_m) {}

  // Slots are built on the leader's prediction, wherever the leader is.
  NeighbourInterest neighbour_interest() const override {
    return NeighbourInterest::only({leader_id_});
  }
  // The slot at every column of the leader's prediction, once per local problem: the
  // leader's heading's sine and cosine and the rotation are the same for every plan.
  std::shared_ptr<const PreparedTerm> prepare(const ProblemSetting& setting) const override;

 protected:
  // The leader's prediction as this vehicle heard it, or null if it did not.
  const NeighbourPrediction* leader(std::span<const NeighbourPrediction> neighbours) const;
  // The slot at k+q: as prepare() worked it out, or from the leader's prediction where
  // nothing was prepared (the same arithmetic, so the same bits).
  Eigen::Vector3d slot(const PreparedTerm* prepared, const NeighbourPrediction& leader,
                       Eigen::Index q) const;
  // value_lanes of a slot term: sum over q in [first, end) of the squared distance to the
  // slot at k+q in every lane (0 where the leader was not heard).
  bool slot_distances_lanes(const LaneCostContext& c, int first, int end, double* values) const;

 private:
  // Every slot along the leader's prediction into `slots_m`, column q at k+q: what
  // prepare() keeps, and what the lanes work from where nothing was prepared.
  void slots_along(const NeighbourPrediction& leader, Eigen::Matrix3Xd& slots_m) const;

  int leader_id_;
  Eigen::Vector3d offset_m_;
};

class TerminalSlotTerm final : public DifferentiableTerm<TerminalSlotTerm, SlotTerm> {
 public:
  using DifferentiableTerm::DifferentiableTerm;
  std::string name() const override { return "formation.terminal"; }
  std::string description() const override {
    return "squared distance to the slot at k+N (eq. 3-10, first term)";
  }
  // compute() in SIMD lanes (formation_lanes.cpp): the same bits in every lane.
  bool value_lanes(const LaneCostContext& c, double* values) const override;
  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    const NeighbourPrediction* lead = leader(c.neighbours);
    if (lead == nullptr) return constant_like(c.controls(0, 0), 0.0);
    const Eigen::Index last = c.states.cols() - 1;
    return squared_distance(c.states.col(last).template head<3>(), slot(c.prepared, *lead, last));
  }
};

class SlotTrackingTerm final : public DifferentiableTerm<SlotTrackingTerm, SlotTerm> {
 public:
  using DifferentiableTerm::DifferentiableTerm;
  std::string name() const override { return "formation.slot_tracking"; }
  std::string description() const override {
    return "squared distance to the slot on the leader's k-1 prediction, q = 0..N-1 (alpha)";
  }
  // compute() in SIMD lanes (formation_lanes.cpp): the same bits in every lane.
  bool value_lanes(const LaneCostContext& c, double* values) const override;
  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    typename Context::Scalar sum = constant_like(c.controls(0, 0), 0.0);
    const NeighbourPrediction* lead = leader(c.neighbours);
    if (lead == nullptr) return sum;
    for (Eigen::Index q = 0; q + 1 < c.states.cols(); ++q) {
      sum += squared_distance(c.states.col(q).template head<3>(), slot(c.prepared, *lead, q));
    }
    return sum;
  }
};

class EffortTerm final : public skein::EffortTerm {
 public:
  EffortTerm() : skein::EffortTerm("formation.effort") {}
  std::string description() const override {
    return "sum of squared controls (m/s^2, rad/s, rad/s), q = 0..N-1 (beta)";
  }
};

class HeadingTerm final : public DifferentiableTerm<HeadingTerm> {
 public:
  explicit HeadingTerm(Eigen::Vector2d destination_m) : destination_m_(destination_m) {}
  std::string name() const override { return "formation.heading"; }
  std::string description() const override {
    return "squared heading error to the destination bearing, rad, q = 0..N-1 (r)";
  }
  NeighbourInterest neighbour_interest() const override { return NeighbourInterest::nobody(); }
  // compute() in SIMD lanes (formation_lanes.cpp): the same bits in every lane.
  bool value_lanes(const LaneCostContext& c, double* values) const override;
  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    using T = typename Context::Scalar;
    T sum = constant_like(c.controls(0, 0), 0.0);
    for (Eigen::Index q = 0; q + 1 < c.states.cols(); ++q) {
      const T east = destination_m_.x() - c.states(FixedWing::x, q);
      const T north = destination_m_.y() - c.states(FixedWing::y, q);
      const T bearing = lanes::atan2(north, east);
      const T raw = c.states(FixedWing::heading, q) - bearing;
      const T error = wrap_angle(raw);
      sum += error * error;
    }
    return sum;
  }

 private:
  Eigen::Vector2d destination_m_;
};

// (V - V_0)^2 is the tracking of a fixed one-component reference, the speed.
class SpeedTerm final : public skein::TrackingTerm {
 public:
  explicit SpeedTerm(double expected_speed_mps)
      : skein::TrackingTerm("formation.speed", {FixedWing::speed},
                            Reference::fixed(Eigen::VectorXd::Constant(1, expected_speed_mps)),
                            StepRange{.first = 0, .end_offset = 1}) {}
  std::string description() const override {
    return "squared deviation from the expected speed V_0, q = 0..N-1 (h)";
  }
};

// (h - h_ref)^2 over the plan: the tracking of a fixed one-component reference, the
// altitude. q = 1 .. N charges every altitude the plan moves (h(k) is given).
class AltitudeHoldTerm final : public skein::TrackingTerm {
 public:
  explicit AltitudeHoldTerm(double altitude_m)
      : skein::TrackingTerm("formation.altitude_hold", {FixedWing::h},
                            Reference::fixed(Eigen::VectorXd::Constant(1, altitude_m)),
                            StepRange{.first = 1, .end_offset = 0}),
        altitude_m_(altitude_m) {}
  std::string description() const override {
    return "leader: squared deviation from the held altitude h_ref, m, q = 1..N (not in "
           "eq. 3-10)";
  }
  double altitude_m() const { return altitude_m_; }

 private:
  double altitude_m_;  // h_ref
};

class CollisionTerm final : public DifferentiableTerm<CollisionTerm> {
 public:
  explicit CollisionTerm(double collision_radius_m) : collision_radius_m_(collision_radius_m) {}
  std::string name() const override { return "formation.collision"; }
  std::string description() const override {
    return "sum of 2D - d inside 2D of the others' k-1 predictions (eq. 3-8, 3-9; eta)";
  }
  // len(d) is exactly 0 from 2D on, in all three axes.
  NeighbourInterest neighbour_interest() const override {
    return NeighbourInterest::within(2.0 * collision_radius_m_);
  }
  // compute() in SIMD lanes (formation_lanes.cpp): the same bits in every lane.
  bool value_lanes(const LaneCostContext& c, double* values) const override;
  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    // m = 0 is the current state (constant in the plan; kept for eq. 3-8's value), then
    // m = 1 .. N-2 as the paper writes it.
    const Eigen::Index last = std::max<Eigen::Index>(0, c.horizon.steps - 2);
    typename Context::Scalar sum = constant_like(c.controls(0, 0), 0.0);
    for (const auto& other : c.neighbours) {
      for (Eigen::Index m = 0; m <= last; ++m) {
        sum += intrusion_m(distance(c.states.col(m).template head<3>(), other.positions_m.col(m)));
      }
    }
    return sum;
  }

  // len(d) of eq. 3-9 without eta: 2D - d inside 2D, else 0.
  template <class T>
  T intrusion_m(const T& distance_m) const {
    const double reach = 2.0 * collision_radius_m_;
    if (value_of(distance_m) < reach) return T(reach - distance_m);
    return constant_like(distance_m, 0.0);
  }

 private:
  double collision_radius_m_;  // D
};

}  // namespace skein::formation
