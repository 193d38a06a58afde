#pragma once
// The verified safety scheme's state in a run (safety.hpp): every agent's committed plan,
// this round's proposals, and why each was refused. Internal to the DMPC loop
// (dmpc_loop.cpp), which calls it in its verify and adopt phases.
//
// Committed plans are shared, never copied: the broadcast of a committed plan is a
// pointer to the plan itself, which no one changes once it is built; adopting a proposal
// replaces the pointer.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "message_board.hpp"
#include "skein/framework/loop/agent.hpp"
#include "skein/framework/loop/committed_plan.hpp"
#include "skein/framework/loop/safety.hpp"

namespace skein {

class VerifiedPlans {
 public:
  // Every agent stopping from where it starts. Throws InputError (naming the agent) when
  // some agent cannot take part (a controller that proposes no plans, no stop) or the
  // start is not safe already: two agents whose stops come within separation_m, or one
  // that stops below the floor.
  VerifiedPlans(const std::vector<Agent>& agents, SafetySettings settings, double base_period_s);

  // Every agent that has not dropped out broadcasts its committed plan, once a round.
  void publish(MessageBoard& board, const std::vector<char>& dropped, const std::vector<int>& modes,
               int tick) const;
  // Agent i's committed plan, as the agents broadcast it.
  const std::shared_ptr<const CommittedPlan>& committed(int i) const {
    return committed_[static_cast<std::size_t>(i)];
  }

  // Rolls agent i's proposal out to rest, or leaves why it cannot be as its refusal.
  // With late messages (`delay_rounds` > 0) no word is ever current while others adopt,
  // so one agent at a time may adopt, in turn, with the delay between turns.
  void roll_out(int i, const Agent& agent, const std::optional<Eigen::VectorXd>& proposal,
                int round, int tick, int delay_rounds);
  // Checks agent i's rolled-out proposal (safety.hpp): current word from every other
  // agent, whose committed plan it must keep clear of, and whose proposal too if its id
  // is lower; and the floor. Reads only this round's plans, so agents may be checked in
  // parallel.
  void check(int i, const MessageBoard& board, int tick, int period_ticks,
             const std::vector<Agent>& agents);

  // Adopts agent i's proposal if it passed; false: its committed plan flies on.
  bool adopt(int i);
  const std::string& refusal(int i) const { return refusals_[static_cast<std::size_t>(i)]; }
  // Every agent's refusal of this round, by agent, for the processes to share.
  std::vector<std::string>& refusals() { return refusals_; }

  // The control agent i flies at `tick`: its committed plan's, or its stop once the plan
  // is at rest.
  Eigen::VectorXd control_at(int i, const Agent& agent, int tick) const;
  // Agent i's committed plan from `tick`, as `steps` controls of its horizon's dt: what
  // its controller warm-starts from after a refusal.
  Eigen::VectorXd plan_from(int i, int tick, int steps) const;

 private:
  std::string why_refused(int i, const MessageBoard& board, int tick, int period_ticks,
                          const std::vector<Agent>& agents) const;

  SafetySettings settings_;
  double base_period_s_;
  std::vector<int> ticks_per_plan_step_;  // per agent: its horizon's dt in base periods
  std::vector<std::shared_ptr<const CommittedPlan>> committed_;
  std::vector<std::optional<CommittedPlan>> proposals_;
  std::vector<std::string> refusals_;
};

}  // namespace skein
