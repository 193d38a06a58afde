#pragma once
// Random, seeded, collision-free initial positions for the scaling scenarios (Table 7).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace skein::formation {

struct RandomStartBox {
  Eigen::Vector2d x_m{-400.0, -50.0};  // [min, max]
  Eigen::Vector2d y_m{-300.0, 300.0};
  Eigen::Vector2d h_m{60.0, 60.0};
  Eigen::Vector2d heading_rad{0.0, 0.0};
  double min_separation_m = 30.0;  // between any two starts, the fixed ones included
};

struct StartPose {
  Eigen::Vector3d position_m;
  double heading_rad = 0.0;
};

// `count` poses drawn uniformly from the box, each at least min_separation_m from every
// earlier one and from `fixed` (e.g. the leader). The same seed gives the same poses.
// Throws InputError if 10 000 draws cannot place them (the box is too small).
std::vector<StartPose> random_starts(int count, const RandomStartBox& box,
                                     const std::vector<Eigen::Vector3d>& fixed, std::uint64_t seed);

// Slot assignment for random starts: the one-to-one assignment of wings to slots that
// minimises the sum of squared distances from each wing's offset (from the leader) to
// its slot (Hungarian method, O(n^3)). Squares keep any one wing from being left far
// from its slot. Returns the slot index of each wing.
std::vector<int> assign_slots(const std::vector<Eigen::Vector3d>& wing_offsets_m,
                              const std::vector<Eigen::Vector3d>& slots_m);

}  // namespace skein::formation
