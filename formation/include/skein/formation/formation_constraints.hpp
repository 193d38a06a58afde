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
//
// The ground is an obstacle too (problem.min_altitude_m, docs/formation.md):
//
//   formation.floor        h_min - h_i(k+q|k) <= 0    for q = 1 .. N
//
// set with `collision: constraint` on every vehicle's DMPC problem. DMPC flies only
// airborne vehicles (a mission hands over at the assembly altitude), so the floor applies
// to every plan it makes.
#include <memory>

#include "skein/formation/fixed_wing.hpp"
#include "skein/framework/mpc/constraints/floor_constraint.hpp"
#include "skein/framework/mpc/constraints/separation_constraint.hpp"

namespace skein::formation {

inline std::shared_ptr<skein::SeparationConstraint> separation_constraint(
    double collision_radius_m) {
  return std::make_shared<skein::SeparationConstraint>(
      "formation.separation", PositionSelector{0, 1, 2},
      skein::SeparationConstraint::Settings{.distance_m = 2.0 * collision_radius_m,
                                            .sampling = SeparationSampling::samples});
}

// h_min: the least altitude above ground once airborne, problem.min_altitude_m's default.
// 20 m keeps a vehicle clear of trees and buildings, and lies well below every shipped
// scenario's flight: starts at 55 to 65 m, missions at 100 m.
inline constexpr double kDefaultMinAltitudeM = 20.0;

inline std::shared_ptr<skein::FloorConstraint> floor_constraint(double min_altitude_m) {
  return std::make_shared<skein::FloorConstraint>(
      "formation.floor", PositionSelector{FixedWing::h},
      skein::FloorConstraint::Settings{.floor_m = min_altitude_m});
}

}  // namespace skein::formation
