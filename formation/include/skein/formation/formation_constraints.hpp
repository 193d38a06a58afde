#pragma once
// The collision rule of eq. 3-8 as hard constraints, for `collision: constraint`:
//
//   formation.separation   2D - ||p_i(k+q|k) - p_j(k+q|k-1)|| <= 0
//                          for every neighbour j heard and q = 1 .. N
//
// The penalty form (formation.collision, formation_costs.hpp) charges eta per metre of
// intrusion inside 2D at q = 0 .. N-2; the constraint forbids any intrusion at every
// step the plan moves (q = 0 is the current state, which no plan can change). It is the
// core's SeparationConstraint on the sampled 3-D distances, with its default tolerance
// of one millimetre: far below anything the formation metrics resolve.
#include <memory>

#include "skein/framework/separation_constraint.hpp"

namespace skein::formation {

inline std::shared_ptr<skein::SeparationConstraint> separation_constraint(
    double collision_radius_m) {
  return std::make_shared<skein::SeparationConstraint>(
      "formation.separation", PositionSelector{0, 1, 2},
      skein::SeparationConstraint::Settings{.distance_m = 2.0 * collision_radius_m,
                                            .sampling = SeparationSampling::samples});
}

}  // namespace skein::formation
