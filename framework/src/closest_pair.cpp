#include "skein/framework/metrics/closest_pair.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "skein/framework/loop/uniform_grid.hpp"

namespace skein {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Grids are used while cell indices stay far inside 64 bits: the radius is kept at or
// above this share of the largest coordinate.
constexpr double kRadiusFloorShare = 1e-12;

bool finite(const Eigen::Vector3d& p) { return p.allFinite(); }

double largest_coordinate(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& ids) {
  double out = 0.0;
  for (const int i : ids) out = std::max(out, points[static_cast<std::size_t>(i)].cwiseAbs().maxCoeff());
  return out;
}

// The all-pairs scan the grid replaces; kept for inputs a grid cannot index (distances
// that overflow).
ClosestPair brute_closest(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& ids) {
  ClosestPair best{kInfinity};
  for (std::size_t i = 0; i < ids.size(); ++i) {
    for (std::size_t j = i + 1; j < ids.size(); ++j) {
      const int a = std::min(ids[i], ids[j]);
      const int b = std::max(ids[i], ids[j]);
      const double d = (points[static_cast<std::size_t>(a)] - points[static_cast<std::size_t>(b)]).norm();
      if (d < best.distance_m || (d == best.distance_m && (a < best.agent_a || (a == best.agent_a && b < best.agent_b)))) {
        best = {d, a, b};
      }
    }
  }
  return best;
}

// Some pair's distance, an upper bound on the closest: `hint`'s (e.g. the last tick's
// closest pair), else the closest of the points that are neighbours in (x, y, z) order.
double upper_bound(const std::vector<Eigen::Vector3d>& points, std::vector<int> ids,
                   const ClosestPair& hint) {
  double bound = kInfinity;
  if (hint.agent_a >= 0) {
    bound = (points[static_cast<std::size_t>(hint.agent_a)] - points[static_cast<std::size_t>(hint.agent_b)]).norm();
    // Vehicles move little between ticks: last tick's pair is still close.
    if (std::isfinite(bound)) return bound;
  }
  std::sort(ids.begin(), ids.end(), [&](int a, int b) {
    const auto& p = points[static_cast<std::size_t>(a)];
    const auto& q = points[static_cast<std::size_t>(b)];
    return std::tie(p.x(), p.y(), p.z()) < std::tie(q.x(), q.y(), q.z());
  });
  for (std::size_t i = 1; i < ids.size(); ++i) {
    bound = std::min(bound, (points[static_cast<std::size_t>(ids[i])] - points[static_cast<std::size_t>(ids[i - 1])]).norm());
  }
  return bound;
}

}  // namespace

ClosestPair closest_pair_of(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& ids,
                            const ClosestPair& hint) {
  std::vector<int> counted;
  counted.reserve(ids.size());
  for (const int i : ids) {
    if (finite(points[static_cast<std::size_t>(i)])) counted.push_back(i);
  }
  if (counted.size() < 2) return ClosestPair{kInfinity};
  const bool hint_usable = hint.agent_a >= 0 &&
                           std::find(counted.begin(), counted.end(), hint.agent_a) != counted.end() &&
                           std::find(counted.begin(), counted.end(), hint.agent_b) != counted.end();
  const double bound = upper_bound(points, counted, hint_usable ? hint : ClosestPair{kInfinity});
  if (!std::isfinite(bound)) return brute_closest(points, counted);
  // Every pair at the closest distance is at most `bound` apart, so the grid's
  // neighbourhoods hold them all.
  const double radius = std::max({bound, largest_coordinate(points, counted) * kRadiusFloorShare,
                                  std::numeric_limits<double>::min()});
  UniformGrid grid(radius);
  for (const int i : counted) grid.insert(i, points[static_cast<std::size_t>(i)]);
  ClosestPair best{kInfinity};
  for (const int a : counted) {
    const Eigen::Vector3d& p = points[static_cast<std::size_t>(a)];
    grid.for_each_near(p, [&](int b) {
      if (b <= a) return;
      const double d = (p - points[static_cast<std::size_t>(b)]).norm();
      // Ties go to the first pair in (a, b) order, as the all-pairs scan finds them.
      if (d < best.distance_m || (d == best.distance_m && (a < best.agent_a || (a == best.agent_a && b < best.agent_b)))) {
        best = {d, a, b};
      }
    });
  }
  return best;
}

bool any_pair_closer_than(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& ids,
                          double distance_m) {
  std::vector<int> counted;
  counted.reserve(ids.size());
  for (const int i : ids) {
    if (finite(points[static_cast<std::size_t>(i)])) counted.push_back(i);
  }
  if (counted.size() < 2 || !(distance_m > 0.0)) return false;
  if (!std::isfinite(distance_m)) return brute_closest(points, counted).distance_m < distance_m;
  const double radius = std::max({distance_m, largest_coordinate(points, counted) * kRadiusFloorShare,
                                  std::numeric_limits<double>::min()});
  UniformGrid grid(radius);
  for (const int i : counted) grid.insert(i, points[static_cast<std::size_t>(i)]);
  for (const int a : counted) {
    const Eigen::Vector3d& p = points[static_cast<std::size_t>(a)];
    bool close = false;
    grid.for_each_near(p, [&](int b) {
      close = close || (b > a && (p - points[static_cast<std::size_t>(b)]).norm() < distance_m);
    });
    if (close) return true;
  }
  return false;
}

std::vector<ClosestPair> closest_pair_per_tick(const RunRecord& record,
                                               const AgentCounted& counted) {
  std::vector<ClosestPair> out(static_cast<std::size_t>(record.tick_count()),
                               ClosestPair{kInfinity});
  const auto agents = static_cast<std::size_t>(record.agent_count());
  std::vector<Eigen::Vector3d> points(agents);
  std::vector<int> ids;
  ClosestPair last{kInfinity};
  for (int t = 0; t < record.tick_count(); ++t) {
    ids.clear();
    for (int a = 0; a < record.agent_count(); ++a) {
      points[static_cast<std::size_t>(a)] = record.positions_m[static_cast<std::size_t>(a)][static_cast<std::size_t>(t)];
      if (!counted || counted(a, t)) ids.push_back(a);
    }
    out[static_cast<std::size_t>(t)] = last = closest_pair_of(points, ids, last);
  }
  return out;
}

ClosestApproach closest_pair(const RunRecord& record, const AgentCounted& counted) {
  ClosestApproach best{kInfinity, std::numeric_limits<double>::quiet_NaN()};
  const auto per_tick = closest_pair_per_tick(record, counted);
  for (int t = 0; t < record.tick_count(); ++t) {
    const ClosestPair& pair = per_tick[static_cast<std::size_t>(t)];
    if (pair.distance_m < best.distance_m) {
      best = {pair.distance_m, record.times_s[t], t, pair.agent_a, pair.agent_b};
    }
  }
  return best;
}

}  // namespace skein
