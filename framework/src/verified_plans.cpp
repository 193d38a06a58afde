#include "verified_plans.hpp"

#include "run_limits.hpp"
#include "skein/framework/error.hpp"

namespace skein {

namespace {

// Agent i's plan when the scheme starts: stopping from where it starts.
CommittedPlan starting_plan(const Agent& agent, double base_period_s) {
  try {
    return CommittedPlan::build(*agent.dynamics, agent.state, 0, {}, 1, base_period_s);
  } catch (const InputError& error) {
    throw InputError("safety: verified needs agents that can stop: agent '" + agent.name +
                     "': " + error.what());
  }
}

// The scheme's induction starts from committed plans that are safe already.
void check_safe_start(const std::vector<Agent>& agents,
                      const std::vector<std::shared_ptr<const CommittedPlan>>& plans,
                      const SafetySettings& safety, double base_period_s) {
  const int n = static_cast<int>(agents.size());
  for (int i = 0; i < n; ++i) {
    if (safety.floor_m) {
      if (const auto low = first_floor_breach(*plans[i], 0, *safety.floor_m)) {
        throw InputError("safety: verified cannot start: agent '" + agents[i].name +
                         "', stopping from its start, reaches " + number_text(low->distance_m) +
                         " m at " + at_time(low->tick, base_period_s) + ", below the floor of " +
                         number_text(*safety.floor_m) + " m; start it higher or lower the floor");
      }
    }
    for (int j = i + 1; j < n; ++j) {
      if (const auto c = first_conflict(*plans[i], *plans[j], 0, safety.separation_m)) {
        throw InputError("safety: verified cannot start: agents '" + agents[i].name + "' and '" +
                         agents[j].name + "', each stopping from its start, come within " +
                         number_text(c->distance_m) + " m at " + at_time(c->tick, base_period_s) +
                         " (separation " + number_text(safety.separation_m) +
                         " m); start them farther apart or on courses that do not converge");
      }
    }
  }
}

}  // namespace

VerifiedPlans::VerifiedPlans(const std::vector<Agent>& agents, SafetySettings settings,
                             double base_period_s)
    : settings_(std::move(settings)),
      base_period_s_(base_period_s),
      proposals_(agents.size()),
      refusals_(agents.size()) {
  settings_.validate();
  for (const Agent& agent : agents) {
    const auto horizon = agent.controller->prediction_horizon();
    if (!agent.controller->proposes_plans() || !horizon) {
      throw InputError("safety: verified covers agents under DMPC alone, but agent '" + agent.name +
                       "' flies controller '" + agent.controller->name() +
                       "', which proposes no plans the scheme can verify (use safety: none)");
    }
    ticks_per_plan_step_.push_back(whole_ratio(horizon->dt_s, base_period_s,
                                               "the horizon's dt_s of agent '" + agent.name + "'"));
    committed_.push_back(
        std::make_shared<const CommittedPlan>(starting_plan(agent, base_period_s)));
  }
  check_safe_start(agents, committed_, settings_, base_period_s);
}

void VerifiedPlans::publish(MessageBoard& board, const std::vector<char>& dropped,
                            const std::vector<int>& modes, int tick) const {
  for (std::size_t j = 0; j < committed_.size(); ++j) {
    if (dropped[j]) continue;
    auto box = std::make_shared<Mailbox>();
    box->published_after_tick = tick - 1;
    box->mode = modes[j];
    box->plan = committed_[j];
    board.publish(static_cast<int>(j), std::move(box));
  }
}

void VerifiedPlans::roll_out(int i, const Agent& agent,
                             const std::optional<Eigen::VectorXd>& proposal, int round, int tick,
                             int delay_rounds) {
  auto& rolled = proposals_[static_cast<std::size_t>(i)];
  std::string& refusal = refusals_[static_cast<std::size_t>(i)];
  rolled.reset();
  refusal.clear();
  if (!proposal) return;
  const int n = static_cast<int>(committed_.size());
  if (delay_rounds > 0) {
    if (round % (delay_rounds + 1) != 0 || (round / (delay_rounds + 1)) % n != i) {
      refusal = "waits for its turn to adopt (messages arrive " + std::to_string(delay_rounds) +
                " rounds late)";
      return;
    }
  }
  try {
    rolled =
        CommittedPlan::build(*agent.dynamics, agent.state, tick, *proposal,
                             ticks_per_plan_step_[static_cast<std::size_t>(i)], base_period_s_);
  } catch (const InputError& error) {
    refusal = error.what();
  }
}

void VerifiedPlans::check(int i, const MessageBoard& board, int tick, int period_ticks,
                          const std::vector<Agent>& agents) {
  if (!proposals_[static_cast<std::size_t>(i)]) return;
  refusals_[static_cast<std::size_t>(i)] = why_refused(i, board, tick, period_ticks, agents);
}

std::string VerifiedPlans::why_refused(int i, const MessageBoard& board, int tick, int period_ticks,
                                       const std::vector<Agent>& agents) const {
  const CommittedPlan& proposal = *proposals_[static_cast<std::size_t>(i)];
  const SafetySettings& safety = settings_;
  if (safety.floor_m) {
    if (const auto low = first_floor_breach(proposal, tick, *safety.floor_m)) {
      return "would descend to " + number_text(low->distance_m) + " m, below the floor of " +
             number_text(*safety.floor_m) + " m, at " + at_time(low->tick, base_period_s_);
    }
  }
  const auto too_close = [&](const Conflict& c, int j, const char* whose) {
    return "would come within " + number_text(c.distance_m) + " m of " + agents[j].name + "'s " +
           whose + " at " + at_time(c.tick, base_period_s_) + " (separation " +
           number_text(safety.separation_m) + " m)";
  };
  const int n = static_cast<int>(agents.size());
  for (int j = 0; j < n; ++j) {
    if (j == i) continue;
    if (!board.current(i, j, tick, period_ticks)) {
      return "has no current word from " + agents[j].name +
             " (out of range, lost, late or silent), so cannot check against its plan";
    }
    if (const auto c = first_conflict(proposal, *committed_[j], tick, safety.separation_m)) {
      return too_close(*c, j, "committed plan");
    }
    if (j < i && proposals_[j]) {
      if (!board.proposal_arrives(j, i, tick)) {
        return "missed " + agents[j].name + "'s proposal of this round";
      }
      if (const auto c = first_conflict(proposal, *proposals_[j], tick, safety.separation_m)) {
        return too_close(*c, j, "proposal");
      }
    }
  }
  return {};
}

bool VerifiedPlans::adopt(int i) {
  auto& proposal = proposals_[static_cast<std::size_t>(i)];
  const bool adopted = proposal && refusals_[static_cast<std::size_t>(i)].empty();
  if (adopted) {
    committed_[static_cast<std::size_t>(i)] =
        std::make_shared<const CommittedPlan>(std::move(*proposal));
  }
  proposal.reset();
  return adopted;
}

Eigen::VectorXd VerifiedPlans::control_at(int i, const Agent& agent, int tick) const {
  auto control = committed_[static_cast<std::size_t>(i)]->control_at(tick);
  if (!control) control = agent.dynamics->stopping_control(agent.state, base_period_s_);
  return std::move(*control);
}

Eigen::VectorXd VerifiedPlans::plan_from(int i, int tick, int steps) const {
  return committed_[static_cast<std::size_t>(i)]->plan_from(
      tick, steps, ticks_per_plan_step_[static_cast<std::size_t>(i)]);
}

}  // namespace skein
