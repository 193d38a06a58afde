#pragma once
// The run's record as the DMPC loop builds it, tick by tick (run_record.hpp). Internal to
// the DMPC loop (dmpc_loop.cpp): every series is sized for the whole run before it
// starts, so recording a tick never moves what was recorded before.
//
// Each decision and dropout is kept with its place in the record's (tick, agent) order,
// so that the parts recorded by the processes of a shared run, each its own agents',
// merge into the order one process records (order_decisions). Likewise a process of a
// shared run samples only its own agents, at the ticks it owns them, and keeps which
// ticks those were (tick_runs), so that process 0 can lay the parts end to end
// (gather_tracks).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "skein/framework/loop/agent.hpp"
#include "skein/framework/loop/run_record.hpp"
#include "skein/framework/mpc/controller.hpp"

namespace skein {

// Ticks [first, first + count) of one agent that one process sampled, in a row.
struct TickRun {
  int first = 0;
  int count = 0;
};

class RecordBuilder {
 public:
  // `processes`: how many share the run; with several, each records the decisions and
  // samples of about its share of the agents (`owner`, per agent, at the start: `here`'s
  // are sized for the whole run, the others' grow if they move here), so neither list
  // is sized for everyone's.
  RecordBuilder(const std::vector<Agent>& agents, int tick_count,
                const std::vector<int>& ticks_per_decision, int processes,
                const std::vector<int>& owner, int here);

  // Agent i's dropout (or the leader's loss) at `tick` (at `time_s`).
  void dropout(const Agent& agent, int tick, double time_s, bool leader);
  // Agent i's decision at `tick`, its controller step, whether the safety scheme refused
  // its proposal, and how many senders' broadcasts it held.
  void decision(const Agent& agent, int tick, const ControlInput& input, ControlDecision&& decision,
                bool refused, int neighbours_heard);
  // A tick at which some controller ran an optimiser, with its wall time, then the wall
  // time of the loop's own work at that tick.
  void decision_step(double time_s, double wall_time_s);
  void loop_work(double wall_time_s);
  // The start of a recorded tick, then each agent's state and the control it flies (in
  // a shared run, each of this process's agents').
  void tick(double time_s) { record_.times_s.push_back(time_s); }
  void sample(const Agent& agent, const Eigen::VectorXd& control);

  RunRecord& record() { return record_; }
  // Each of record().decisions' place in the record's order: dropouts at a tick before
  // decisions, each in agent order. Ascending.
  const std::vector<long long>& decision_order() const { return order_; }
  // In a shared run, per agent: the ticks its tracks hold here, in order (empty for an
  // agent this process never owned). Empty in one process, whose tracks hold every tick.
  const std::vector<std::vector<TickRun>>& tick_runs() const { return tick_runs_; }

 private:
  long long place(int tick, bool decision, int agent) const {
    return (2LL * tick + (decision ? 1 : 0)) * static_cast<long long>(record_.agents.size()) +
           agent;
  }

  RunRecord record_;
  std::vector<long long> order_;
  std::vector<std::vector<TickRun>> tick_runs_;
};

// The decisions recorded by the processes of a shared run, one after another, each with
// its place (RecordBuilder::decision_order, `places[k]` for decisions[k]), put in that
// order in place: each record moves once, and no second list of them is built.
void order_decisions(std::vector<DecisionRecord>& decisions, std::vector<long long>& places);

}  // namespace skein
