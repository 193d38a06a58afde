#pragma once
// NeighbourInterest: which neighbours' predictions a cost term, a constraint family or a
// controller can feel, so that the DMPC loop hands an agent only those (neighbour
// culling, docs/performance.md).
//
// A term that reads the neighbours only through distances that stop mattering at some
// reach (a collision penalty that is exactly 0 beyond 2D) declares that reach: a
// neighbour whose heard positions stay at least reach_m from every position the agent
// can reach within its horizon, on the axes named, adds exactly nothing, and the loop
// leaves it out. A term that must read some neighbours wherever they are (a formation's
// slots, built on the leader's prediction) names them in `always`. The default, for any
// term that says nothing, is every neighbour: culling never changes a cost it cannot
// prove unchanged.
#include <algorithm>
#include <array>
#include <limits>
#include <utility>
#include <vector>

namespace skein {

struct NeighbourInterest {
  // Neighbours farther than this (on `axes`) from everywhere the agent can be add
  // nothing; +infinity: every neighbour may matter; 0: none does (own-state terms).
  double reach_m = std::numeric_limits<double>::infinity();
  // The world axes (x, y, z of NeighbourPrediction::positions_m) the reach is measured
  // on: a planar separation term ignores altitude, so a neighbour far above can still
  // be within its reach.
  std::array<bool, 3> axes{true, true, true};
  // Neighbours read whatever their distance, by agent id.
  std::vector<int> always;

  static NeighbourInterest everyone() { return {}; }
  static NeighbourInterest nobody() { return within(0.0); }
  static NeighbourInterest within(double reach_m, std::array<bool, 3> axes = {true, true, true}) {
    NeighbourInterest interest;
    interest.reach_m = reach_m;
    interest.axes = axes;
    return interest;
  }
  static NeighbourInterest only(std::vector<int> ids) {
    NeighbourInterest interest = nobody();
    interest.always = std::move(ids);
    return interest;
  }

  bool everyone_matters() const { return !(reach_m < std::numeric_limits<double>::infinity()); }
  bool reads_always(int id) const {
    return std::find(always.begin(), always.end(), id) != always.end();
  }

  // The interest of a cost holding both: the larger reach, measured on the axes both
  // measure (fewer axes give shorter distances, so the union of what either may read
  // stays inside), and both `always` lists.
  void merge(const NeighbourInterest& other) {
    if (other.reach_m > 0.0) {
      if (reach_m > 0.0) {
        for (std::size_t a = 0; a < axes.size(); ++a) axes[a] = axes[a] && other.axes[a];
      } else {
        axes = other.axes;
      }
      reach_m = std::max(reach_m, other.reach_m);
    }
    for (const int id : other.always) {
      if (!reads_always(id)) always.push_back(id);
    }
  }
};

}  // namespace skein
