#include "formation_metrics.hpp"

#include <limits>
#include <numeric>
#include <string>

#include <skein/framework/metrics/closest_pair.hpp>
#include <skein/framework/error.hpp>
#include <skein/framework/metrics/formation_error.hpp>

namespace unicycle {

namespace {

// e_i(t) for every robot, from the core's formation-error metric: the slots move with the
// reference point.
skein::FormationError slot_errors(const skein::RunRecord& record, const FormationConfig& config) {
  std::vector<int> robots(static_cast<std::size_t>(record.agent_count()));
  std::iota(robots.begin(), robots.end(), 0);
  return skein::formation_error(
      record, robots, [&config](const skein::RunRecord& r, int robot, int tick) {
        const Eigen::Vector2d slot = config.slot_m(robot, r.times_s[tick]);
        return Eigen::Vector3d(slot.x(), slot.y(), 0.0);
      });
}

}  // namespace

std::vector<skein::Metric> formation_metrics(const skein::RunRecord& record,
                                             const FormationConfig& config) {
  const skein::FormationSummary formation =
      skein::summarise(slot_errors(record, config), record, config.formed_tolerance_m,
                       skein::FormationMeasure::largest);
  return {
      {"final_max_slot_error_m", formation.final_largest_m,
       "largest distance of a robot to its slot at the end"},
      {"formed_at_s", formation.formed_at_s,
       "first time from which every robot stays within formed_tolerance_m of its slot (null: "
       "never)"},
      {"min_separation_m", skein::closest_pair(record).distance_m,
       "smallest distance between any two robots over the run"},
      {"ticks_below_separation",
       static_cast<double>(skein::ticks_closer_than(record, config.separation_m)),
       "recorded ticks with a pair closer than separation_m"},
  };
}

std::vector<skein::HeadlineResult> formation_headline(const std::vector<skein::Metric>& metrics,
                                                      const FormationConfig& config) {
  const auto value = [&metrics](const std::string& name) {
    for (const skein::Metric& metric : metrics) {
      if (metric.name == name) return metric.value;
    }
    return std::numeric_limits<double>::quiet_NaN();
  };
  const std::string tolerance = skein::number_text(config.formed_tolerance_m) + " m";
  const std::string separation = skein::number_text(config.separation_m) + " m";
  return {
      {.label = "formation formed at",
       .value = value("formed_at_s"),
       .unit = "s",
       .if_null = "never",
       .note = "every robot within " + tolerance + " of its slot from then on",
       .metric = "formed_at_s"},
      {.label = "largest slot error at the end",
       .value = value("final_max_slot_error_m"),
       .unit = "m",
       .digits = 2,
       .metric = "final_max_slot_error_m"},
      {.label = "closest pair",
       .value = value("min_separation_m"),
       .unit = "m",
       .digits = 2,
       .note = "the robots are to keep " + separation + " apart",
       .metric = "min_separation_m"},
  };
}

skein::MetricTable formation_step_metrics(const skein::RunRecord& record,
                                          const FormationConfig& config) {
  skein::MetricTable table{{"time_s", "max_slot_error_m", "min_separation_m"}, {}};
  const skein::FormationError error = slot_errors(record, config);
  const std::vector<skein::ClosestPair> closest = skein::closest_pair_per_tick(record);
  for (int t = 0; t < record.tick_count(); ++t) {
    table.rows.push_back({record.times_s[t], error.largest[t], closest[t].distance_m});
  }
  return table;
}

}  // namespace unicycle
