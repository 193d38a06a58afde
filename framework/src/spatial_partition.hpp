#pragma once
// Spatial partition: which process owns which agent in a run shared by several
// (transport.hpp). Neighbours should mostly share a process, so that most predictions
// an agent needs are already there: the agents' start positions are split by recursive
// coordinate bisection, each cut across the widest extent of the agents it splits, into
// parts whose sizes differ by at most one agent.
#include <vector>

#include <Eigen/Core>

namespace skein {

// The owner (0..parts-1) of each agent, by agent index; parts >= 1. Ties in a
// coordinate are broken by agent index, so the result depends on the positions alone.
std::vector<int> spatial_partition(const std::vector<Eigen::Vector3d>& positions_m, int parts);

}  // namespace skein
