#include "skein/formation/formation_costs.hpp"

#include "skein/formation/formation_geometry.hpp"

namespace skein::formation {

const NeighbourPrediction* SlotTerm::leader(std::span<const NeighbourPrediction> neighbours) const {
  for (const auto& neighbour : neighbours) {
    if (neighbour.agent_id == leader_id_) return &neighbour;
  }
  return nullptr;
}

Eigen::Vector3d SlotTerm::slot(const NeighbourPrediction& leader, Eigen::Index q) const {
  return slot_position(leader.positions_m.col(q), leader.states(FixedWing::heading, q), offset_m_);
}

}  // namespace skein::formation
