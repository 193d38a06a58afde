#include "record_builder.hpp"

#include <algorithm>
#include <numeric>

#include "skein/framework/error.hpp"

namespace skein {

RecordBuilder::RecordBuilder(const std::vector<Agent>& agents, int tick_count,
                             const std::vector<int>& ticks_per_decision, int processes,
                             const std::vector<int>& owner, int here) {
  const std::size_t n = agents.size();
  const bool shared = processes > 1;
  // Each series is one block sized for the whole run (tick_count + 1 ticks); in a shared
  // run, only for the agents this process owns at the start.
  record_.states.reserve(n);
  record_.controls.reserve(n);
  record_.positions_m.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    record_.states.emplace_back(agents[i].dynamics->state_dim());
    record_.controls.emplace_back(agents[i].dynamics->control_dim());
    if (shared && owner[i] != here) continue;
    record_.states[i].reserve(tick_count + 1);
    record_.controls[i].reserve(tick_count + 1);
    record_.positions_m[i].reserve(tick_count + 1);
  }
  if (shared) tick_runs_.resize(n);
  // At most one decision per agent at each of its controller's ticks before the last,
  // and one dropout each: grown by doubling, the list could hold twice that, and thrice
  // while it moves. A process of a shared run records its own agents' (which agents
  // move between processes, so their list may still grow).
  std::size_t most_decisions = n;
  for (std::size_t i = 0; i < n; ++i) {
    const int period = ticks_per_decision[i];
    most_decisions += static_cast<std::size_t>((tick_count + period - 1) / period);
  }
  most_decisions /= static_cast<std::size_t>(std::max(processes, 1));
  record_.decisions.reserve(most_decisions);
  order_.reserve(most_decisions);
  // A fleet's dynamics name their states and controls in a few ways at most.
  std::vector<NameList> distinct;
  const auto one_list = [&](std::vector<std::string> names) {
    for (const auto& known : distinct) {
      if (*known == names) return known;
    }
    return distinct.emplace_back(name_list(std::move(names)));
  };
  for (const Agent& agent : agents) {
    record_.agents.push_back({agent.id, agent.name, agent.role,
                              one_list(agent.dynamics->state_names()),
                              one_list(agent.dynamics->control_names())});
  }
}

void RecordBuilder::dropout(const Agent& agent, int tick, double time_s, bool leader) {
  DecisionRecord entry;
  entry.time_s = time_s;
  entry.agent_id = agent.id;
  entry.controller = agent.controller->name();
  entry.events.push_back(leader ? "leader_lost" : "dropout");
  record_.decisions.push_back(std::move(entry));
  order_.push_back(place(tick, false, agent.id));
}

void RecordBuilder::decision(const Agent& agent, int tick, const ControlInput& input,
                             ControlDecision&& decision, bool refused, int neighbours_heard) {
  DecisionRecord entry;
  entry.step = input.step;
  entry.time_s = input.time_s;
  entry.agent_id = agent.id;
  entry.controller = agent.controller->name();
  entry.solve = std::move(decision.solve);
  entry.fell_back = decision.fell_back;
  entry.refused = refused;
  entry.injected_failure = input.solver_fails;
  entry.events = std::move(decision.events);
  entry.neighbours_heard = neighbours_heard;
  record_.decisions.push_back(std::move(entry));
  order_.push_back(place(tick, true, agent.id));
}

void RecordBuilder::decision_step(double time_s, double wall_time_s) {
  record_.step_times_s.push_back(time_s);
  record_.step_wall_times_s.push_back(wall_time_s);
}

void RecordBuilder::loop_work(double wall_time_s) { record_.loop_wall_times_s.push_back(wall_time_s); }

void RecordBuilder::sample(const Agent& agent, const Eigen::VectorXd& control) {
  const auto i = static_cast<std::size_t>(agent.id);
  record_.states[i].push_back(agent.state);
  record_.controls[i].push_back(control);
  record_.positions_m[i].push_back(agent.dynamics->position_m(agent.state));
  if (tick_runs_.empty()) return;
  const int tick = record_.tick_count() - 1;
  auto& runs = tick_runs_[i];
  if (!runs.empty() && runs.back().first + runs.back().count == tick) {
    ++runs.back().count;
  } else {
    runs.push_back({tick, 1});
  }
}

void order_decisions(std::vector<DecisionRecord>& decisions, std::vector<long long>& places) {
  SKEIN_ASSERT(decisions.size() == places.size(), "every decision has its place");
  const std::size_t n = decisions.size();
  // from[k]: the record that belongs at k. Every place is one agent's at one tick and
  // phase, so no two are equal.
  std::vector<std::size_t> from(n);
  std::iota(from.begin(), from.end(), std::size_t{0});
  std::sort(from.begin(), from.end(),
            [&](std::size_t a, std::size_t b) { return places[a] < places[b]; });
  // Each cycle of the permutation: the record at its start is held aside while the
  // others move up, one each.
  for (std::size_t start = 0; start < n; ++start) {
    if (from[start] == start) continue;
    DecisionRecord held = std::move(decisions[start]);
    const long long held_place = places[start];
    std::size_t k = start;
    while (from[k] != start) {
      const std::size_t next = from[k];
      decisions[k] = std::move(decisions[next]);
      places[k] = places[next];
      from[k] = k;
      k = next;
    }
    decisions[k] = std::move(held);
    places[k] = held_place;
    from[k] = k;
  }
}

}  // namespace skein
