#include "skein/framework/closest_pair.hpp"

#include <limits>

namespace skein {

std::vector<ClosestPair> closest_pair_per_tick(const RunRecord& record,
                                               const AgentCounted& counted) {
  const auto in = [&](int agent, int tick) { return !counted || counted(agent, tick); };
  std::vector<ClosestPair> out(static_cast<std::size_t>(record.tick_count()),
                               ClosestPair{std::numeric_limits<double>::infinity()});
  for (int t = 0; t < record.tick_count(); ++t) {
    ClosestPair& best = out[static_cast<std::size_t>(t)];
    for (int a = 0; a < record.agent_count(); ++a) {
      if (!in(a, t)) continue;
      for (int b = a + 1; b < record.agent_count(); ++b) {
        if (!in(b, t)) continue;
        const double d = (record.positions_m[a][t] - record.positions_m[b][t]).norm();
        if (d < best.distance_m) best = {d, a, b};
      }
    }
  }
  return out;
}

ClosestApproach closest_pair(const RunRecord& record, const AgentCounted& counted) {
  ClosestApproach best{std::numeric_limits<double>::infinity(),
                       std::numeric_limits<double>::quiet_NaN()};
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
