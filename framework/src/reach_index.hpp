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

  // Indexes every agent, or only those `known` marks (the others' positions are not
  // known here; null: all are).
  void rebuild(const std::vector<Eigen::Vector3d>& positions_m,
               const std::vector<char>* known = nullptr) {
    grid_.clear();
    indexed_.clear();
    for (int id = 0; id < static_cast<int>(positions_m.size()); ++id) {
      if (!known || (*known)[static_cast<std::size_t>(id)]) indexed_.push_back(id);
    }
    // Cells are indexed by 64-bit integers; positions too far out for that, counted in
    // cells, are left to the all-pairs answer (every agent is near).
    constexpr double farthest_cells = 1e15;
    everyone_ = false;
    for (const int id : indexed_) {
      const Eigen::Vector3d& p = positions_m[static_cast<std::size_t>(id)];
      if (!(p.cwiseAbs().maxCoeff() / reach_m_ < farthest_cells)) everyone_ = true;
    }
    if (everyone_) return;
    for (const int id : indexed_) grid_.insert(id, positions_m[static_cast<std::size_t>(id)]);
  }

  // Appends every indexed agent within reach_m of p (and some farther), in no
  // particular order.
  void near(const Eigen::Vector3d& p, std::vector<int>& out) const {
    if (everyone_) {
      out.insert(out.end(), indexed_.begin(), indexed_.end());
      return;
    }
    grid_.for_each_near(p, [&](int id) { out.push_back(id); });
  }

 private:
  double reach_m_;
  UniformGrid grid_;
  std::vector<int> indexed_;
  bool everyone_ = false;
};

}  // namespace skein
