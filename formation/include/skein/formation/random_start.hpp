#pragma once
// Random, seeded, collision-free initial positions for the scaling scenarios (Table 7).
#include <cstddef>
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
// Throws InputError if max(10 000, 100 count) draws cannot place them (the box is too
// small). A uniform grid of min_separation_m cells makes each draw's clearance test
// O(1), so 10 000 starts take milliseconds, not the all-pairs O(n^2).
std::vector<StartPose> random_starts(int count, const RandomStartBox& box,
                                     const std::vector<Eigen::Vector3d>& fixed, std::uint64_t seed);

// Slot assignment for random starts: a one-to-one assignment of wings to slots that
// minimises the sum of squared distances from each wing's offset (from the leader) to
// its slot. Squares keep any one wing from being left far from its slot. Returns the
// slot index of each wing. Up to kExactAssignmentLimit wings it is the exact least sum
// (hungarian_slots); beyond, the Hungarian method's O(n^3) (1e12 steps at 10 000 wings)
// gives way to auction_slots, and beyond kAuctionLimit wings, where the auction's O(n^2)
// row scans grow too slow (about 30 s at 10 000 wings, 20 min projected at 100 000), to
// bisected_slots.
inline constexpr std::size_t kExactAssignmentLimit = 1000;
inline constexpr std::size_t kAuctionLimit = 4000;
// bisected_slots' parts: 1000 wings auction in about 0.15 s each (100 000 wings in about
// 10 s); at 8000 wings the whole sum was 0.002 % above the auction's.
inline constexpr std::size_t kBisectedPartLimit = 1000;
std::vector<int> assign_slots(const std::vector<Eigen::Vector3d>& wing_offsets_m,
                              const std::vector<Eigen::Vector3d>& slots_m);

// The exact least sum: shortest augmenting paths with potentials (Kuhn-Munkres), O(n^3).
std::vector<int> hungarian_slots(const std::vector<Eigen::Vector3d>& wing_offsets_m,
                                 const std::vector<Eigen::Vector3d>& slots_m);

// Bertsekas' auction with epsilon-scaling (Gauss-Seidel bids): a sum within
// n * epsilon_final = n * 1e-7 * (the largest squared distance) of the least, in
// about O(n^2) per price phase with each wing's 128 cheapest slots kept as a shortlist
// (prices only rise, so a shortlist is exact while its best two stay below the next
// value seen). Deterministic.
std::vector<int> auction_slots(const std::vector<Eigen::Vector3d>& wing_offsets_m,
                               const std::vector<Eigen::Vector3d>& slots_m);

// Recursive bisection into parts of at most part_limit wings, each assigned by
// auction_slots: the wings and the slots are both split along the axis on which the two
// sets together spread widest, and the lower half of the wings takes the lower half of
// the slots (in one dimension that pairing is the least sum). O(n log n) to split, plus
// the parts' auctions. Not the least sum: with parts of 100 wings it came within 2 % of
// the auction's over gables, blocks and lines abreast (scale_test), and with the default
// parts 0.002 % above it at 8000 wings into a block. Deterministic: coordinate ties go by
// index, and each part is auctioned in id order.
std::vector<int> bisected_slots(const std::vector<Eigen::Vector3d>& wing_offsets_m,
                                const std::vector<Eigen::Vector3d>& slots_m,
                                std::size_t part_limit = kBisectedPartLimit);

}  // namespace skein::formation
