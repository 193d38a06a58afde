#include "formation_metrics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "formation_keys.hpp"
#include "skein/formation/circle_guidance.hpp"
#include "skein/formation/fixed_wing.hpp"
#include "skein/formation/formation_geometry.hpp"
#include "skein/formation/mission.hpp"
#include "skein/framework/metrics/closest_pair.hpp"
#include "skein/framework/metrics/formation_error.hpp"
#include "skein/framework/metrics/settled_time.hpp"
#include "takeover_report.hpp"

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

class Metrics {
 public:
  explicit Metrics(const Config& config)
      : config_(config), mission_(config.mission ? &*config.mission : nullptr) {}

  // Distance of every wing to its slot around the leader's actual state, per tick.
  FormationError wing_errors(const RunRecord& record) const {
    std::vector<int> wings;
    for (int w = 1; w < record.agent_count(); ++w) wings.push_back(w);
    return formation_error(record, std::move(wings), [this](const RunRecord& r, int w, int t) {
      return slot_position(r.positions_m[0][t], r.states[0][t][FixedWing::heading],
                           config_.wing_slots_m[static_cast<std::size_t>(w - 1)]);
    });
  }

  std::vector<Metric> metrics(const RunRecord& record) const {
    if (config_.assembly) return assembly_metrics(record);
    const auto errors = wing_errors(record);
    const int ticks = record.tick_count();
    const FormationSummary summary = summarise(errors, record, config_.formation_threshold_m);
    const double d = config_.collision_radius_m;
    const auto closest = closest_pairs(record);
    double min_separation_m = std::numeric_limits<double>::infinity();
    int below_2d = 0;
    int below_d = 0;
    for (const ClosestPair& pair : closest) {
      const double c = pair.distance_m;
      min_separation_m = std::min(min_separation_m, c);
      below_2d += c < 2.0 * d ? 1 : 0;
      below_d += c < d ? 1 : 0;
    }
    // A mission's vehicles share the runway: only pairs in the air count.
    const std::string pairs = mission_ ? "airborne pair" : "pair";
    std::vector<Metric> out{
        {"initial_summed_error_m", summary.initial_summed_m,
         "sum of wing-to-slot distances at t = 0"},
        {"formation_time_s", summary.formed_at_s,
         "first time from which the summed wing error stays below formation_threshold_m (Fig. 11)"},
        {"final_summed_error_m", summary.final_summed_m, "summed wing error at the end"},
        {"final_max_wing_error_m", summary.final_largest_m,
         "largest wing-to-slot distance at the end"},
        // No pair at all (one vehicle, or none airborne yet): not reached, not +inf.
        {"min_separation_m",
         std::isfinite(min_separation_m) ? min_separation_m
                                         : std::numeric_limits<double>::quiet_NaN(),
         "closest approach of any " + pairs},
        {"ticks_below_2D", static_cast<double>(below_2d),
         "recorded ticks with an " + pairs + " closer than 2D"},
        {"ticks_below_D", static_cast<double>(below_d),
         "recorded ticks with an " + pairs + " closer than D"},
    };
    add_lowest_airborne(config_, record, out);
    add_takeover_metrics(config_, record, out);
    // Eq. 3-10 has no arrival behaviour: past the destination the leader turns back to it
    // and may climb (altitude is free). Runs should end before this time.
    double arrival_s = std::numeric_limits<double>::quiet_NaN();
    for (int t = 0; t < ticks && std::isnan(arrival_s); ++t) {
      if ((record.positions_m[0][t].head<2>() - config_.destination_m).norm() < 100.0) {
        arrival_s = record.times_s[t];
      }
    }
    out.push_back({"leader_arrival_time_s", arrival_s,
                   "first time the leader is within 100 m of the destination (null: never)"});
    if (ticks > 0) {
      const Track::View leader = record.states[0].back();
      const Eigen::Vector2d to_go = config_.destination_m - leader.head<2>();
      out.push_back({"leader_distance_to_destination_m", to_go.norm(), "at the end"});
      out.push_back(
          {"leader_heading_error_deg",
           std::abs(wrap_angle(leader[FixedWing::heading] - std::atan2(to_go.y(), to_go.x()))) /
               kDegree,
           "leader heading against the bearing to the destination, at the end"});
    }
    for (int a = 0; a < record.agent_count(); ++a) {
      double length = 0.0;
      for (int t = 1; t < ticks; ++t)
        length += (record.positions_m[a][t] - record.positions_m[a][t - 1]).norm();
      out.push_back({"path_length_m." + record.agents[a].name, length, "distance flown"});
    }
    if (mission_) {
      const auto more = mission_metrics(record, errors);
      out.insert(out.end(), more.begin(), more.end());
    }
    return out;
  }

  MetricTable step_metrics(const RunRecord& record) const {
    if (config_.assembly) return assembly_step_metrics(record);
    MetricTable table;
    table.columns = {"time_s", "summed_error_m", "max_wing_error_m", "min_separation_m"};
    for (int w = 1; w < record.agent_count(); ++w)
      table.columns.push_back("error_m." + record.agents[w].name);
    // A mission adds Fig. 8's wing-to-leader distances and, on the orbit, Fig. 7's errors.
    const bool on_orbit = mission_ && mission_->assembly == AssemblyMode::circle;
    if (mission_) {
      for (int w = 1; w < record.agent_count(); ++w)
        table.columns.push_back("distance_to_leader_m." + record.agents[w].name);
    }
    if (on_orbit) {
      for (const auto& agent : record.agents)
        table.columns.push_back("tracking_error." + agent.name);
    }
    const auto errors = wing_errors(record);
    const auto closest = closest_pairs(record);
    const auto tracking =
        on_orbit ? tracking_errors(record, mission_->guidance.orbit) : decltype(errors.per_tick){};
    for (int t = 0; t < record.tick_count(); ++t) {
      const auto i = static_cast<std::size_t>(t);
      std::vector<double> row{record.times_s[t], errors.summed[i], errors.largest[i],
                              closest[i].distance_m};
      row.insert(row.end(), errors.per_tick[i].begin(), errors.per_tick[i].end());
      if (mission_) {
        for (int w = 1; w < record.agent_count(); ++w)
          row.push_back((record.positions_m[w][t] - record.positions_m[0][t]).norm());
      }
      for (const auto& e : tracking) row.push_back(e[t]);
      table.rows.push_back(std::move(row));
    }
    return table;
  }

 private:
  // Circle tracking (Fig. 2, Fig. 7): |distance to the centre - R| / R per vehicle.
  static std::vector<std::vector<double>> tracking_errors(const RunRecord& record,
                                                          const Orbit& orbit) {
    std::vector<std::vector<double>> errors(record.agent_count());
    for (int a = 0; a < record.agent_count(); ++a) {
      for (int t = 0; t < record.tick_count(); ++t) {
        errors[a].push_back(tracking_error(record.positions_m[a][t], orbit));
      }
    }
    return errors;
  }

  static constexpr int kPhases = static_cast<int>(MissionPhase::cruise) + 1;
  using PhaseEntries = std::array<double, kPhases>;

  // When each agent entered each mission phase (NaN: never), from its phase events.
  static std::vector<PhaseEntries> phase_entries(const RunRecord& record) {
    PhaseEntries never;
    never.fill(std::numeric_limits<double>::quiet_NaN());
    std::vector<PhaseEntries> out(record.agent_count(), never);
    for (const auto& d : record.decisions) {
      for (const auto& e : d.events) {
        for (int p = 0; p < kPhases; ++p) {
          double& entered = out[static_cast<std::size_t>(d.agent_id)][p];
          if (e == phase_event(static_cast<MissionPhase>(p)) && std::isnan(entered)) {
            entered = d.time_s;
          }
        }
      }
    }
    return out;
  }
  static double entered(const PhaseEntries& entries, MissionPhase phase) {
    return entries[static_cast<std::size_t>(phase)];
  }
  // Rotation: the vehicle leaves the runway for the orbit or the climb-out.
  static double airborne_s(const PhaseEntries& entries) {
    const double circle = entered(entries, MissionPhase::circle);
    return std::isnan(circle) ? entered(entries, MissionPhase::climb) : circle;
  }

  // Per tick, the closest pair (+inf: none); in a mission, the closest pair of airborne
  // vehicles.
  std::vector<ClosestPair> closest_pairs(const RunRecord& record) const {
    if (!mission_) return closest_pair_per_tick(record);
    std::vector<double> airborne(record.agent_count());
    const auto entries = phase_entries(record);
    for (int a = 0; a < record.agent_count(); ++a) {
      const double from = airborne_s(entries[a]);
      airborne[a] = std::isnan(from) ? std::numeric_limits<double>::infinity() : from;
    }
    return closest_pair_per_tick(record, [&](int agent, int tick) {
      return !(record.times_s[static_cast<std::size_t>(tick)] <
               airborne[static_cast<std::size_t>(agent)]);
    });
  }

  // Table 3, Figs. 7 and 8 (mission.hpp; docs/formation.md has the definitions).
  std::vector<Metric> mission_metrics(const RunRecord& record,
                                      const FormationError& wing_errors) const {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    const MissionSettings& m = *mission_;
    const int ticks = record.tick_count();
    const auto entries = phase_entries(record);
    std::vector<Metric> out;

    // Stable: every wing within tolerance of its slot for hold_s without a break.
    double stable_s = nan;
    int stable_tick = -1;
    for (int t = 0, start = -1; t < ticks && stable_tick < 0; ++t) {
      if (!(wing_errors.largest[static_cast<std::size_t>(t)] < m.stable.tolerance_m)) {
        start = -1;
        continue;
      }
      if (start < 0) start = t;
      if (record.times_s[t] - record.times_s[start] >= m.stable.hold_s - 1e-9) stable_tick = start;
    }
    double stable_distance_m = nan;
    if (stable_tick >= 0) {
      stable_s = record.times_s[stable_tick];
      stable_distance_m =
          (record.positions_m[0][stable_tick] - record.positions_m[0][0]).head<2>().norm();
    }
    out.push_back({"stable_time_s", stable_s,
                   "first time from which every wing stays within stable_tolerance_m of its slot "
                   "for stable_hold_s (Table 3; null: never)"});
    out.push_back({"stable_distance_m", stable_distance_m,
                   "the leader's horizontal distance from its take-off point at stable_time_s "
                   "(Table 3)"});
    // Holding it: once stable, does every wing stay within the tolerance to the end?
    double held_largest_m = nan;
    int ticks_out = 0;
    if (stable_tick >= 0) {
      held_largest_m = 0.0;
      for (int t = stable_tick; t < ticks; ++t) {
        const double largest = wing_errors.largest[static_cast<std::size_t>(t)];
        held_largest_m = std::max(held_largest_m, largest);
        if (!(largest < m.stable.tolerance_m)) ++ticks_out;
      }
    }
    out.push_back({"max_wing_error_after_stable_m", held_largest_m,
                   "largest wing-to-slot distance from stable_time_s to the end (null: never "
                   "stable)"});
    out.push_back({"ticks_out_of_tolerance_after_stable", stable_tick >= 0 ? ticks_out : nan,
                   "ticks from stable_time_s on with a wing stable_tolerance_m or more from its "
                   "slot (null: never stable)"});

    double assembly_end_s = 0.0;
    for (const auto& e : entries) {
      const double handed_over_s = entered(e, MissionPhase::reconfigure);
      assembly_end_s = std::isnan(handed_over_s) ? nan : std::max(assembly_end_s, handed_over_s);
      if (std::isnan(assembly_end_s)) break;
    }
    out.push_back({"assembly_end_time_s", assembly_end_s,
                   m.assembly == AssemblyMode::circle
                       ? "when the formation left the orbit for DMPC (null: never)"
                       : "when the last vehicle handed over to DMPC (null: never)"});
    out.push_back({"cruise_time_s", entered(entries[0], MissionPhase::cruise),
                   "when the leader saw the formation stable and began to cruise (null: never)"});

    // Fig. 8: wing-to-leader distances once every vehicle has departed, until stable.
    double last_departure_s = 0.0;
    for (const auto& member : m.fleet)
      last_departure_s = std::max(last_departure_s, member.departure_s);
    const double until_s = std::isnan(stable_s) ? record.times_s.back() : stable_s;
    const double assembled_s = std::isnan(assembly_end_s) ? until_s : assembly_end_s;
    double farthest_m = 0.0;
    double farthest_at_s = nan;
    double farthest_assembling_m = 0.0;
    for (int w = 1; w < record.agent_count(); ++w) {
      double wing_farthest_m = 0.0;
      for (int t = 0; t < ticks; ++t) {
        if (record.times_s[t] < last_departure_s || record.times_s[t] > until_s) continue;
        const double distance = (record.positions_m[w][t] - record.positions_m[0][t]).norm();
        wing_farthest_m = std::max(wing_farthest_m, distance);
        if (record.times_s[t] <= assembled_s) {
          farthest_assembling_m = std::max(farthest_assembling_m, distance);
        }
        if (distance > farthest_m) {
          farthest_m = distance;
          farthest_at_s = record.times_s[t];
        }
      }
      out.push_back({"max_distance_to_leader_m." + record.agents[w].name, wing_farthest_m,
                     "largest distance to the leader from the last departure to stable_time_s"});
    }
    out.push_back({"max_wing_to_leader_m", farthest_m,
                   "largest wing-to-leader distance from the last departure to stable_time_s "
                   "(Fig. 8)"});
    out.push_back({"max_wing_to_leader_time_s", farthest_at_s, "when it happened"});
    out.push_back({"max_wing_to_leader_assembly_m", farthest_assembling_m,
                   "the same, from the last departure to assembly_end_time_s"});

    if (m.assembly != AssemblyMode::circle) return out;
    // Where the leader left the orbit, and the fold that followed against the model's.
    const double leader_left_s = entered(entries[0], MissionPhase::reconfigure);
    double exit_phase_deg = nan;
    double predicted_fold_s = nan;
    for (int t = 0; t < ticks && !std::isnan(leader_left_s); ++t) {
      if (record.times_s[t] < leader_left_s - 1e-9) continue;
      const double phase = exit_phase_rad(record.states[0][t], m.destination_m);
      exit_phase_deg = phase / kDegree;
      const double fold_s = formation::predicted_fold_s(m.fold, phase);
      predicted_fold_s = std::isfinite(fold_s) ? fold_s : nan;
      break;
    }
    out.push_back({"exit_phase_deg", exit_phase_deg,
                   "the leader's heading relative to the bearing to the destination when it "
                   "left the orbit, counter-clockwise positive (null: never left)"});
    // A fleet stable before it left (no wings) has no fold to speak of.
    out.push_back({"fold_time_s", stable_s >= assembly_end_s ? stable_s - assembly_end_s : nan,
                   "from leaving the orbit to stable_time_s (null: never stable, or stable "
                   "before it left)"});
    out.push_back({"predicted_fold_s", predicted_fold_s,
                   "the fold model's time for that exit phase (orbit_exit.hpp; null: never "
                   "left, or the model does not fold within its limit)"});
    // Fig. 7: tracking the orbit, each vehicle until it left it.
    const auto tracking = tracking_errors(record, m.guidance.orbit);
    for (int a = 0; a < record.agent_count(); ++a) {
      const double exit_s = entered(entries[a], MissionPhase::reconfigure);
      int end = ticks;  // the first tick off the orbit
      while (end > 0 && !std::isnan(exit_s) && record.times_s[end - 1] >= exit_s) --end;
      const double converged_s = settled_since_s(
          record.times_s, [&](int t) { return tracking[a][t]; }, m.guidance.tolerance,
          SettledWindow{.end = end, .from_s = entered(entries[a], MissionPhase::circle)});
      const std::string& name = record.agents[a].name;
      out.push_back({"circle_converged_time_s." + name, converged_s,
                     "first time from which the tracking error stays below the tolerance until "
                     "the vehicle leaves the orbit (null: never)"});
      out.push_back({"tracking_error_at_exit." + name,
                     end < ticks ? tracking[a][static_cast<std::size_t>(end)] : nan,
                     "|distance to the centre - R| / R when the formation left the orbit"});
    }
    return out;
  }

  std::vector<Metric> assembly_metrics(const RunRecord& record) const {
    const CircleGuidanceSettings& g = *config_.assembly;
    const auto errors = tracking_errors(record, g.orbit);
    std::vector<Metric> out;
    const int ticks = record.tick_count();
    for (int a = 0; a < record.agent_count(); ++a) {
      const std::string& name = record.agents[a].name;
      const auto& e = errors[a];
      // Converged: below the tolerance from some time on, to the end of the run.
      const double converged_s = settled_since_s(
          record.times_s, [&](int t) { return e[t]; }, g.tolerance);
      // Spread over the last 10 s: large for an oscillation, small once settled.
      double low = std::numeric_limits<double>::infinity();
      double high = 0.0;
      int empty_ticks = 0;
      for (int t = 0; t < ticks; ++t) {
        if (record.times_s[t] >= record.times_s.back() - 10.0) {
          low = std::min(low, e[t]);
          high = std::max(high, e[t]);
        }
        const double speed = record.states[a][t][FixedWing::speed];
        if (lambda_interval(speed, g.period_s, g.orbit.radius_m, g.tolerance).empty()) {
          ++empty_ticks;
        }
      }
      out.push_back({"circle_converged_time_s." + name, converged_s,
                     "first time from which the tracking error stays below the tolerance "
                     "(null: never)"});
      out.push_back({"tracking_error_final." + name, ticks ? e.back() : 0.0,
                     "|distance to the centre - R| / R at the end"});
      out.push_back({"tracking_error_spread_last_10s." + name, ticks ? high - low : 0.0,
                     "largest minus smallest tracking error over the last 10 s (oscillation)"});
      out.push_back({"lambda_interval_empty_ticks." + name, static_cast<double>(empty_ticks),
                     "ticks at which the adaptive lambda interval was empty (lower bound used)"});
    }
    add_lowest_airborne(config_, record, out);
    return out;
  }

  MetricTable assembly_step_metrics(const RunRecord& record) const {
    MetricTable table;
    table.columns = {"time_s"};
    for (const auto& agent : record.agents) table.columns.push_back("tracking_error." + agent.name);
    const auto errors = tracking_errors(record, config_.assembly->orbit);
    for (int t = 0; t < record.tick_count(); ++t) {
      std::vector<double> row{record.times_s[t]};
      for (const auto& e : errors) row.push_back(e[t]);
      table.rows.push_back(std::move(row));
    }
    return table;
  }

  const Config& config_;
  const MissionSettings* mission_;  // null without a mission
};

}  // namespace

std::vector<Metric> formation_metrics(const Config& config, const RunRecord& record) {
  return Metrics(config).metrics(record);
}

MetricTable formation_step_metrics(const Config& config, const RunRecord& record) {
  return Metrics(config).step_metrics(record);
}

}  // namespace skein::formation
