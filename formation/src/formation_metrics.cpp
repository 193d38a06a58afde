#include "formation_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <variant>

#include "assembly_metrics.hpp"
#include "common_metrics.hpp"
#include "formation_keys.hpp"
#include "mission_metrics.hpp"
#include "skein/formation/fixed_wing.hpp"
#include "skein/formation/formation_geometry.hpp"
#include "skein/framework/metrics/closest_pair.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/metrics/formation_error.hpp"
#include "takeover_report.hpp"

namespace skein::formation {

namespace {

// Distance of every wing to its slot around the leader's actual state, per tick.
FormationError wing_errors(const Config& config, const RunRecord& record) {
  std::vector<int> wings;
  for (int w = 1; w < record.agent_count(); ++w) wings.push_back(w);
  return formation_error(record, std::move(wings), [&config](const RunRecord& r, int w, int t) {
    return slot_position(r.positions_m[0][t], r.states[0][t][FixedWing::heading],
                         config.wing_slots_m[static_cast<std::size_t>(w - 1)]);
  });
}

// Per tick, the closest pair (+inf: none); in a mission, the closest pair of airborne
// vehicles.
std::vector<ClosestPair> closest_pairs(const Config& config, const RunRecord& record) {
  return config.mission() ? airborne_closest_pairs(record) : closest_pair_per_tick(record);
}

void add_formation_error(const Config& config, const RunRecord& record,
                         const FormationError& errors, std::vector<Metric>& out) {
  const FormationSummary summary = summarise(errors, record, config.formation_threshold_m);
  out.push_back({"initial_summed_error_m", summary.initial_summed_m,
                 "sum of wing-to-slot distances at t = 0"});
  out.push_back(
      {"formation_time_s", summary.formed_at_s,
       "first time from which the summed wing error stays below formation_threshold_m (Fig. 11)"});
  out.push_back({"final_summed_error_m", summary.final_summed_m, "summed wing error at the end"});
  out.push_back({"final_max_wing_error_m", summary.final_largest_m,
                 "largest wing-to-slot distance at the end"});
}

void add_separation(const Config& config, const RunRecord& record, std::vector<Metric>& out) {
  const double d = config.collision_radius_m;
  double min_separation_m = std::numeric_limits<double>::infinity();
  int below_2d = 0;
  int below_d = 0;
  for (const ClosestPair& pair : closest_pairs(config, record)) {
    const double c = pair.distance_m;
    min_separation_m = std::min(min_separation_m, c);
    below_2d += c < 2.0 * d ? 1 : 0;
    below_d += c < d ? 1 : 0;
  }
  // A mission's vehicles share the runway: only pairs in the air count.
  const std::string pairs = config.mission() ? "airborne pair" : "pair";
  // No pair at all (one vehicle, or none airborne yet): not reached, not +inf.
  out.push_back({"min_separation_m",
                 std::isfinite(min_separation_m) ? min_separation_m
                                                 : std::numeric_limits<double>::quiet_NaN(),
                 "closest approach of any " + pairs});
  out.push_back({"ticks_below_2D", static_cast<double>(below_2d),
                 "recorded ticks with an " + pairs + " closer than 2D"});
  out.push_back({"ticks_below_D", static_cast<double>(below_d),
                 "recorded ticks with an " + pairs + " closer than D"});
}

// Eq. 3-10 has no arrival behaviour: past the destination the leader turns back to it
// and may climb (altitude is free). Runs should end before this time.
void add_leader_arrival(const Config& config, const RunRecord& record, std::vector<Metric>& out) {
  const int ticks = record.tick_count();
  double arrival_s = std::numeric_limits<double>::quiet_NaN();
  for (int t = 0; t < ticks && std::isnan(arrival_s); ++t) {
    if ((record.positions_m[0][t].head<2>() - config.destination_m).norm() < kArrivalRadiusM) {
      arrival_s = record.times_s[t];
    }
  }
  out.push_back({"leader_arrival_time_s", arrival_s,
                 "first time the leader is within " + number_text(kArrivalRadiusM) +
                     " m of the destination (null: never)"});
  if (ticks == 0) return;
  const Track::View leader = record.states[0].back();
  const Eigen::Vector2d to_go = config.destination_m - leader.head<2>();
  out.push_back({"leader_distance_to_destination_m", to_go.norm(), "at the end"});
  out.push_back(
      {"leader_heading_error_deg",
       std::abs(wrap_angle(leader[FixedWing::heading] - std::atan2(to_go.y(), to_go.x()))) /
           kDegree,
       "leader heading against the bearing to the destination, at the end"});
}

void add_path_lengths(const RunRecord& record, std::vector<Metric>& out) {
  for (int a = 0; a < record.agent_count(); ++a) {
    double length = 0.0;
    for (int t = 1; t < record.tick_count(); ++t)
      length += (record.positions_m[a][t] - record.positions_m[a][t - 1]).norm();
    out.push_back({"path_length_m." + record.agents[a].name, length, "distance flown"});
  }
}

// A run that flies DMPC: from the start, or after a mission's assembly.
std::vector<Metric> dmpc_metrics(const Config& config, const RunRecord& record) {
  const auto errors = wing_errors(config, record);
  std::vector<Metric> out;
  add_formation_error(config, record, errors, out);
  add_separation(config, record, out);
  add_lowest_airborne(config, record, out);
  add_takeover_metrics(config, record, out);
  add_leader_arrival(config, record, out);
  add_path_lengths(record, out);
  if (const MissionSettings* mission = config.mission()) {
    const auto more = mission_metrics(*mission, record, errors);
    out.insert(out.end(), more.begin(), more.end());
  }
  return out;
}

MetricTable dmpc_step_metrics(const Config& config, const RunRecord& record) {
  const MissionSettings* mission = config.mission();
  MetricTable table;
  table.columns = {"time_s", "summed_error_m", "max_wing_error_m", "min_separation_m"};
  for (int w = 1; w < record.agent_count(); ++w)
    table.columns.push_back("error_m." + record.agents[w].name);
  // A mission adds Fig. 8's wing-to-leader distances and, on the orbit, Fig. 7's errors.
  const bool on_orbit = mission && mission->assembly == AssemblyMode::circle;
  if (mission) {
    for (int w = 1; w < record.agent_count(); ++w)
      table.columns.push_back("distance_to_leader_m." + record.agents[w].name);
  }
  if (on_orbit) {
    for (const auto& agent : record.agents) table.columns.push_back("tracking_error." + agent.name);
  }
  const auto errors = wing_errors(config, record);
  const auto closest = closest_pairs(config, record);
  const auto tracking =
      on_orbit ? tracking_errors(record, mission->guidance.orbit) : decltype(errors.per_tick){};
  for (int t = 0; t < record.tick_count(); ++t) {
    const auto i = static_cast<std::size_t>(t);
    std::vector<double> row{record.times_s[t], errors.summed[i], errors.largest[i],
                            closest[i].distance_m};
    row.insert(row.end(), errors.per_tick[i].begin(), errors.per_tick[i].end());
    if (mission) {
      for (int w = 1; w < record.agent_count(); ++w)
        row.push_back((record.positions_m[w][t] - record.positions_m[0][t]).norm());
    }
    for (const auto& e : tracking) row.push_back(e[t]);
    table.rows.push_back(std::move(row));
  }
  return table;
}

}  // namespace

std::vector<Metric> formation_metrics(const Config& config, const RunRecord& record) {
  if (const auto* assembly = std::get_if<Assembly>(&config.phase)) {
    return assembly_metrics(*assembly, config, record);
  }
  return dmpc_metrics(config, record);
}

MetricTable formation_step_metrics(const Config& config, const RunRecord& record) {
  if (const auto* assembly = std::get_if<Assembly>(&config.phase)) {
    return assembly_step_metrics(*assembly, record);
  }
  return dmpc_step_metrics(config, record);
}

}  // namespace skein::formation
