#pragma once
// Formation geometry: each wing's slot is an offset L_i from the leader in the
// leader's frame (x forward, y left, z up), rotated with the leader's heading:
//   slot_i = p_leader + R(chi_leader) L_i        (eq. 3-6; the rotation is a reading,
//                                                identical to the paper while it heads east)
#include <string>
#include <vector>

#include <Eigen/Core>

namespace skein::formation {

// Named shapes, generated for any number of wings with one spacing s (metres):
//   gable         a V: wing k at rank r = ceil(k/2), (-s r, +-s r), left first (Table 6)
//   wedge         a filled triangle: row r holds r + 1 slots at x = -s r, spaced s apart
//   diamond       diamonds one behind the other: (-s, +-s), (-2s, 0), (-3s, +-s), (-4s, 0)...
//   line_abreast  side by side with the leader: (0, +-s r)
//   column        in file behind the leader: (-s k, 0)
//   circle        wings evenly on a circle of radius s around the leader, from behind
//                 (neighbours closer than s beyond 6 wings: a shape for small fleets)
//   block         a filled lattice for large fleets: rows of w = ceil(sqrt(wings)) slots
//                 s apart, centred behind the leader, row r at x = -s r (the last row
//                 centred on what is left); 999 wings at 50 m fill 1.6 km x 1.6 km, where
//                 a gable would be 25 km deep
enum class Shape { gable, wedge, diamond, line_abreast, column, circle, block };

// "gable" (also "v"), "wedge", ...; InputError lists the valid names otherwise.
Shape parse_shape(const std::string& name);
std::vector<std::string> shape_names();

// Offsets of `wings` slots, in the leader's frame.
std::vector<Eigen::Vector3d> make_slots(Shape shape, int wings, double spacing_m);

// The world position of a slot given the leader's position and heading.
Eigen::Vector3d slot_position(const Eigen::Vector3d& leader_position_m, double leader_heading_rad,
                              const Eigen::Vector3d& offset_m);

}  // namespace skein::formation
