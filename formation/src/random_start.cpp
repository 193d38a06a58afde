#include "skein/formation/random_start.hpp"

#include <cmath>
#include <limits>

#include "skein/framework/error.hpp"
#include "skein/framework/random.hpp"

namespace skein::formation {

std::vector<StartPose> random_starts(int count, const RandomStartBox& box,
                                     const std::vector<Eigen::Vector3d>& fixed,
                                     std::uint64_t seed) {
  Random random(mix_seed(seed ^ 0x5354415254ULL));  // a stream of its own ("START")
  std::vector<Eigen::Vector3d> taken = fixed;
  std::vector<StartPose> poses;
  int draws = 0;
  while (static_cast<int>(poses.size()) < count) {
    if (++draws > 10000) {
      throw InputError("cannot place " + std::to_string(count) + " vehicles " +
                       number_text(box.min_separation_m) +
                       " m apart in the random_start box; enlarge it or lower min_separation_m");
    }
    const Eigen::Vector3d p(random.uniform(box.x_m[0], box.x_m[1]),
                            random.uniform(box.y_m[0], box.y_m[1]),
                            random.uniform(box.h_m[0], box.h_m[1]));
    const double heading = random.uniform(box.heading_rad[0], box.heading_rad[1]);
    bool clear = true;
    for (const auto& other : taken) clear = clear && (p - other).norm() >= box.min_separation_m;
    if (!clear) continue;
    taken.push_back(p);
    poses.push_back({p, heading});
  }
  return poses;
}

std::vector<int> assign_slots(const std::vector<Eigen::Vector3d>& wing_offsets_m,
                              const std::vector<Eigen::Vector3d>& slots_m) {
  SKEIN_ASSERT(wing_offsets_m.size() == slots_m.size(), "one slot per wing");
  const int n = static_cast<int>(slots_m.size());
  const auto cost = [&](int wing, int slot) {
    return (wing_offsets_m[wing] - slots_m[slot]).squaredNorm();
  };
  // The augmenting paths below end only when a finite reduced cost is found: with an
  // infinite (overflowing) or NaN cost they would search forever.
  for (int wing = 0; wing < n; ++wing) {
    for (int slot = 0; slot < n; ++slot) {
      if (!std::isfinite(cost(wing, slot))) {
        throw InputError(
            "cannot assign slots: the squared distance from a wing's start to a "
            "slot is not finite; starts and formation spacing must be within "
            "skein's physical scale");
      }
    }
  }
  // Shortest augmenting paths with potentials (Kuhn-Munkres), 1-based with a dummy 0.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(n + 1, 0.0);
  std::vector<int> wing_in_slot(n + 1, 0), way(n + 1, 0);
  for (int wing = 1; wing <= n; ++wing) {
    wing_in_slot[0] = wing;
    int slot0 = 0;
    std::vector<double> least(n + 1, inf);
    std::vector<bool> used(n + 1, false);
    do {
      used[slot0] = true;
      const int w = wing_in_slot[slot0];
      double delta = inf;
      int slot1 = 0;
      for (int s = 1; s <= n; ++s) {
        if (used[s]) continue;
        const double reduced = cost(w - 1, s - 1) - u[w] - v[s];
        if (reduced < least[s]) {
          least[s] = reduced;
          way[s] = slot0;
        }
        if (least[s] < delta) {
          delta = least[s];
          slot1 = s;
        }
      }
      for (int s = 0; s <= n; ++s) {
        if (used[s]) {
          u[wing_in_slot[s]] += delta;
          v[s] -= delta;
        } else {
          least[s] -= delta;
        }
      }
      slot0 = slot1;
    } while (wing_in_slot[slot0] != 0);
    do {
      const int previous = way[slot0];
      wing_in_slot[slot0] = wing_in_slot[previous];
      slot0 = previous;
    } while (slot0 != 0);
  }
  std::vector<int> slot_of(n, -1);
  for (int s = 1; s <= n; ++s) slot_of[wing_in_slot[s] - 1] = s - 1;
  return slot_of;
}

}  // namespace skein::formation
