#include "common_metrics.hpp"

#include <limits>

namespace skein::formation {

namespace {

// The lowest altitude of any airborne vehicle over the run. A vehicle is airborne from
// the first recorded tick at which it is at or above its floor h_min: at t = 0 for
// vehicles that start in flight (make_config refuses a start below the floor), after
// take-off and the climb through h_min in a mission. A vehicle that never reaches its
// floor (still on the runway) never counts.
struct LowestAirborne {
  double altitude_m = std::numeric_limits<double>::quiet_NaN();
  double time_s = std::numeric_limits<double>::quiet_NaN();
  int agent = -1;
  int ticks_below_floor = 0;  // ticks with an airborne vehicle below its floor
};

LowestAirborne lowest_airborne(const Config& config, const RunRecord& record) {
  LowestAirborne out;
  std::vector<bool> airborne(static_cast<std::size_t>(record.agent_count()), false);
  for (int t = 0; t < record.tick_count(); ++t) {
    bool below = false;
    for (int a = 0; a < record.agent_count(); ++a) {
      const auto i = static_cast<std::size_t>(a);
      const double h = record.positions_m[i][t].z();
      const double floor = config.floor_m(i);
      if (!airborne[i] && h >= floor) airborne[i] = true;
      if (!airborne[i]) continue;
      below = below || h < floor;
      if (out.agent < 0 || h < out.altitude_m) {
        out.altitude_m = h;
        out.time_s = record.times_s[static_cast<std::size_t>(t)];
        out.agent = a;
      }
    }
    out.ticks_below_floor += below ? 1 : 0;
  }
  return out;
}

}  // namespace

void add_lowest_airborne(const Config& config, const RunRecord& record, std::vector<Metric>& out) {
  const LowestAirborne low = lowest_airborne(config, record);
  out.push_back({"lowest_airborne_altitude_m", low.altitude_m,
                 "least altitude of any vehicle once airborne, i.e. from its first tick at or "
                 "above min_altitude_m (null: none airborne)"});
  out.push_back({"lowest_airborne_time_s", low.time_s, "when it happened"});
  out.push_back(
      {"lowest_airborne_agent",
       low.agent < 0 ? std::numeric_limits<double>::quiet_NaN() : static_cast<double>(low.agent),
       "which vehicle: its index in the agents list (0: the leader)"});
  out.push_back({"ticks_below_floor", static_cast<double>(low.ticks_below_floor),
                 "recorded ticks with an airborne vehicle below min_altitude_m"});
}

std::vector<std::vector<double>> tracking_errors(const RunRecord& record, const Orbit& orbit) {
  std::vector<std::vector<double>> errors(record.agent_count());
  for (int a = 0; a < record.agent_count(); ++a) {
    for (int t = 0; t < record.tick_count(); ++t) {
      errors[a].push_back(tracking_error(record.positions_m[a][t], orbit));
    }
  }
  return errors;
}

}  // namespace skein::formation
