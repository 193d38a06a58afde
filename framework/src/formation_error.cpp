#include "skein/framework/metrics/formation_error.hpp"

#include <algorithm>
#include <string>

#include "skein/framework/error.hpp"

namespace skein {

FormationError formation_error(const RunRecord& record, std::vector<int> members,
                               const SlotFunction& slot) {
  for (const int a : members) {
    if (a < 0 || a >= record.agent_count()) {
      throw Error("formation error: member " + std::to_string(a) + " is not an agent of the run (" +
                  std::to_string(record.agent_count()) + " agents)");
    }
  }
  FormationError out;
  out.members = std::move(members);
  const auto ticks = static_cast<std::size_t>(record.tick_count());
  out.per_tick.resize(ticks);
  out.summed.assign(ticks, 0.0);
  out.largest.assign(ticks, 0.0);
  for (int t = 0; t < record.tick_count(); ++t) {
    const auto i = static_cast<std::size_t>(t);
    for (const int a : out.members) {
      const double e = (record.positions_m[a][t] - slot(record, a, t)).norm();
      out.per_tick[i].push_back(e);
      out.summed[i] += e;
      out.largest[i] = std::max(out.largest[i], e);
    }
  }
  return out;
}

FormationSummary summarise(const FormationError& error, const RunRecord& record, double threshold_m,
                           FormationMeasure measure, Bound bound) {
  FormationSummary out;
  if (error.summed.empty()) {
    out.formed_at_s = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  out.initial_summed_m = error.summed.front();
  out.final_summed_m = error.summed.back();
  out.final_largest_m = error.largest.back();
  const std::vector<double>& series =
      measure == FormationMeasure::summed ? error.summed : error.largest;
  SettledWindow window;
  window.bound = bound;
  out.formed_at_s = settled_since_s(
      record.times_s, [&](int t) { return series[static_cast<std::size_t>(t)]; }, threshold_m,
      window);
  return out;
}

}  // namespace skein
