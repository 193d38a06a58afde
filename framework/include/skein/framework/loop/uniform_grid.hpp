#pragma once
// UniformGrid: points hashed into cubic cells, for fixed-radius neighbour queries in
// O(1) per query where the points are spread out (the closest pair of a recorded tick,
// the clearance test of random starts). A query visits every point in the 27 cells
// around a position: a superset of the points within the radius, which the caller then
// tests with its own exact distance, so results equal an all-pairs scan.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace skein {

class UniformGrid {
 public:
  // Cells are a little wider than radius_m: two points less than radius_m apart then lie
  // at most one cell apart on each axis even after rounding in the cell index. The caller
  // keeps |coordinate| / radius_m far below 2^62 (cell indices are 64-bit integers).
  explicit UniformGrid(double radius_m) : inverse_cell_(1.0 / (radius_m * (1.0 + 1e-6))) {}

  // Ids are small non-negative integers (indices into the caller's points).
  void insert(int id, const Eigen::Vector3d& p) {
    if (2 * (occupied_ + 1) > keys_.size()) grow();
    const std::size_t slot = find_or_add(cell_of(p));
    if (static_cast<std::size_t>(id) >= next_.size()) next_.resize(static_cast<std::size_t>(id) + 1, -1);
    next_[static_cast<std::size_t>(id)] = head_[slot];
    head_[slot] = id;
  }

  // Empties the grid, keeping its storage for the next fill (no allocation per tick).
  void clear() {
    std::fill(head_.begin(), head_.end(), kEmpty);
    occupied_ = 0;
  }

  // Calls visit(id) for every point in the 27 cells around p.
  template <class Visit>
  void for_each_near(const Eigen::Vector3d& p, Visit&& visit) const {
    if (occupied_ == 0) return;
    const Cell c = cell_of(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const Cell near{c.x + dx, c.y + dy, c.z + dz};
          for (std::size_t slot = hash(near) & mask_;; slot = (slot + 1) & mask_) {
            if (head_[slot] == kEmpty) break;
            if (keys_[slot] == near) {
              for (int id = head_[slot]; id >= 0; id = next_[static_cast<std::size_t>(id)]) visit(id);
              break;
            }
          }
        }
      }
    }
  }

 private:
  struct Cell {
    std::int64_t x, y, z;
    bool operator==(const Cell&) const = default;
  };
  // head_ of a free slot; an occupied slot's list ends at -1.
  static constexpr int kEmpty = -2;

  static std::size_t hash(const Cell& c) {
    // Large odd multipliers spread neighbouring cells over the table; the top bits mix best.
    const std::uint64_t h = static_cast<std::uint64_t>(c.x) * 0x9E3779B97F4A7C15ULL ^
                            static_cast<std::uint64_t>(c.y) * 0xC2B2AE3D27D4EB4FULL ^
                            static_cast<std::uint64_t>(c.z) * 0x165667B19E3779F9ULL;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
  Cell cell_of(const Eigen::Vector3d& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x() * inverse_cell_)),
            static_cast<std::int64_t>(std::floor(p.y() * inverse_cell_)),
            static_cast<std::int64_t>(std::floor(p.z() * inverse_cell_))};
  }
  // Open addressing with linear probing; an occupied slot holds a cell and its list head.
  std::size_t find_or_add(const Cell& c) {
    for (std::size_t slot = hash(c) & mask_;; slot = (slot + 1) & mask_) {
      if (head_[slot] == kEmpty) {
        keys_[slot] = c;
        head_[slot] = -1;
        ++occupied_;
        return slot;
      }
      if (keys_[slot] == c) return slot;
    }
  }
  void grow() {
    std::vector<Cell> keys = std::move(keys_);
    std::vector<int> heads = std::move(head_);
    const std::size_t size = std::max<std::size_t>(64, 2 * keys.size());
    keys_.assign(size, Cell{0, 0, 0});
    head_.assign(size, kEmpty);
    mask_ = size - 1;
    occupied_ = 0;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (heads[i] == kEmpty) continue;
      head_[find_or_add(keys[i])] = heads[i];
    }
  }

  double inverse_cell_;
  std::vector<Cell> keys_;
  std::vector<int> head_;  // per slot: kEmpty, or the first id of the cell's list
  std::vector<int> next_;  // per id: the next id in its cell, -1 at the end
  std::size_t mask_ = 0;
  std::size_t occupied_ = 0;
};

}  // namespace skein
