#include "mission_metrics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "common_metrics.hpp"
#include "formation_keys.hpp"
#include "skein/formation/orbit_exit.hpp"
#include "skein/framework/metrics/settled_time.hpp"

namespace skein::formation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Recorded times are sums of steps: a time meant to equal another may fall short of it
// by rounding.
constexpr double kTimeSlackS = 1e-9;

constexpr int kPhases = static_cast<int>(MissionPhase::cruise) + 1;
using PhaseEntries = std::array<double, kPhases>;

// When each agent entered each mission phase (NaN: never), from its phase events.
std::vector<PhaseEntries> phase_entries(const RunRecord& record) {
  PhaseEntries never;
  never.fill(kNaN);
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

double entered(const PhaseEntries& entries, MissionPhase phase) {
  return entries[static_cast<std::size_t>(phase)];
}

// Rotation: the vehicle leaves the runway for the orbit or the climb-out.
double airborne_s(const PhaseEntries& entries) {
  const double circle = entered(entries, MissionPhase::circle);
  return std::isnan(circle) ? entered(entries, MissionPhase::climb) : circle;
}

// When every vehicle had handed over to DMPC (NaN: some never did).
double assembly_end_s(const std::vector<PhaseEntries>& entries) {
  double end_s = 0.0;
  for (const auto& e : entries) {
    const double handed_over_s = entered(e, MissionPhase::reconfigure);
    end_s = std::isnan(handed_over_s) ? kNaN : std::max(end_s, handed_over_s);
    if (std::isnan(end_s)) break;
  }
  return end_s;
}

// Stable: every wing within tolerance of its slot for hold_s without a break.
struct Stable {
  double time_s = kNaN;
  int tick = -1;  // -1: never
};

Stable first_stable(const StableCriterion& stable, const RunRecord& record,
                    const FormationError& wing_errors) {
  int stable_tick = -1;
  for (int t = 0, start = -1; t < record.tick_count() && stable_tick < 0; ++t) {
    if (!(wing_errors.largest[static_cast<std::size_t>(t)] < stable.tolerance_m)) {
      start = -1;
      continue;
    }
    if (start < 0) start = t;
    if (record.times_s[t] - record.times_s[start] >= stable.hold_s - kTimeSlackS) {
      stable_tick = start;
    }
  }
  if (stable_tick < 0) return {};
  return {record.times_s[stable_tick], stable_tick};
}

class MissionMetrics {
 public:
  MissionMetrics(const MissionSettings& mission, const RunRecord& record,
                 const FormationError& wing_errors)
      : m_(mission),
        record_(record),
        wing_errors_(wing_errors),
        entries_(phase_entries(record)),
        stable_(first_stable(mission.stable, record, wing_errors)),
        assembly_end_s_(assembly_end_s(entries_)) {}

  std::vector<Metric> metrics() {
    add_stable();
    add_held_after_stable();
    add_phase_times();
    add_wing_to_leader();
    if (m_.assembly != AssemblyMode::circle) return std::move(out_);
    add_orbit_exit();
    add_orbit_tracking();
    return std::move(out_);
  }

 private:
  void add_stable() {
    double stable_distance_m = kNaN;
    if (stable_.tick >= 0) {
      stable_distance_m =
          (record_.positions_m[0][stable_.tick] - record_.positions_m[0][0]).head<2>().norm();
    }
    out_.push_back({"stable_time_s", stable_.time_s,
                    "first time from which every wing stays within stable_tolerance_m of its slot "
                    "for stable_hold_s (Table 3; null: never)"});
    out_.push_back({"stable_distance_m", stable_distance_m,
                    "the leader's horizontal distance from its take-off point at stable_time_s "
                    "(Table 3)"});
  }

  // Holding it: once stable, does every wing stay within the tolerance to the end?
  void add_held_after_stable() {
    double held_largest_m = kNaN;
    int ticks_out = 0;
    if (stable_.tick >= 0) {
      held_largest_m = 0.0;
      for (int t = stable_.tick; t < record_.tick_count(); ++t) {
        const double largest = wing_errors_.largest[static_cast<std::size_t>(t)];
        held_largest_m = std::max(held_largest_m, largest);
        if (!(largest < m_.stable.tolerance_m)) ++ticks_out;
      }
    }
    out_.push_back({"max_wing_error_after_stable_m", held_largest_m,
                    "largest wing-to-slot distance from stable_time_s to the end (null: never "
                    "stable)"});
    out_.push_back({"ticks_out_of_tolerance_after_stable", stable_.tick >= 0 ? ticks_out : kNaN,
                    "ticks from stable_time_s on with a wing stable_tolerance_m or more from its "
                    "slot (null: never stable)"});
  }

  void add_phase_times() {
    out_.push_back({"assembly_end_time_s", assembly_end_s_,
                    m_.assembly == AssemblyMode::circle
                        ? "when the formation left the orbit for DMPC (null: never)"
                        : "when the last vehicle handed over to DMPC (null: never)"});
    out_.push_back({"cruise_time_s", entered(entries_[0], MissionPhase::cruise),
                    "when the leader saw the formation stable and began to cruise (null: never)"});
  }

  // Fig. 8: wing-to-leader distances once every vehicle has departed, until stable.
  void add_wing_to_leader() {
    double last_departure_s = 0.0;
    for (const auto& member : m_.fleet)
      last_departure_s = std::max(last_departure_s, member.departure_s);
    const double until_s = std::isnan(stable_.time_s) ? record_.times_s.back() : stable_.time_s;
    const double assembled_s = std::isnan(assembly_end_s_) ? until_s : assembly_end_s_;
    double farthest_m = 0.0;
    double farthest_at_s = kNaN;
    double farthest_assembling_m = 0.0;
    for (int w = 1; w < record_.agent_count(); ++w) {
      double wing_farthest_m = 0.0;
      for (int t = 0; t < record_.tick_count(); ++t) {
        const double time_s = record_.times_s[t];
        if (time_s < last_departure_s || time_s > until_s) continue;
        const double distance = (record_.positions_m[w][t] - record_.positions_m[0][t]).norm();
        wing_farthest_m = std::max(wing_farthest_m, distance);
        if (time_s <= assembled_s)
          farthest_assembling_m = std::max(farthest_assembling_m, distance);
        if (distance > farthest_m) {
          farthest_m = distance;
          farthest_at_s = time_s;
        }
      }
      out_.push_back({"max_distance_to_leader_m." + record_.agents[w].name, wing_farthest_m,
                      "largest distance to the leader from the last departure to stable_time_s"});
    }
    out_.push_back({"max_wing_to_leader_m", farthest_m,
                    "largest wing-to-leader distance from the last departure to stable_time_s "
                    "(Fig. 8)"});
    out_.push_back({"max_wing_to_leader_time_s", farthest_at_s, "when it happened"});
    out_.push_back({"max_wing_to_leader_assembly_m", farthest_assembling_m,
                    "the same, from the last departure to assembly_end_time_s"});
  }

  // Where the leader left the orbit, and the fold that followed against the model's.
  void add_orbit_exit() {
    const double leader_left_s = entered(entries_[0], MissionPhase::reconfigure);
    double exit_phase_deg = kNaN;
    double predicted_fold_s = kNaN;
    for (int t = 0; t < record_.tick_count() && !std::isnan(leader_left_s); ++t) {
      if (record_.times_s[t] < leader_left_s - kTimeSlackS) continue;
      const double phase = exit_phase_rad(record_.states[0][t], m_.destination_m);
      exit_phase_deg = phase / kDegree;
      const double fold_s = formation::predicted_fold_s(m_.fold, phase);
      predicted_fold_s = std::isfinite(fold_s) ? fold_s : kNaN;
      break;
    }
    out_.push_back({"exit_phase_deg", exit_phase_deg,
                    "the leader's heading relative to the bearing to the destination when it "
                    "left the orbit, counter-clockwise positive (null: never left)"});
    // A fleet stable before it left (no wings) has no fold to speak of.
    const double stable_s = stable_.time_s;
    out_.push_back({"fold_time_s", stable_s >= assembly_end_s_ ? stable_s - assembly_end_s_ : kNaN,
                    "from leaving the orbit to stable_time_s (null: never stable, or stable "
                    "before it left)"});
    out_.push_back({"predicted_fold_s", predicted_fold_s,
                    "the fold model's time for that exit phase (orbit_exit.hpp; null: never "
                    "left, or the model does not fold within its limit)"});
  }

  // Fig. 7: tracking the orbit, each vehicle until it left it.
  void add_orbit_tracking() {
    const int ticks = record_.tick_count();
    const auto tracking = tracking_errors(record_, m_.guidance.orbit);
    for (int a = 0; a < record_.agent_count(); ++a) {
      const double exit_s = entered(entries_[a], MissionPhase::reconfigure);
      int end = ticks;  // the first tick off the orbit
      while (end > 0 && !std::isnan(exit_s) && record_.times_s[end - 1] >= exit_s) --end;
      const double converged_s = settled_since_s(
          record_.times_s, [&](int t) { return tracking[a][t]; }, m_.guidance.tolerance,
          SettledWindow{.end = end, .from_s = entered(entries_[a], MissionPhase::circle)});
      const std::string& name = record_.agents[a].name;
      out_.push_back({"circle_converged_time_s." + name, converged_s,
                      "first time from which the tracking error stays below the tolerance until "
                      "the vehicle leaves the orbit (null: never)"});
      out_.push_back({"tracking_error_at_exit." + name,
                      end < ticks ? tracking[a][static_cast<std::size_t>(end)] : kNaN,
                      "|distance to the centre - R| / R when the formation left the orbit"});
    }
  }

  const MissionSettings& m_;
  const RunRecord& record_;
  const FormationError& wing_errors_;
  const std::vector<PhaseEntries> entries_;
  const Stable stable_;
  const double assembly_end_s_;  // NaN: never
  std::vector<Metric> out_;
};

}  // namespace

std::vector<Metric> mission_metrics(const MissionSettings& mission, const RunRecord& record,
                                    const FormationError& wing_errors) {
  return MissionMetrics(mission, record, wing_errors).metrics();
}

std::vector<ClosestPair> airborne_closest_pairs(const RunRecord& record) {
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

}  // namespace skein::formation
