#pragma once
// Slots on a regular polygon, one per agent: a problem whose agents hold a polygon (the
// rendezvous plugin's polygon goal, a plugin's formation) gives each agent a vertex,
//
//   vertex k = centre + radius (cos a_k, sin a_k),   a_k = rotation + 2 pi k / count,
//
// and lets an agent name its vertex or take its own index by default.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace skein {

// Vertex `slot` of a regular polygon of `count` vertices, relative to its centre.
Eigen::Vector2d polygon_vertex_offset_m(double radius_m, double rotation_rad, std::size_t slot,
                                        std::size_t count);

// Why an agent cannot have its slot: the message (e.g. "slot 2 is taken by another
// agent"), and whether the agent named the slot itself (else it took its index), so
// that the error points at the key the scenario got wrong.
struct SlotRefusal {
  std::string message;
  bool slot_named = false;
};

// Hands out the vertices of a polygon of `count`, one agent at a time in agent order:
// each takes the slot it names or, without one, its index. A slot outside [0, count) or
// already taken is refused through `refuse`, which must throw (a scenario reports the
// refusal at the agent's key).
class PolygonSlotAssignment {
 public:
  // `agent_noun` names the agents in a refusal ("agent", "robot").
  PolygonSlotAssignment(std::size_t count, std::string agent_noun);

  // The slot of agent `agent_index`; `named_slot` is non-negative (the scenario keys
  // check that).
  std::size_t claim(std::size_t agent_index, std::optional<long long> named_slot,
                    const std::function<void(const SlotRefusal&)>& refuse);

 private:
  std::vector<bool> taken_;
  std::string agent_noun_;
};

}  // namespace skein
