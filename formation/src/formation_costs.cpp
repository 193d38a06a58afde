#include "skein/formation/formation_costs.hpp"

#include "formation_lanes.hpp"
#include "skein/formation/formation_geometry.hpp"
#include "skein/framework/mpc/terms/separation_term.hpp"

namespace skein::formation {

const NeighbourPrediction* SlotTerm::leader(std::span<const NeighbourPrediction> neighbours) const {
  for (const auto& neighbour : neighbours) {
    if (neighbour.agent_id == leader_id_) return &neighbour;
  }
  return nullptr;
}

namespace {

struct PreparedSlots final : PreparedTerm {
  Eigen::Matrix3Xd slots_m;  // column q: the slot at k+q
};

}  // namespace

std::shared_ptr<const PreparedTerm> SlotTerm::prepare(const ProblemSetting& setting) const {
  const NeighbourPrediction* lead = leader(setting.neighbours);
  if (lead == nullptr) return nullptr;
  auto prepared = std::make_shared<PreparedSlots>();
  slots_along(*lead, prepared->slots_m);
  return prepared;
}

void SlotTerm::slots_along(const NeighbourPrediction& leader, Eigen::Matrix3Xd& slots_m) const {
  slots_m.resize(3, leader.positions_m.cols());
  for (Eigen::Index q = 0; q < slots_m.cols(); ++q) slots_m.col(q) = slot(nullptr, leader, q);
}

Eigen::Vector3d SlotTerm::slot(const PreparedTerm* prepared, const NeighbourPrediction& leader,
                               Eigen::Index q) const {
  // Only this term's prepare() makes the work its contexts carry.
  if (prepared != nullptr) return static_cast<const PreparedSlots*>(prepared)->slots_m.col(q);
  return slot_position(leader.positions_m.col(q), leader.states(FixedWing::heading, q), offset_m_);
}

bool SlotTerm::slot_distances_lanes(const LaneCostContext& c, int first, int end,
                                    double* values) const {
  const NeighbourPrediction* lead = leader(c.neighbours);
  if (lead == nullptr) {
    std::fill_n(values, c.block.lanes, 0.0);
    return true;
  }
  // Only this term's prepare() makes the work its contexts carry.
  if (c.prepared != nullptr) {
    return lane_kernels::slot_distances(
        c.block, static_cast<const PreparedSlots*>(c.prepared)->slots_m.data(), first, end, values);
  }
  Eigen::Matrix3Xd slots_m;
  slots_along(*lead, slots_m);
  return lane_kernels::slot_distances(c.block, slots_m.data(), first, end, values);
}

bool TerminalSlotTerm::value_lanes(const LaneCostContext& c, double* values) const {
  return slot_distances_lanes(c, c.block.steps, c.block.steps + 1, values);
}

bool SlotTrackingTerm::value_lanes(const LaneCostContext& c, double* values) const {
  return slot_distances_lanes(c, 0, c.block.steps, values);
}

bool HeadingTerm::value_lanes(const LaneCostContext& c, double* values) const {
  return lane_kernels::heading_errors(c.block, destination_m_.x(), destination_m_.y(), values);
}

// The core SeparationTerm's lane kernel is this term's sum exactly (linear, sampled, m = 0
// .. last): it gives compute()'s bits.
bool CollisionTerm::value_lanes(const LaneCostContext& c, double* values) const {
  static const PositionSelector position{FixedWing::x, FixedWing::y, FixedWing::h};
  const int last = std::max(0, c.horizon.steps - 2);
  return separation_penalty_lanes(c.block, position, c.neighbours, 0, last + 1,
                                  SeparationSampling::samples, 2.0 * collision_radius_m_,
                                  SeparationPenalty::linear, values);
}

}  // namespace skein::formation
