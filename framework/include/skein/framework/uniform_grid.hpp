#pragma once
// UniformGrid: points hashed into cubic cells, for fixed-radius neighbour queries in
// O(1) per query where the points are spread out (the closest pair of a recorded tick,
// the clearance test of random starts). A query visits every point in the 27 cells
// around a position: a superset of the points within the radius, which the caller then
// tests with its own exact distance, so results equal an all-pairs scan.
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

namespace skein {

class UniformGrid {
 public:
  // Cells are a little wider than radius_m: two points less than radius_m apart then lie
  // at most one cell apart on each axis even after rounding in the cell index. The caller
  // keeps |coordinate| / radius_m far below 2^62 (cell indices are 64-bit integers).
  explicit UniformGrid(double radius_m) : inverse_cell_(1.0 / (radius_m * (1.0 + 1e-6))) {}

  void insert(int id, const Eigen::Vector3d& p) { cells_[cell_of(p)].push_back(id); }

  // Empties the grid, keeping the cells' storage for the next fill while there are not
  // many more cells than points (a fleet that moved leaves its old cells behind).
  void clear(std::size_t points_next) {
    if (cells_.size() > 4 * points_next + 64) {
      cells_.clear();
      return;
    }
    for (auto& [cell, ids] : cells_) ids.clear();
  }

  // Calls visit(id) for every point in the 27 cells around p.
  template <class Visit>
  void for_each_near(const Eigen::Vector3d& p, Visit&& visit) const {
    const Cell c = cell_of(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto found = cells_.find({c.x + dx, c.y + dy, c.z + dz});
          if (found == cells_.end()) continue;
          for (const int id : found->second) visit(id);
        }
      }
    }
  }

 private:
  struct Cell {
    std::int64_t x, y, z;
    bool operator==(const Cell&) const = default;
  };
  struct CellHash {
    std::size_t operator()(const Cell& c) const {
      // Large odd multipliers spread neighbouring cells over the buckets.
      return static_cast<std::size_t>(static_cast<std::uint64_t>(c.x) * 0x9E3779B97F4A7C15ULL ^
                                      static_cast<std::uint64_t>(c.y) * 0xC2B2AE3D27D4EB4FULL ^
                                      static_cast<std::uint64_t>(c.z) * 0x165667B19E3779F9ULL);
    }
  };
  Cell cell_of(const Eigen::Vector3d& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x() * inverse_cell_)),
            static_cast<std::int64_t>(std::floor(p.y() * inverse_cell_)),
            static_cast<std::int64_t>(std::floor(p.z() * inverse_cell_))};
  }

  double inverse_cell_;
  std::unordered_map<Cell, std::vector<int>, CellHash> cells_;
};

}  // namespace skein
