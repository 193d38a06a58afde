#include "skein/formation/formation_costs.hpp"

#include <algorithm>
#include <cmath>

#include "skein/formation/fixed_wing.hpp"
#include "skein/formation/formation_geometry.hpp"

namespace skein::formation {

const NeighbourPrediction* SlotTerm::leader(const CostContext& context) const {
  for (const auto& neighbour : context.neighbours) {
    if (neighbour.agent_id == leader_id_) return &neighbour;
  }
  return nullptr;
}

Eigen::Vector3d SlotTerm::slot(const NeighbourPrediction& leader, Eigen::Index q) const {
  return slot_position(leader.positions_m.col(q), leader.states(FixedWing::heading, q), offset_m_);
}

double TerminalSlotTerm::value(const CostContext& context) const {
  const NeighbourPrediction* lead = leader(context);
  if (lead == nullptr) return 0.0;
  const Eigen::Index last = context.states.cols() - 1;
  return (context.states.col(last).head<3>() - slot(*lead, last)).squaredNorm();
}

double SlotTrackingTerm::value(const CostContext& context) const {
  const NeighbourPrediction* lead = leader(context);
  if (lead == nullptr) return 0.0;
  double sum = 0.0;
  for (Eigen::Index q = 0; q + 1 < context.states.cols(); ++q) {
    sum += (context.states.col(q).head<3>() - slot(*lead, q)).squaredNorm();
  }
  return sum;
}

double EffortTerm::value(const CostContext& context) const {
  return context.controls.squaredNorm();
}

double HeadingTerm::value(const CostContext& context) const {
  double sum = 0.0;
  for (Eigen::Index q = 0; q + 1 < context.states.cols(); ++q) {
    const auto s = context.states.col(q);
    const double bearing =
        std::atan2(destination_m_.y() - s[FixedWing::y], destination_m_.x() - s[FixedWing::x]);
    const double error = wrap_angle(s[FixedWing::heading] - bearing);
    sum += error * error;
  }
  return sum;
}

double SpeedTerm::value(const CostContext& context) const {
  double sum = 0.0;
  for (Eigen::Index q = 0; q + 1 < context.states.cols(); ++q) {
    const double error = context.states(FixedWing::speed, q) - expected_speed_mps_;
    sum += error * error;
  }
  return sum;
}

double CollisionTerm::intrusion_m(double distance_m) const {
  const double reach = 2.0 * collision_radius_m_;
  return distance_m < reach ? reach - distance_m : 0.0;
}

double CollisionTerm::value(const CostContext& context) const {
  // m = 0 is the current state (constant in the plan; kept for eq. 3-8's value), then
  // m = 1 .. N-2 as the paper writes it.
  const Eigen::Index last = std::max<Eigen::Index>(0, context.horizon.steps - 2);
  double sum = 0.0;
  for (const auto& other : context.neighbours) {
    for (Eigen::Index m = 0; m <= last; ++m) {
      sum += intrusion_m((context.states.col(m).head<3>() - other.positions_m.col(m)).norm());
    }
  }
  return sum;
}

}  // namespace skein::formation
