#include "assembly_metrics.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "common_metrics.hpp"
#include "skein/formation/circle_guidance.hpp"
#include "skein/formation/fixed_wing.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/metrics/settled_time.hpp"

namespace skein::formation {

namespace {

// The largest minus the smallest of `errors` over the last kSpreadWindowS of the run:
// large for an oscillation, small once settled.
double spread_at_the_end(const RunRecord& record, const std::vector<double>& errors) {
  double low = std::numeric_limits<double>::infinity();
  double high = 0.0;
  for (int t = 0; t < record.tick_count(); ++t) {
    if (record.times_s[t] >= record.times_s.back() - kSpreadWindowS) {
      low = std::min(low, errors[t]);
      high = std::max(high, errors[t]);
    }
  }
  return high - low;
}

// Ticks at which vehicle `agent`'s adaptive lambda interval was empty.
int empty_lambda_ticks(const RunRecord& record, int agent, const CircleGuidanceSettings& g) {
  int empty_ticks = 0;
  for (int t = 0; t < record.tick_count(); ++t) {
    const double speed = record.states[agent][t][FixedWing::speed];
    if (lambda_interval(speed, g.period_s, g.orbit.radius_m, g.tolerance).empty()) {
      ++empty_ticks;
    }
  }
  return empty_ticks;
}

}  // namespace

std::vector<Metric> assembly_metrics(const Assembly& assembly, const Config& config,
                                     const RunRecord& record) {
  const CircleGuidanceSettings& g = assembly.guidance;
  const auto errors = tracking_errors(record, g.orbit);
  const std::string spread_window = number_text(kSpreadWindowS) + "s";
  std::vector<Metric> out;
  const int ticks = record.tick_count();
  for (int a = 0; a < record.agent_count(); ++a) {
    const std::string& name = record.agents[a].name;
    const auto& e = errors[a];
    // Converged: below the tolerance from some time on, to the end of the run.
    const double converged_s = settled_since_s(
        record.times_s, [&](int t) { return e[t]; }, g.tolerance);
    const double spread = ticks ? spread_at_the_end(record, e) : 0.0;
    out.push_back({"circle_converged_time_s." + name, converged_s,
                   "first time from which the tracking error stays below the tolerance "
                   "(null: never)"});
    out.push_back({"tracking_error_final." + name, ticks ? e.back() : 0.0,
                   "|distance to the centre - R| / R at the end"});
    out.push_back({"tracking_error_spread_last_" + spread_window + "." + name, spread,
                   "largest minus smallest tracking error over the last " +
                       number_text(kSpreadWindowS) + " s (oscillation)"});
    out.push_back({"lambda_interval_empty_ticks." + name,
                   static_cast<double>(empty_lambda_ticks(record, a, g)),
                   "ticks at which the adaptive lambda interval was empty (lower bound used)"});
  }
  add_lowest_airborne(config, record, out);
  return out;
}

MetricTable assembly_step_metrics(const Assembly& assembly, const RunRecord& record) {
  MetricTable table;
  table.columns = {"time_s"};
  for (const auto& agent : record.agents) table.columns.push_back("tracking_error." + agent.name);
  const auto errors = tracking_errors(record, assembly.guidance.orbit);
  for (int t = 0; t < record.tick_count(); ++t) {
    std::vector<double> row{record.times_s[t]};
    for (const auto& e : errors) row.push_back(e[t]);
    table.rows.push_back(std::move(row));
  }
  return table;
}

}  // namespace skein::formation
