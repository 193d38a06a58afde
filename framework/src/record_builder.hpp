#pragma once
// The run's record as the DMPC loop builds it, tick by tick (run_record.hpp). Internal to
// the DMPC loop (dmpc_loop.cpp): every series is sized for the whole run before it
// starts, so recording a tick never moves what was recorded before.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "skein/framework/loop/agent.hpp"
#include "skein/framework/loop/run_record.hpp"
#include "skein/framework/mpc/controller.hpp"

namespace skein {

class RecordBuilder {
 public:
  RecordBuilder(const std::vector<Agent>& agents, int tick_count,
                const std::vector<int>& ticks_per_decision);

  // Agent i's dropout (or the leader's loss) at `time_s`.
  void dropout(const Agent& agent, double time_s, bool leader);
  // Agent i's decision at its controller step, whether the safety scheme refused its
  // proposal, and how many senders' broadcasts it held.
  void decision(const Agent& agent, const ControlInput& input, ControlDecision&& decision,
                bool refused, int neighbours_heard);
  // A tick at which some controller ran an optimiser, with its wall time, then the wall
  // time of the loop's own work at that tick.
  void decision_step(double time_s, double wall_time_s);
  void loop_work(double wall_time_s);
  // The start of a recorded tick, then each agent's state and the control it flies.
  void tick(double time_s) { record_.times_s.push_back(time_s); }
  void sample(const Agent& agent, const Eigen::VectorXd& control);

  RunRecord& record() { return record_; }

 private:
  RunRecord record_;
};

}  // namespace skein
