#pragma once
// The closest-pair metric of a finished run: at each recorded tick the smallest
// distance between any two agents' positions, and over the run the smallest of those,
// with when and between whom.
//
//   d(t) = min_{a < b, both counted at t} |p_a(t) - p_b(t)|,   d_min = min_t d(t)
//
// `counted` leaves agents out while they do not take part (on a runway, not yet
// launched); empty counts everyone. min_separation (run_record.hpp) is the unfiltered
// summary.
//
// Each tick's pair comes from a uniform grid (uniform_grid.hpp) whose cells are as wide
// as an upper bound on the closest distance, so a tick costs O(n) for spread-out
// vehicles instead of the all-pairs O(n^2), with the same result: the same distance and,
// on ties, the first pair in (a, b) order. Non-finite positions are in no pair.
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "skein/framework/loop/run_record.hpp"

namespace skein {

// Whether agent `agent` takes part at tick `tick`.
using AgentCounted = std::function<bool(int agent, int tick)>;

struct ClosestPair {
  double distance_m;  // +inf when no two agents were counted
  int agent_a = -1;   // agent_a < agent_b; -1 when none
  int agent_b = -1;
};

// The closest pair among points[ids] (ids index `points`; agent_a < agent_b are such
// indices). `hint`, a pair of ids likely to be close (the last tick's closest), only
// makes the search faster.
ClosestPair closest_pair_of(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& ids,
                            const ClosestPair& hint = ClosestPair{0.0});

// Whether two of points[ids] are closer than distance_m (strictly).
bool any_pair_closer_than(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& ids,
                          double distance_m);

// One entry per recorded tick.
std::vector<ClosestPair> closest_pair_per_tick(const RunRecord& record,
                                               const AgentCounted& counted = {});

struct ClosestApproach {
  double distance_m;  // +inf when no two agents were ever counted
  double time_s;      // NaN then
  int tick = -1;
  int agent_a = -1;
  int agent_b = -1;
};
// The first tick at which the smallest distance occurred.
ClosestApproach closest_pair(const RunRecord& record, const AgentCounted& counted = {});

}  // namespace skein
