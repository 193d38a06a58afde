#include "takeover_report.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <utility>
#include <variant>

#include "leader_takeover.hpp"
#include "skein/formation/fixed_wing.hpp"
#include "skein/formation/formation_geometry.hpp"
#include "skein/framework/metrics/formation_error.hpp"

namespace skein::formation {

namespace {

struct Spell {
  double from_s = 0.0;
  double to_s = 0.0;
};

// One vehicle's leads over the run, read back from its events.
struct LeadHistory {
  int final_leader = 0;                    // whom it followed at the end
  std::optional<double> first_takeover_s;  // its first leader_takeover event
  std::optional<double> dropped_s;         // it dropped out (or was the lost leader)
  std::vector<Spell> unheard;              // leader silent beyond the timeout, no takeover
  std::vector<int> unheard_leader;         // whom it had lost, per spell
};

std::vector<LeadHistory> read_histories(const RunRecord& record) {
  const int n = record.agent_count();
  std::map<std::string, int> id_of;
  for (int a = 0; a < n; ++a) id_of[record.agents[a].name] = a;
  std::vector<LeadHistory> out(static_cast<std::size_t>(n));
  std::vector<std::optional<double>> open(static_cast<std::size_t>(n));
  const auto close = [&](int a, double time_s) {
    if (!open[a]) return;
    out[a].unheard.push_back({*open[a], time_s});
    open[a].reset();
  };
  for (const DecisionRecord& decision : record.decisions) {
    const int a = decision.agent_id;
    if (a < 0 || a >= n) continue;
    LeadHistory& h = out[a];
    for (const std::string& event : decision.events) {
      if (const auto name = takeover_leader(event)) {
        // A silence that ends in a takeover was the leader's loss, not a gap.
        if (open[a]) h.unheard_leader.pop_back();
        open[a].reset();
        const auto found = id_of.find(*name);
        if (found != id_of.end()) h.final_leader = found->second;
        if (!h.first_takeover_s) h.first_takeover_s = decision.time_s;
      } else if (event.starts_with(kUnheardEvent)) {
        open[a] = decision.time_s;
        h.unheard_leader.push_back(h.final_leader);
      } else if (event.starts_with(kHeardEvent)) {
        close(a, decision.time_s);
      } else if (event == "dropout" || event == "leader_lost") {
        close(a, decision.time_s);
        h.dropped_s = decision.time_s;
      }
    }
  }
  const double end_s = record.times_s.empty() ? 0.0 : record.times_s.back();
  for (int a = 0; a < n; ++a) close(a, end_s);
  return out;
}

// The leader most surviving vehicles follow at the end (ties: the lower id).
int fleet_leader(const std::vector<LeadHistory>& histories) {
  std::map<int, int> votes;
  for (const LeadHistory& h : histories) {
    if (!h.dropped_s) ++votes[h.final_leader];
  }
  int best = 0;
  int most = -1;
  for (const auto& [leader, count] : votes) {
    if (count > most) {
      best = leader;
      most = count;
    }
  }
  return best;
}

Eigen::Vector3d original_slot(const Config& config, int agent) {
  return agent == 0 ? Eigen::Vector3d::Zero()
                    : config.wing_slots_m[static_cast<std::size_t>(agent - 1)];
}

// Where `wing` should be at `tick` around `leader`, the slots moved to it.
Eigen::Vector3d slot_around(const Config& config, const RunRecord& record, int wing, int leader,
                            int tick) {
  return slot_position(record.positions_m[leader][tick],
                       record.states[leader][tick][FixedWing::heading],
                       original_slot(config, wing) - original_slot(config, leader));
}

std::string seconds(double value) { return number_text(value) + " s"; }

}  // namespace

void add_takeover_metrics(const Config& config, const RunRecord& record, std::vector<Metric>& out) {
  if (!std::holds_alternative<NoPhase>(config.phase) || record.tick_count() == 0) return;
  const auto histories = read_histories(record);
  std::optional<double> first_s;
  for (const LeadHistory& h : histories) {
    if (h.first_takeover_s)
      first_s = std::min(first_s.value_or(*h.first_takeover_s), *h.first_takeover_s);
  }
  if (!first_s) return;
  const int leader = fleet_leader(histories);
  std::vector<int> wings;
  for (int w = 0; w < record.agent_count(); ++w) {
    if (w != leader && !histories[w].dropped_s) wings.push_back(w);
  }
  const FormationError errors = formation_error(
      record, wings,
      [&](const RunRecord& r, int w, int t) { return slot_around(config, r, w, leader, t); });
  const FormationSummary summary = summarise(errors, record, config.formation_threshold_m);
  out.push_back({"takeover_time_s", *first_s, "first time a vehicle took the lead over"});
  out.push_back({"takeover_leader", static_cast<double>(leader),
                 "the leader most vehicles followed at the end: its index (0: the original)"});
  out.push_back({"formation_time_after_takeover_s", summary.formed_at_s,
                 "first time from which the summed error around the final leader, slots moved "
                 "to it, stays below formation_threshold_m"});
  out.push_back({"final_summed_error_after_takeover_m", summary.final_summed_m,
                 "summed distance of the surviving wings to their slots around the final leader "
                 "(offset s_w - s_leader) at the end"});
  out.push_back({"final_max_wing_error_after_takeover_m", summary.final_largest_m,
                 "largest of those distances at the end"});
}

std::vector<std::string> formation_warnings(const Config& config, const RunRecord& record) {
  std::vector<std::string> out;
  // A mission's vehicles fly guidance before DMPC and take no lead over (open).
  if (!std::holds_alternative<NoPhase>(config.phase) || record.tick_count() == 0) return out;
  const auto histories = read_histories(record);
  const int n = record.agent_count();
  const int last = record.tick_count() - 1;
  const auto name = [&](int a) { return "'" + record.agents[a].name + "'"; };
  for (int w = 0; w < n; ++w) {
    const LeadHistory& h = histories[w];
    if (h.dropped_s || record.agents[w].role == "leader") continue;
    const int leader = h.final_leader;
    if (leader == w) continue;
    const bool heard = record.heard(w, leader);
    if (!heard) {
      const double error_m =
          (record.positions_m[w][last] - slot_around(config, record, w, leader, last)).norm();
      out.push_back("wing " + name(w) + " never heard the leader " + name(leader) +
                    " (no broadcast of it reached " + record.agents[w].name +
                    ": out of range, or lost): it had no slot to fly to, flew for the "
                    "destination at its expected speed, and ended " +
                    number_text(error_m) + " m from its slot");
    }
    if (!h.unheard.empty()) {
      double total_s = 0.0;
      const Spell* longest = &h.unheard.front();
      for (const Spell& s : h.unheard) {
        total_s += s.to_s - s.from_s;
        if (s.to_s - s.from_s > longest->to_s - longest->from_s) longest = &s;
      }
      const int lost = h.unheard_leader[static_cast<std::size_t>(longest - h.unheard.data())];
      std::string spells = h.unheard.size() == 1
                               ? std::string()
                               : " over " + std::to_string(h.unheard.size()) + " spells";
      out.push_back("wing " + name(w) + " lost the leader " + name(lost) + " for longer than the " +
                    seconds(config.leader_timeout_s) +
                    " timeout without a takeover (others still heard it): " + seconds(total_s) +
                    " in all" + spells + ", the longest from t = " + seconds(longest->from_s) +
                    " to t = " + seconds(longest->to_s) +
                    "; it flew on the last prediction of the leader it had heard, extrapolated");
    }
  }
  // Disagreement at the end: list whom each surviving vehicle follows.
  std::map<int, std::vector<int>> followers;
  for (int a = 0; a < n; ++a) {
    if (!histories[a].dropped_s) followers[histories[a].final_leader].push_back(a);
  }
  if (followers.size() > 1) {
    std::vector<std::string> phrases;
    for (const auto& [leader, group] : followers) {
      std::vector<std::string> others;
      for (const int a : group) {
        if (a != leader) others.push_back(record.agents[a].name);
      }
      if (others.empty()) {
        phrases.push_back(record.agents[leader].name + " leads alone");
        continue;
      }
      std::string phrase;
      for (std::size_t i = 0; i < others.size(); ++i) {
        phrase += (i == 0 ? "" : i + 1 == others.size() ? " and " : ", ") + others[i];
      }
      phrases.push_back(phrase + (others.size() == 1 ? " follows " : " follow ") +
                        record.agents[leader].name);
    }
    std::string text = "the vehicles disagree on the leader at the end: ";
    for (std::size_t i = 0; i < phrases.size(); ++i) text += (i == 0 ? "" : "; ") + phrases[i];
    out.push_back(text +
                  " (cut off from every path to the leader for longer than the timeout, a "
                  "vehicle takes the lead of those it still hears; docs/formation.md)");
  }
  return out;
}

}  // namespace skein::formation
