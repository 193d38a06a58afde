#pragma once
// The verified safety scheme's state in a run (safety.hpp): every agent's committed plan,
// this round's proposals, and why each was refused. Internal to the DMPC loop
// (dmpc_loop.cpp), which calls it in its verify and adopt phases.
//
// An agent's check reads only its own plans and what it heard (the board's newest
// broadcast of each sender it heard, with its time), never another agent's proposal
// or what a sender published that did not reach it. What it never heard of a sender is
// the sender's plan at the start, which every agent knows from the scenario.
//
// Committed plans are shared, never copied: the broadcast of a committed plan is a
// pointer to the plan itself, which no one changes once it is built; adopting a proposal
// replaces the pointer.
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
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
  // Every agent flying its tail from where it starts (a stop, or a loiter). Throws
  // InputError (naming the agent) when some agent cannot take part (a controller that
  // proposes no plans, no tail) or the start is not safe already: two agents whose tails
  // come within separation_m, or one whose tail goes below the floor.
  // How the network and the fault model deliver, as every agent knows them.
  struct Delivery {
    int delay_rounds = 0;  // every broadcast arrives this many of the receiver's rounds late
    // Nothing is ever lost (an all-to-all network without message loss): a sender whose
    // newest broadcast has not arrived when it would have has stopped sending (dropped
    // out), and flies the plan last heard from it, revised at most at its decisions
    // before the first broadcast missing (which would have carried those revisions).
    bool silence_means_stopped = false;
  };
  // `ticks_per_decision` is each agent's decision period in ticks; `seed` the run's, for
  // the priority that rotates between agents deciding together.
  VerifiedPlans(const std::vector<Agent>& agents, SafetySettings settings, double base_period_s,
                std::vector<int> ticks_per_decision, std::uint64_t seed, Delivery delivery);

  // Every agent that has not dropped out broadcasts its committed plan, once a round.
  void publish(MessageBoard& board, const std::vector<char>& dropped, const std::vector<int>& modes,
               int tick) const;
  // Agent i's committed plan, as the agents broadcast it.
  const std::shared_ptr<const CommittedPlan>& committed(int i) const {
    return committed_[static_cast<std::size_t>(i)];
  }

  // Rolls agent i's proposal out to rest, or leaves why it cannot be as its refusal.
  void roll_out(int i, const Agent& agent, const std::optional<Eigen::VectorXd>& proposal,
                int tick);
  // Checks agent i's rolled-out proposal (safety.hpp): the floor, the bounded revision
  // of its own committed plan, and the tube of every other agent around what i heard of
  // it. A proposal that fails is tried again part of the way from the committed plan's
  // controls towards it (half, a quarter, an eighth), and the first part that passes is
  // what i adopts: a solver that asks for more than a bounded revision still moves the
  // plan as far as the bound and the tubes let it. Reads only i's own plans and the
  // board, so agents may be checked in parallel.
  //
  // `proposal_heard(j)` says whether j's proposal of this tick reached i (the round's
  // second message, which the network and the fault model may lose). Where it did, and
  // i knows j's committed plan exactly, i checks against what j may adopt (its committed
  // plan, its proposal, or a part of it) instead of j's tube.
  void check(int i, const MessageBoard& board, int tick, const std::vector<Agent>& agents,
             const std::function<bool(int)>& proposal_heard);

  // What adopt() did with agent i's proposal.
  enum class Adoption { none, whole, part };
  // The share of agent i's proposal that passed (1: whole, 0: none), for the processes
  // to share with the refusals; a process that did not check i rebuilds the part from it.
  std::vector<double>& shares() { return shares_; }
  // Of agents i and j, both deciding at `tick`, whether i goes first: its check need
  // not count j's revision at this tick, while j's counts i's. A priority drawn from
  // the seed and the tick, so that it rotates and neither waits on the other for long.
  bool goes_first(int i, int j, int tick) const;
  // Agent i's revision bound, revision_m.
  double revision_m(int i) const { return revision_m_[static_cast<std::size_t>(i)]; }

  // Adopts agent i's proposal, or the part of it that passed; none: its committed plan
  // flies on.
  Adoption adopt(int i, const Agent& agent, int tick);
  const std::string& refusal(int i) const { return refusals_[static_cast<std::size_t>(i)]; }
  // Every agent's refusal of this round, by agent, for the processes to share.
  std::vector<std::string>& refusals() { return refusals_; }

  // The control agent i flies at `tick`: its committed plan's, or its holding control
  // once the plan has settled.
  Eigen::VectorXd control_at(int i, const Agent& agent, int tick) const;
  // Agent i's committed plan from `tick`, as `steps` controls of its horizon's dt: what
  // its controller warm-starts from after a refusal.
  Eigen::VectorXd plan_from(int i, int tick, int steps) const;

 private:
  using ProposalHeardFn = std::function<bool(int)>;
  // Why agent i may not adopt `plan` (empty: it may).
  std::string why_refused(const CommittedPlan& plan, int i, const MessageBoard& board, int tick,
                          const std::vector<Agent>& agents,
                          const ProposalHeardFn& proposal_heard) const;
  // What j may fly after this tick, where i knows it exactly: its committed plan, its
  // proposal, and each part of the proposal it may adopt instead.
  // Built once a round per agent, by the first check that needs them.
  std::vector<const CommittedPlan*> outcomes_of(int j, const Agent& agent, int tick) const;

  // The stamp (published_after_tick) of the newest broadcast that can have reached agent
  // i by `tick`, had its sender sent one every round anyone decided.
  int newest_stamp(int i, int tick) const;
  // The stamp of the first broadcast published after the one stamped `stamp`.
  int next_stamp_after(int stamp) const;

  SafetySettings settings_;
  double base_period_s_;
  std::uint64_t seed_;
  Delivery delivery_;
  // Per agent: its horizon's dt and its decision period in base periods, its reach bound
  // and revision bound, and its plan at the start.
  std::vector<int> ticks_per_plan_step_;
  std::vector<int> ticks_per_decision_;
  std::vector<int> decision_periods_;  // the distinct ones, for newest_stamp
  std::vector<ReachBound> reach_;
  std::vector<double> revision_m_;
  std::vector<std::shared_ptr<const CommittedPlan>> start_;
  std::vector<std::shared_ptr<const CommittedPlan>> committed_;
  // This round's, per agent: the proposal's controls and its roll-out (or the part
  // that passed), why the whole was refused, and the share that passed.
  std::vector<Eigen::VectorXd> raw_;
  std::vector<std::optional<CommittedPlan>> proposals_;  // read by every check: never changed there
  std::vector<std::optional<CommittedPlan>> parts_;      // the part that passed, where one did
  std::vector<std::string> refusals_;
  std::vector<double> shares_;
  // The parts of each agent's proposal, as its neighbours' checks need them (outcomes_of).
  struct Parts {
    std::once_flag built;
    std::vector<CommittedPlan> plans;
  };
  mutable std::vector<std::unique_ptr<Parts>> parts_of_;

  // The controls of `committed` (agent i's committed plan) moved `share` of the way
  // towards agent i's proposal, rolled out from where i is.
  CommittedPlan part_of(int i, const CommittedPlan& committed, const Agent& agent, int tick,
                        double share) const;
};

}  // namespace skein
