#include "spatial_partition.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

#include "skein/framework/error.hpp"

namespace skein {

namespace {

// Splits agents[first, last) into `parts` parts numbered from `first_part`, by sizes in
// proportion to the parts on each side of the cut.
void bisect(const std::vector<Eigen::Vector3d>& positions_m, std::vector<int>& agents,
            std::size_t first, std::size_t last, int first_part, int parts,
            std::vector<int>& owner) {
  if (parts == 1 || last - first <= 1) {
    for (std::size_t k = first; k < last; ++k) owner[static_cast<std::size_t>(agents[k])] = first_part;
    return;
  }
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d high = -low;
  for (std::size_t k = first; k < last; ++k) {
    low = low.cwiseMin(positions_m[static_cast<std::size_t>(agents[k])]);
    high = high.cwiseMax(positions_m[static_cast<std::size_t>(agents[k])]);
  }
  Eigen::Index axis = 0;
  (high - low).maxCoeff(&axis);
  const int left_parts = parts / 2;
  const std::size_t count = last - first;
  const std::size_t left_count = count * static_cast<std::size_t>(left_parts) /
                                 static_cast<std::size_t>(parts);
  const auto before = [&](int a, int b) {
    const double pa = positions_m[static_cast<std::size_t>(a)][axis];
    const double pb = positions_m[static_cast<std::size_t>(b)][axis];
    return pa < pb || (pa == pb && a < b);
  };
  const auto begin = agents.begin() + static_cast<std::ptrdiff_t>(first);
  std::nth_element(begin, begin + static_cast<std::ptrdiff_t>(left_count),
                   agents.begin() + static_cast<std::ptrdiff_t>(last), before);
  bisect(positions_m, agents, first, first + left_count, first_part, left_parts, owner);
  bisect(positions_m, agents, first + left_count, last, first_part + left_parts,
         parts - left_parts, owner);
}

}  // namespace

std::vector<int> spatial_partition(const std::vector<Eigen::Vector3d>& positions_m, int parts) {
  SKEIN_ASSERT(parts >= 1, "spatial_partition needs at least one part");
  std::vector<int> agents(positions_m.size());
  std::iota(agents.begin(), agents.end(), 0);
  std::vector<int> owner(positions_m.size(), 0);
  bisect(positions_m, agents, 0, agents.size(), 0, parts, owner);
  return owner;
}

}  // namespace skein
