#pragma once
// FaultModel: the faults a run injects into the DMPC loop, each seeded and repeatable —
// messages lost or late, agents dropping out, the leader lost, solves failing.
//
// Every random decision is a counter-based draw: a hash of (scenario seed, stream,
// sender, receiver, round) or (seed, stream, agent, step) mapped to [0, 1). There is no
// generator to advance, so a draw does not depend on which other draws were made before
// it, in what order, or on how many threads ask: the same scenario and seed lose the
// same messages and fail the same solves, whatever the schedule. Message loss and solver
// failure use separate streams, so switching one on does not move the other's draws.
//
// A decision round is one controller step of the DMPC loop (its period is the
// horizon's dt_s): round r is when the agents decide and broadcast together.
//
// The scenario's `faults:` map fills FaultSettings (the scenario layer reads it:
// skein/scenario/fault_keys.hpp):
//
//   faults:
//     message_loss_probability: 0.3
//     delay_steps: 1
//     dropouts: [{agent: uav3, time_s: 20}]
//     leader_loss_s: 30
//     solver_failure_probability: 0.1
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "skein/framework/key_rules.hpp"

namespace skein {

// The longest delay accepted, in decision rounds. At the paper's 0.5 s period, 20 rounds
// is 10 s, in which a UAV at 80 m/s flies 800 m from where the late message put it;
// a link that slow is an outage (a dropout), not a delay.
inline constexpr int max_fault_delay_steps = 20;

// One agent dropping out: from `time_s` on it stops replanning and sending, and flies
// the last plan it committed to.
struct Dropout {
  std::string agent;  // by name, as the agents are named in the run
  double time_s = 0.0;
  // Where the scenario gave the agent's name ("x.yaml:7: key 'faults.dropouts[0].agent'"),
  // for FaultModel's error about an unknown name; empty when built in code.
  std::string where;

  template <class V>
  void visit(V& v) {
    v("agent", agent, "the agent's name", KeyRules::required_key());
    v("time_s", time_s, "when it drops out (simulated time)",
      KeyRules::nonnegative().as_required());
  }
};

struct FaultSettings {
  // Each message, sender to receiver, in each decision round, is lost independently
  // with this probability.
  double message_loss_probability = 0.0;
  // Every delivered message arrives this many decision rounds late (0: in the next
  // round, as without faults). long long because scenario integers are read as such.
  long long delay_steps = 0;
  std::vector<Dropout> dropouts;
  // The leader (the one agent with role "leader") drops out at this time; the plugin
  // hands the lead to another vehicle.
  std::optional<double> leader_loss_s;
  // Each solve's answer is discarded as failed with this probability, as if the solver
  // had found no plan: the controller flies its fallback.
  double solver_failure_probability = 0.0;
  // Where the scenario gave leader_loss_s, for FaultModel's error when the run has no
  // leader; empty when built in code.
  std::string leader_loss_where;

  template <class V>
  void visit(V& v) {
    const KeyRules probability = KeyRules::in(KeyRange::closed(0.0, 1.0));
    v("message_loss_probability", message_loss_probability,
      "each message, sender to receiver, per decision round, is lost with this probability",
      probability);
    v("delay_steps", delay_steps, "every delivered message arrives this many decision rounds late",
      KeyRules::in(KeyRange::closed(0.0, max_fault_delay_steps)));
    v.list("dropouts", dropouts,
           "agents that stop replanning and sending at a time and fly their last committed "
           "plan",
           KeyRules::defaults_to("none").with_noun("dropout"));
    v("leader_loss_s", leader_loss_s,
      "the leader drops out at this time (simulated) and another vehicle takes the lead",
      KeyRules::nonnegative().with_default("none"));
    v("solver_failure_probability", solver_failure_probability,
      "each solve's answer is discarded as failed with this probability (the controller flies "
      "its fallback)",
      probability);
  }
};

// For a run's summary: "30 % message loss, 1-step delay, uav3 drops out at 20 s,
// leader lost at 30 s, 10 % of solves fail"; "no faults" when none is set.
std::string describe(const FaultSettings& settings);

class FaultModel {
 public:
  // `agent_names` and `roles` are the run's agents in id order. Throws InputError for a
  // dropout that names an unknown agent (listing the valid names), an agent that drops
  // out twice, or leader_loss_s in a run without exactly one agent of role "leader";
  // the message starts with the key's file:line when the settings came from a scenario.
  FaultModel(FaultSettings settings, std::uint64_t seed, std::vector<std::string> agent_names,
             std::vector<std::string> roles);

  // Some fault is configured; a run without any keeps its fault-free path.
  bool any() const;

  // Whether the message `sender` broadcasts to `receiver` in decision round `round` is
  // lost. Deterministic, from (seed, sender, receiver, round) alone.
  bool lost(int sender, int receiver, long long round) const;

  // Decision rounds every delivered message is late: sent in round r, heard in r + d.
  int delay_steps() const { return static_cast<int>(settings_.delay_steps); }

  // When `agent` drops out: its dropout or, for the leader, the leader loss, whichever
  // is earlier; nullopt if it never does.
  std::optional<double> dropout_time_s(int agent) const;

  // Whether `agent` has dropped out by `time_s` (at its dropout time it already has).
  bool dropped(int agent, double time_s) const;

  // The agent of role "leader", if the run has exactly one; the plugin's takeover
  // applies when it drops out.
  std::optional<int> leader() const { return leader_; }

  // Whether the solve of `agent` at its controller step `step` is injected as failed.
  // Deterministic, from (seed, agent, step), on a stream apart from message loss.
  bool solver_fails(int agent, long long step) const;

  const FaultSettings& settings() const { return settings_; }
  int agent_count() const { return static_cast<int>(names_.size()); }

 private:
  FaultSettings settings_;
  std::uint64_t seed_;
  std::vector<std::string> names_;
  std::vector<std::optional<double>> dropout_time_s_;  // by agent id
  std::optional<int> leader_;
};

}  // namespace skein
