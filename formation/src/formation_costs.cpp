#include "skein/formation/formation_costs.hpp"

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

}  // namespace skein::formation
