#include "skein/framework/loop/run_record.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "skein/framework/metrics/closest_pair.hpp"
#include "skein/framework/error.hpp"

namespace skein {

bool RunRecord::heard(int receiver, int sender) const {
  if (receiver < 0 || receiver >= static_cast<int>(heard_ever.size())) return false;
  const auto& heard = heard_ever[static_cast<std::size_t>(receiver)];
  return std::binary_search(heard.begin(), heard.end(), sender);
}

SeparationSummary min_separation(const RunRecord& record) {
  const ClosestApproach closest = closest_pair(record);
  if (closest.tick < 0) return {closest.distance_m, 0.0, -1, -1};  // no pair: +inf, as before
  return {closest.distance_m, closest.time_s, closest.agent_a, closest.agent_b};
}

int ticks_closer_than(const RunRecord& record, double distance_m) {
  // A uniform grid per tick (closest_pair.hpp): O(n) per tick, not all pairs.
  const auto agents = static_cast<std::size_t>(record.agent_count());
  std::vector<Eigen::Vector3d> points(agents);
  std::vector<int> ids(agents);
  for (std::size_t a = 0; a < agents; ++a) ids[a] = static_cast<int>(a);
  int ticks = 0;
  for (int t = 0; t < record.tick_count(); ++t) {
    for (std::size_t a = 0; a < agents; ++a) {
      points[a] = record.positions_m[a][static_cast<std::size_t>(t)];
    }
    ticks += any_pair_closer_than(points, ids, distance_m) ? 1 : 0;
  }
  return ticks;
}

std::optional<SolveResult> recorded_solve(std::optional<SolveResult> solve) {
  if (solve) {
    // Swapped with empty ones, not cleared: clear() would keep the capacity.
    std::vector<double>().swap(solve->best_cost_log);
    Eigen::MatrixXd().swap(solve->final_population);
  }
  return solve;
}

bool SolveFailures::too_many() const {
  return solves > 0 &&
         static_cast<double>(failed) > max_failed_solve_share * static_cast<double>(solves);
}

std::string SolveFailures::describe() const {
  std::string text = std::to_string(failed) + " of " + std::to_string(solves) + " solves failed";
  if (!first_message.empty()) text += " (first: " + first_message + ")";
  return text;
}

SolveFailures solve_failures(const RunRecord& record) {
  SolveFailures out;
  for (const DecisionRecord& decision : record.decisions) {
    // A failure the fault model injected says nothing about the solver.
    if (!decision.solve || decision.injected_failure) continue;
    ++out.solves;
    if (decision.solve->usable()) continue;
    ++out.failed;
    if (out.first_message.empty()) {
      const auto agent = static_cast<std::size_t>(decision.agent_id);
      out.first_message =
          (agent < record.agents.size() ? record.agents[agent].name : std::string("agent")) +
          " at t = " + number_text(decision.time_s) +
          " s: " + std::string(to_string(decision.solve->status)) +
          (decision.solve->message.empty() ? "" : ", " + decision.solve->message);
    }
  }
  return out;
}

Spread spread_of(std::vector<double> values) {
  if (values.empty()) return {};
  std::sort(values.begin(), values.end());
  const auto rank = [&](double p) {
    const auto index = static_cast<std::size_t>(std::ceil(p * static_cast<double>(values.size())));
    return values[std::clamp<std::size_t>(index, 1, values.size()) - 1];
  };
  return {rank(0.5), rank(0.95), values.back()};
}

Spread neighbours_heard_spread(const RunRecord& record) {
  std::vector<double> heard;
  for (const auto& d : record.decisions) {
    if (d.solve) heard.push_back(d.neighbours_heard);
  }
  return spread_of(std::move(heard));
}

}  // namespace skein
