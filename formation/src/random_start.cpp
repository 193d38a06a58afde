#include "skein/formation/random_start.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>
#include <utility>

#include "skein/framework/error.hpp"
#include "skein/framework/random.hpp"
#include "skein/framework/loop/uniform_grid.hpp"

namespace skein::formation {

namespace {

// Draws allowed per vehicle placed (and never fewer than the 10 000 in all that a
// 1000-vehicle box was allowed before): random sequential placement slows down sharply
// near its jamming limit, and a box that needs more is too small to fly in anyway.
constexpr long long kDrawsPerVehicle = 100;
constexpr long long kLeastDraws = 10000;

// The clearance test: is p at least min_separation_m from every point taken so far? A
// uniform grid with cells of min_separation_m holds the taken points, so a test visits
// the few in the 27 cells around p; points outside them are farther than the separation.
// Coordinates too large for the grid's 64-bit cell indices, or not finite, fall back to
// the scan of every point (the same answer).
class Clearance {
 public:
  Clearance(double min_separation_m, const RandomStartBox& box, const std::vector<Eigen::Vector3d>& fixed)
      : separation_m_(min_separation_m), grid_(min_separation_m) {
    double largest = std::max({box.x_m.cwiseAbs().maxCoeff(), box.y_m.cwiseAbs().maxCoeff(),
                               box.h_m.cwiseAbs().maxCoeff()});
    for (const auto& p : fixed) largest = std::max(largest, p.cwiseAbs().maxCoeff());
    use_grid_ = std::isfinite(largest) && largest / min_separation_m < 1e15;
    for (const auto& p : fixed) add(p);
  }

  bool clear(const Eigen::Vector3d& p) const {
    bool clear = true;
    if (!use_grid_) {
      for (const auto& other : taken_) clear = clear && (p - other).norm() >= separation_m_;
      return clear;
    }
    grid_.for_each_near(p, [&](int id) {
      clear = clear && (p - taken_[static_cast<std::size_t>(id)]).norm() >= separation_m_;
    });
    return clear;
  }

  void add(const Eigen::Vector3d& p) {
    if (use_grid_) grid_.insert(static_cast<int>(taken_.size()), p);
    taken_.push_back(p);
  }

 private:
  double separation_m_;
  UniformGrid grid_;
  bool use_grid_ = false;
  std::vector<Eigen::Vector3d> taken_;
};

}  // namespace

std::vector<StartPose> random_starts(int count, const RandomStartBox& box,
                                     const std::vector<Eigen::Vector3d>& fixed,
                                     std::uint64_t seed) {
  Random random(mix_seed(seed ^ 0x5354415254ULL));  // a stream of its own ("START")
  Clearance clearance(box.min_separation_m, box, fixed);
  std::vector<StartPose> poses;
  poses.reserve(static_cast<std::size_t>(std::max(count, 0)));
  const long long cap = std::max(kLeastDraws, kDrawsPerVehicle * count);
  long long draws = 0;
  while (static_cast<int>(poses.size()) < count) {
    if (++draws > cap) {
      throw InputError("cannot place " + std::to_string(count) + " vehicles " +
                       number_text(box.min_separation_m) +
                       " m apart in the random_start box; enlarge it or lower min_separation_m");
    }
    const Eigen::Vector3d p(random.uniform(box.x_m[0], box.x_m[1]),
                            random.uniform(box.y_m[0], box.y_m[1]),
                            random.uniform(box.h_m[0], box.h_m[1]));
    const double heading = random.uniform(box.heading_rad[0], box.heading_rad[1]);
    if (!clearance.clear(p)) continue;
    clearance.add(p);
    poses.push_back({p, heading});
  }
  return poses;
}

namespace {

void check_finite_costs(const std::vector<Eigen::Vector3d>& wing_offsets_m,
                        const std::vector<Eigen::Vector3d>& slots_m) {
  // Both methods end only when a finite cost is found: with an infinite (overflowing) or
  // NaN cost they would search forever. With finite coordinates every squared distance
  // is at most 3 (max|w| + max|s|)^2; only near overflow is each pair checked.
  bool finite = true;
  double wings = 0.0;
  double slots = 0.0;
  for (const auto& w : wing_offsets_m) {
    finite = finite && w.allFinite();
    if (finite) wings = std::max(wings, w.cwiseAbs().maxCoeff());
  }
  for (const auto& s : slots_m) {
    finite = finite && s.allFinite();
    if (finite) slots = std::max(slots, s.cwiseAbs().maxCoeff());
  }
  if (finite && (wings + slots) * (wings + slots) * 3.0 > std::numeric_limits<double>::max()) {
    for (const auto& w : wing_offsets_m) {
      for (const auto& s : slots_m) finite = finite && std::isfinite((w - s).squaredNorm());
    }
  }
  if (!finite) {
    throw InputError(
        "cannot assign slots: the squared distance from a wing's start to a "
        "slot is not finite; starts and formation spacing must be within "
        "skein's physical scale");
  }
}

}  // namespace

std::vector<int> hungarian_slots(const std::vector<Eigen::Vector3d>& wing_offsets_m,
                                 const std::vector<Eigen::Vector3d>& slots_m) {
  SKEIN_ASSERT(wing_offsets_m.size() == slots_m.size(), "one slot per wing");
  check_finite_costs(wing_offsets_m, slots_m);
  const int n = static_cast<int>(slots_m.size());
  const auto cost = [&](int wing, int slot) {
    return (wing_offsets_m[wing] - slots_m[slot]).squaredNorm();
  };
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

namespace {

// Prices only rise, so a wing's value c + p of every slot only rises: its kCandidates
// cheapest slots and the next value (its floor) stay a valid shortlist while the
// shortlist's two best are still at or below that floor. Else the row is scanned again.
// 128: at 3000 wings 16 took 5x and 64 1.4x the time (stale shortlists, more scans).
constexpr int kCandidates = 128;

// The auction's bidding state: each slot's price, each wing's shortlist of slots and the
// slot each wing holds.
class Auction {
 public:
  Auction(const std::vector<Eigen::Vector3d>& wing_offsets_m,
          const std::vector<Eigen::Vector3d>& slots_m)
      : wings_m_(wing_offsets_m),
        slots_m_(slots_m),
        n_(static_cast<int>(slots_m.size())),
        listed_(std::min(kCandidates, n_)),
        shortlist_(static_cast<std::size_t>(n_) * listed_),
        floor_of_(static_cast<std::size_t>(n_), -1.0),
        price_(static_cast<std::size_t>(n_), 0.0),
        ranked_(static_cast<std::size_t>(n_)),
        slot_of_(static_cast<std::size_t>(n_), -1),
        wing_in_(static_cast<std::size_t>(n_), -1) {}

  // The scale of the costs, from a sample of every wing's row (at least 1).
  double largest_cost() const {
    double largest = 0.0;
    for (int w = 0; w < n_; ++w) {
      for (int s = 0; s < n_; s += std::max(1, n_ / 64)) largest = std::max(largest, cost(w, s));
    }
    return std::max(largest, 1.0);
  }

  // One epsilon phase from no assignment: ends with every wing within epsilon of its best
  // slot (epsilon-complementary slackness).
  void run_phase(double epsilon) {
    std::fill(slot_of_.begin(), slot_of_.end(), -1);
    std::fill(wing_in_.begin(), wing_in_.end(), -1);
    std::deque<int> unassigned;
    for (int w = 0; w < n_; ++w) unassigned.push_back(w);
    while (!unassigned.empty()) {
      const int w = unassigned.front();
      unassigned.pop_front();
      const Bid bid = best_bid(w);
      // With one slot the bid is just epsilon.
      const double raise =
          (std::isfinite(bid.second_value) ? bid.second_value - bid.best_value : 0.0) + epsilon;
      price_[static_cast<std::size_t>(bid.slot)] += raise;
      const int evicted = wing_in_[static_cast<std::size_t>(bid.slot)];
      if (evicted >= 0) {
        slot_of_[static_cast<std::size_t>(evicted)] = -1;
        unassigned.push_back(evicted);
      }
      wing_in_[static_cast<std::size_t>(bid.slot)] = w;
      slot_of_[static_cast<std::size_t>(w)] = bid.slot;
    }
  }

  const std::vector<int>& slot_of() const { return slot_of_; }

 private:
  struct Bid {
    int slot = -1;
    double best_value = std::numeric_limits<double>::infinity();
    double second_value = std::numeric_limits<double>::infinity();
  };

  double cost(int wing, int slot) const {
    return (wings_m_[static_cast<std::size_t>(wing)] - slots_m_[static_cast<std::size_t>(slot)])
        .squaredNorm();
  }
  double value(int wing, int slot) const {
    return cost(wing, slot) + price_[static_cast<std::size_t>(slot)];
  }

  // Wing w's shortlist and floor from its whole row at today's prices.
  void rescan(int w) {
    for (int s = 0; s < n_; ++s) ranked_[static_cast<std::size_t>(s)] = {value(w, s), s};
    if (listed_ < n_) {
      std::nth_element(ranked_.begin(), ranked_.begin() + listed_, ranked_.end());
      floor_of_[static_cast<std::size_t>(w)] = ranked_[static_cast<std::size_t>(listed_)].first;
    } else {
      floor_of_[static_cast<std::size_t>(w)] = std::numeric_limits<double>::infinity();
    }
    for (int k = 0; k < listed_; ++k) {
      shortlist_[static_cast<std::size_t>(w) * listed_ + k] =
          ranked_[static_cast<std::size_t>(k)].second;
    }
  }

  // The best and second-best values on wing w's shortlist, the lower slot on a tie.
  Bid shortlist_bid(int w) const {
    Bid bid;
    for (int k = 0; k < listed_; ++k) {
      const int s = shortlist_[static_cast<std::size_t>(w) * listed_ + k];
      const double v = value(w, s);
      if (v < bid.best_value || (v == bid.best_value && s < bid.slot)) {
        bid.second_value = bid.best_value;
        bid.best_value = v;
        bid.slot = s;
      } else if (v < bid.second_value) {
        bid.second_value = v;
      }
    }
    return bid;
  }

  // Wing w's bid from its shortlist, scanning its row again if the shortlist went stale.
  Bid best_bid(int w) {
    if (floor_of_[static_cast<std::size_t>(w)] < 0.0) rescan(w);
    Bid bid = shortlist_bid(w);
    if (listed_ == n_ || !(bid.second_value > floor_of_[static_cast<std::size_t>(w)])) return bid;
    rescan(w);
    bid = shortlist_bid(w);
    // After a rescan the floor is the true third-or-later value.
    bid.second_value = std::min(bid.second_value, floor_of_[static_cast<std::size_t>(w)]);
    return bid;
  }

  const std::vector<Eigen::Vector3d>& wings_m_;
  const std::vector<Eigen::Vector3d>& slots_m_;
  const int n_;
  const int listed_;
  std::vector<int> shortlist_;
  std::vector<double> floor_of_;  // < 0: no shortlist yet
  std::vector<double> price_;
  std::vector<std::pair<double, int>> ranked_;  // (value, slot)
  std::vector<int> slot_of_;
  std::vector<int> wing_in_;
};

}  // namespace

std::vector<int> auction_slots(const std::vector<Eigen::Vector3d>& wing_offsets_m,
                               const std::vector<Eigen::Vector3d>& slots_m) {
  SKEIN_ASSERT(wing_offsets_m.size() == slots_m.size(), "one slot per wing");
  check_finite_costs(wing_offsets_m, slots_m);
  if (slots_m.empty()) return {};
  Auction auction(wing_offsets_m, slots_m);
  const double largest = auction.largest_cost();
  // epsilon-scaling: each phase ends with every wing within epsilon of its best slot, so
  // the last phase's total is within n epsilon of the least; large epsilons first settle
  // the prices cheaply.
  const double final_epsilon = largest * 1e-7;
  for (double epsilon = largest / 4.0;; epsilon = std::max(epsilon / 5.0, final_epsilon)) {
    auction.run_phase(epsilon);
    if (epsilon <= final_epsilon) break;
  }
  return auction.slot_of();
}

namespace {

// The axis (0, 1, 2) on which the wings and slots at these indices together spread widest.
int widest_axis(const std::vector<Eigen::Vector3d>& wings_m, const std::vector<int>& wings,
                const std::vector<Eigen::Vector3d>& slots_m, const std::vector<int>& slots) {
  Eigen::Vector3d lowest = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d highest = -lowest;
  const auto take = [&](const Eigen::Vector3d& p) {
    lowest = lowest.cwiseMin(p);
    highest = highest.cwiseMax(p);
  };
  for (const int w : wings) take(wings_m[static_cast<std::size_t>(w)]);
  for (const int s : slots) take(slots_m[static_cast<std::size_t>(s)]);
  int axis = 0;
  (highest - lowest).maxCoeff(&axis);
  return axis;
}

// Puts the `lower` indices whose points come first on the axis (ties by index) before
// the rest, in no particular order within each side.
void split_along(std::vector<int>& ids, std::size_t lower,
                 const std::vector<Eigen::Vector3d>& points_m, int axis) {
  const auto lower_end = ids.begin() + static_cast<std::ptrdiff_t>(lower);
  std::nth_element(ids.begin(), lower_end, ids.end(), [&](int a, int b) {
    const double pa = points_m[static_cast<std::size_t>(a)][axis];
    const double pb = points_m[static_cast<std::size_t>(b)][axis];
    return pa < pb || (pa == pb && a < b);
  });
}

// Assigns the wings at `wings` to the slots at `slots` (as many of each) into slot_of.
void bisect(const std::vector<Eigen::Vector3d>& wings_m, std::vector<int> wings,
            const std::vector<Eigen::Vector3d>& slots_m, std::vector<int> slots,
            std::size_t part_limit, std::vector<int>& slot_of) {
  if (wings.size() <= part_limit) {
    // In id order, so that a part's auction does not depend on how the splits left it.
    std::sort(wings.begin(), wings.end());
    std::sort(slots.begin(), slots.end());
    std::vector<Eigen::Vector3d> part_wings_m, part_slots_m;
    for (const int w : wings) part_wings_m.push_back(wings_m[static_cast<std::size_t>(w)]);
    for (const int s : slots) part_slots_m.push_back(slots_m[static_cast<std::size_t>(s)]);
    const auto part = auction_slots(part_wings_m, part_slots_m);
    for (std::size_t k = 0; k < wings.size(); ++k) {
      slot_of[static_cast<std::size_t>(wings[k])] = slots[static_cast<std::size_t>(part[k])];
    }
    return;
  }
  const int axis = widest_axis(wings_m, wings, slots_m, slots);
  split_along(wings, wings.size() / 2, wings_m, axis);
  split_along(slots, slots.size() / 2, slots_m, axis);
  const auto half = static_cast<std::ptrdiff_t>(wings.size() / 2);
  bisect(wings_m, {wings.begin(), wings.begin() + half}, slots_m,
         {slots.begin(), slots.begin() + half}, part_limit, slot_of);
  bisect(wings_m, {wings.begin() + half, wings.end()}, slots_m, {slots.begin() + half, slots.end()},
         part_limit, slot_of);
}

}  // namespace

std::vector<int> bisected_slots(const std::vector<Eigen::Vector3d>& wing_offsets_m,
                                const std::vector<Eigen::Vector3d>& slots_m,
                                std::size_t part_limit) {
  SKEIN_ASSERT(wing_offsets_m.size() == slots_m.size(), "one slot per wing");
  SKEIN_ASSERT(part_limit >= 1, "parts hold at least one wing");
  check_finite_costs(wing_offsets_m, slots_m);
  std::vector<int> ids(slots_m.size());
  std::iota(ids.begin(), ids.end(), 0);
  std::vector<int> slot_of(slots_m.size(), -1);
  bisect(wing_offsets_m, ids, slots_m, ids, part_limit, slot_of);
  return slot_of;
}

std::vector<int> assign_slots(const std::vector<Eigen::Vector3d>& wing_offsets_m,
                              const std::vector<Eigen::Vector3d>& slots_m) {
  const std::size_t n = wing_offsets_m.size();
  if (n <= kExactAssignmentLimit) return hungarian_slots(wing_offsets_m, slots_m);
  if (n <= kAuctionLimit) return auction_slots(wing_offsets_m, slots_m);
  return bisected_slots(wing_offsets_m, slots_m);
}

}  // namespace skein::formation
