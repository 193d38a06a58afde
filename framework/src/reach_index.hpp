#pragma once
// ReachIndex: which agents may be within a network's reach of a receiver at this
// decision tick, from one uniform grid of everyone's positions (uniform_grid.hpp)
// rebuilt once a tick, instead of asking the network about every pair. Internal to the
// DMPC loop (dmpc_loop.cpp).
//
// near() gives a superset of the agents within reach_m (those in the 27 cells around
// the receiver); the network still decides each of them, so hearing is exactly what
// asking every pair gives.
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "skein/framework/loop/uniform_grid.hpp"

namespace skein {

class ReachIndex {
 public:
  explicit ReachIndex(double reach_m) : reach_m_(reach_m), grid_(reach_m) {}

  void rebuild(const std::vector<Eigen::Vector3d>& positions_m) {
    grid_.clear();
    count_ = static_cast<int>(positions_m.size());
    // Cells are indexed by 64-bit integers; positions too far out for that, counted in
    // cells, are left to the all-pairs answer (every agent is near).
    constexpr double farthest_cells = 1e15;
    everyone_ = false;
    for (const Eigen::Vector3d& p : positions_m) {
      if (!(p.cwiseAbs().maxCoeff() / reach_m_ < farthest_cells)) everyone_ = true;
    }
    if (everyone_) return;
    for (int id = 0; id < count_; ++id) grid_.insert(id, positions_m[static_cast<std::size_t>(id)]);
  }

  // Appends every agent within reach_m of p (and some farther), in no particular order.
  void near(const Eigen::Vector3d& p, std::vector<int>& out) const {
    if (everyone_) {
      for (int id = 0; id < count_; ++id) out.push_back(id);
      return;
    }
    grid_.for_each_near(p, [&](int id) { out.push_back(id); });
  }

 private:
  double reach_m_;
  UniformGrid grid_;
  int count_ = 0;
  bool everyone_ = false;
};

}  // namespace skein
