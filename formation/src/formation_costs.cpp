#include "skein/formation/formation_costs.hpp"

#include "formation_lanes.hpp"
#include "skein/formation/formation_geometry.hpp"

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
  prepared->slots_m.resize(3, lead->positions_m.cols());
  for (Eigen::Index q = 0; q < lead->positions_m.cols(); ++q) {
    prepared->slots_m.col(q) = slot(nullptr, *lead, q);
  }
  return prepared;
}

Eigen::Vector3d SlotTerm::slot(const PreparedTerm* prepared, const NeighbourPrediction& leader,
                               Eigen::Index q) const {
  // Only this term's prepare() makes the work its contexts carry.
  if (prepared != nullptr) return static_cast<const PreparedSlots*>(prepared)->slots_m.col(q);
  return slot_position(leader.positions_m.col(q), leader.states(FixedWing::heading, q), offset_m_);
}

const Eigen::Matrix3Xd& SlotTerm::slots(const PreparedTerm* prepared,
                                        const NeighbourPrediction& leader,
                                        Eigen::Matrix3Xd& scratch) const {
  if (prepared != nullptr) return static_cast<const PreparedSlots*>(prepared)->slots_m;
  scratch.resize(3, leader.positions_m.cols());
  for (Eigen::Index q = 0; q < scratch.cols(); ++q) scratch.col(q) = slot(nullptr, leader, q);
  return scratch;
}

bool TerminalSlotTerm::value_lanes(const LaneCostContext& c, double* values) const {
  const NeighbourPrediction* lead = leader(c.neighbours);
  if (lead == nullptr) {
    std::fill_n(values, c.block.lanes, 0.0);
    return true;
  }
  Eigen::Matrix3Xd scratch;
  const int last = c.block.steps;
  return lane_kernels::slot_distances(c.block, slots(c.prepared, *lead, scratch).data(), last,
                                      last + 1, values);
}

bool SlotTrackingTerm::value_lanes(const LaneCostContext& c, double* values) const {
  const NeighbourPrediction* lead = leader(c.neighbours);
  if (lead == nullptr) {
    std::fill_n(values, c.block.lanes, 0.0);
    return true;
  }
  Eigen::Matrix3Xd scratch;
  return lane_kernels::slot_distances(c.block, slots(c.prepared, *lead, scratch).data(), 0,
                                      c.block.steps, values);
}

bool HeadingTerm::value_lanes(const LaneCostContext& c, double* values) const {
  return lane_kernels::heading_errors(c.block, destination_m_.x(), destination_m_.y(), values);
}

bool CollisionTerm::value_lanes(const LaneCostContext& c, double* values) const {
  const int last = std::max(0, c.horizon.steps - 2);
  return lane_kernels::intrusions(c.block, c.neighbours, last, 2.0 * collision_radius_m_, values);
}

}  // namespace skein::formation
