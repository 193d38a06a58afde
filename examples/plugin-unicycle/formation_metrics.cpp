#include "formation_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace unicycle {

namespace {

// E(t): the largest slot error at each tick.
std::vector<double> max_slot_error_m(const skein::RunRecord& record,
                                     const FormationConfig& config) {
  std::vector<double> largest(static_cast<std::size_t>(record.tick_count()), 0.0);
  for (int t = 0; t < record.tick_count(); ++t) {
    for (int i = 0; i < record.agent_count(); ++i) {
      const Eigen::Vector2d position = record.positions_m[i][t].head<2>();
      largest[t] = std::max(largest[t], (position - config.slot_m(i, record.times_s[t])).norm());
    }
  }
  return largest;
}

// The smallest distance between two robots at tick t (+inf with fewer than two).
double closest_pair_m(const skein::RunRecord& record, int t) {
  double closest = std::numeric_limits<double>::infinity();
  for (int a = 0; a < record.agent_count(); ++a) {
    for (int b = a + 1; b < record.agent_count(); ++b) {
      closest = std::min(closest, (record.positions_m[a][t] - record.positions_m[b][t]).norm());
    }
  }
  return closest;
}

}  // namespace

std::vector<skein::Metric> formation_metrics(const skein::RunRecord& record,
                                             const FormationConfig& config) {
  const std::vector<double> error = max_slot_error_m(record, config);
  double formed_at_s = std::numeric_limits<double>::quiet_NaN();
  for (int t = record.tick_count() - 1; t >= 0 && error[t] < config.formed_tolerance_m; --t) {
    formed_at_s = record.times_s[t];
  }
  return {
      {"final_max_slot_error_m", error.empty() ? 0.0 : error.back(),
       "largest distance of a robot to its slot at the end"},
      {"formed_at_s", formed_at_s,
       "first time from which every robot stays within formed_tolerance_m of its slot (null: "
       "never)"},
      {"closest_pair_m", skein::min_separation(record).min_distance_m,
       "smallest distance between any two robots over the run"},
      {"ticks_below_separation",
       static_cast<double>(skein::ticks_closer_than(record, config.separation_m)),
       "recorded ticks with a pair closer than separation_m"},
  };
}

skein::MetricTable formation_step_metrics(const skein::RunRecord& record,
                                          const FormationConfig& config) {
  skein::MetricTable table{{"time_s", "max_slot_error_m", "closest_pair_m"}, {}};
  const std::vector<double> error = max_slot_error_m(record, config);
  for (int t = 0; t < record.tick_count(); ++t) {
    table.rows.push_back({record.times_s[t], error[t], closest_pair_m(record, t)});
  }
  return table;
}

}  // namespace unicycle
