#include "verified_plans.hpp"

#include <algorithm>
#include <cmath>

#include "run_limits.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/random.hpp"

namespace skein {

namespace {

// Agent i's plan when the scheme starts: its tail from where it starts.
CommittedPlan starting_plan(const Agent& agent, double base_period_s) {
  try {
    return CommittedPlan::build(agent.dynamics, agent.state, 0, {}, 1, base_period_s);
  } catch (const InputError& error) {
    throw InputError("safety: verified needs agents whose plans can end in a holding "
                     "pattern (a stop or a loiter): agent '" + agent.name + "': " + error.what());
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
                         "', flying its tail from its start, reaches " +
                         number_text(low->distance_m) +
                         " m at " + at_time(low->tick, base_period_s) + ", below the floor of " +
                         number_text(*safety.floor_m) + " m; start it higher or lower the floor");
      }
    }
    for (int j = i + 1; j < n; ++j) {
      if (const auto c = first_conflict(*plans[i], *plans[j], 0, safety.separation_m)) {
        throw InputError("safety: verified cannot start: agents '" + agents[i].name + "' and '" +
                         agents[j].name + "', each flying its tail from its start, come within " +
                         number_text(c->distance_m) + " m at " + at_time(c->tick, base_period_s) +
                         (c->holding ? " or later, holding" : "") +
                         " (separation " + number_text(safety.separation_m) +
                         " m); start them farther apart or on courses that do not converge");
      }
    }
  }
}

// How far apart the bounding spheres of two plans are (negative where they overlap).
double sphere_gap_m(const CommittedPlan& a, const CommittedPlan& b) {
  return (a.bound().center_m - b.bound().center_m).norm() - a.bound().radius_m - b.bound().radius_m;
}

// The shares of a refused proposal tried, in turn, as parts (check()).
constexpr double part_shares[] = {0.5, 0.25, 0.125};

}  // namespace

VerifiedPlans::VerifiedPlans(const std::vector<Agent>& agents, SafetySettings settings,
                             double base_period_s, std::vector<int> ticks_per_decision,
                             std::uint64_t seed, Delivery delivery)
    : settings_(std::move(settings)),
      base_period_s_(base_period_s),
      seed_(seed),
      delivery_(delivery),
      ticks_per_decision_(std::move(ticks_per_decision)),
      raw_(agents.size()),
      proposals_(agents.size()),
      parts_(agents.size()),
      refusals_(agents.size()),
      shares_(agents.size(), 0.0),
      parts_of_(agents.size()) {
  settings_.validate();
  for (const Agent& agent : agents) {
    const auto horizon = agent.controller->prediction_horizon();
    if (!agent.controller->proposes_plans() || !horizon) {
      throw InputError("safety: verified covers agents under DMPC alone, but agent '" + agent.name +
                       "' flies controller '" + agent.controller->name() +
                       "', which proposes no plans the scheme can verify (use safety: none)");
    }
    const auto reach = agent.dynamics->reach_bound();
    if (!reach) {
      throw InputError(
          "safety: verified needs a reach bound of every agent's dynamics "
          "(Dynamics::reach_bound), and agent '" +
          agent.name +
          "' has none: the scheme could not bound how far its plan may have "
          "moved since others last heard it");
    }
    // A revision may re-plan the horizon as freely as the model can move in it (the
    // reach bound's divergence over the horizon), and its tail by as much.
    const double horizon_s = horizon->steps * horizon->dt_s;
    const double revision_m = settings_.revision_m.value_or(reach->divergence_m(horizon_s));
    if (!(revision_m > 0.0) || !std::isfinite(revision_m)) {
      throw InputError("safety: verified: agent '" + agent.name + "' may revise its plan by " +
                       number_text(revision_m) + " m (its reach bound's divergence over its " +
                       number_text(horizon_s) + " s horizon); set safety.revision_m > 0");
    }
    reach_.push_back(*reach);
    revision_m_.push_back(revision_m);
    ticks_per_plan_step_.push_back(whole_ratio(horizon->dt_s, base_period_s,
                                               "the horizon's dt_s of agent '" + agent.name + "'"));
    start_.push_back(std::make_shared<const CommittedPlan>(starting_plan(agent, base_period_s)));
  }
  committed_ = start_;
  decision_periods_ = ticks_per_decision_;
  std::sort(decision_periods_.begin(), decision_periods_.end());
  decision_periods_.erase(std::unique(decision_periods_.begin(), decision_periods_.end()),
                          decision_periods_.end());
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
                             const std::optional<Eigen::VectorXd>& proposal, int tick) {
  auto& rolled = proposals_[static_cast<std::size_t>(i)];
  std::string& refusal = refusals_[static_cast<std::size_t>(i)];
  rolled.reset();
  refusal.clear();
  shares_[static_cast<std::size_t>(i)] = 0.0;
  parts_[static_cast<std::size_t>(i)].reset();
  parts_of_[static_cast<std::size_t>(i)] = std::make_unique<Parts>();
  if (!proposal) return;
  raw_[static_cast<std::size_t>(i)] = *proposal;
  try {
    rolled =
        CommittedPlan::build(agent.dynamics, agent.state, tick, *proposal,
                             ticks_per_plan_step_[static_cast<std::size_t>(i)], base_period_s_);
  } catch (const InputError& error) {
    refusal = error.what();
  }
}

void VerifiedPlans::check(int i, const MessageBoard& board, int tick,
                          const std::vector<Agent>& agents,
                          const ProposalHeardFn& proposal_heard) {
  const auto k = static_cast<std::size_t>(i);
  if (!proposals_[k]) return;
  refusals_[k] = why_refused(*proposals_[k], i, board, tick, agents, proposal_heard);
  if (refusals_[k].empty()) {
    shares_[k] = 1.0;
    return;
  }
  for (const double share : part_shares) {
    CommittedPlan part = part_of(i, *committed_[k], agents[k], tick, share);
    if (why_refused(part, i, board, tick, agents, proposal_heard).empty()) {
      parts_[k] = std::move(part);
      shares_[k] = share;
      return;
    }
  }
}

std::vector<const CommittedPlan*> VerifiedPlans::outcomes_of(int j, const Agent& agent,
                                                             int tick) const {
  const auto k = static_cast<std::size_t>(j);
  const CommittedPlan& committed = *committed_[k];
  Parts& parts = *parts_of_[k];
  std::call_once(parts.built, [&] {
    for (const double share : part_shares) {
      parts.plans.push_back(part_of(j, committed, agent, tick, share));
    }
  });
  std::vector<const CommittedPlan*> outcomes{&committed, &*proposals_[k]};
  for (const CommittedPlan& part : parts.plans) outcomes.push_back(&part);
  return outcomes;
}

CommittedPlan VerifiedPlans::part_of(int i, const CommittedPlan& committed, const Agent& agent,
                                     int tick, double share) const {
  const auto k = static_cast<std::size_t>(i);
  const Eigen::VectorXd& proposal = raw_[k];
  const int steps = static_cast<int>(proposal.size() / agent.dynamics->control_dim());
  const Eigen::VectorXd kept = committed.plan_from(tick, steps, ticks_per_plan_step_[k]);
  // Both lie in the control box, and so does every point between them.
  const Eigen::VectorXd part = kept + share * (proposal - kept);
  return CommittedPlan::build(agent.dynamics, agent.state, tick, part, ticks_per_plan_step_[k],
                              base_period_s_);
}

bool VerifiedPlans::goes_first(int i, int j, int tick) const {
  const auto t = static_cast<std::uint64_t>(tick);
  const std::uint64_t mine = derive_seed(seed_, static_cast<std::uint64_t>(i), t);
  const std::uint64_t theirs = derive_seed(seed_, static_cast<std::uint64_t>(j), t);
  return mine != theirs ? mine > theirs : i < j;
}

std::string VerifiedPlans::why_refused(const CommittedPlan& proposal, int i,
                                       const MessageBoard& board, int tick,
                                       const std::vector<Agent>& agents,
                                       const ProposalHeardFn& proposal_heard) const {
  const SafetySettings& safety = settings_;
  if (safety.floor_m) {
    if (const auto low = first_floor_breach(proposal, tick, *safety.floor_m)) {
      return "would descend to " + number_text(low->distance_m) + " m, below the floor of " +
             number_text(*safety.floor_m) + " m, at " + at_time(low->tick, base_period_s_);
    }
  }
  const double revision = revision_m_[static_cast<std::size_t>(i)];
  if (const auto stray = first_revision_breach(proposal, *committed_[static_cast<std::size_t>(i)],
                                               tick, revision)) {
    return "would move its plan " + number_text(stray->distance_m) +
           " m from its committed plan at " + at_time(stray->tick, base_period_s_) +
           (stray->holding ? " or later, holding" : "") +
           ", more than the " + number_text(revision) + " m a revision may (safety.revision_m)";
  }
  const int newest = newest_stamp(i, tick);
  const int n = static_cast<int>(agents.size());
  for (int j = 0; j < n; ++j) {
    if (j == i) continue;
    const auto k = static_cast<std::size_t>(j);
    const int period = ticks_per_decision_[k];
    const bool deciding = tick % period == 0;
    const bool together = deciding && !goes_first(i, j, tick);
    const auto too_close = [&](const Conflict& c, const std::string& whose) {
      return "would come within " + number_text(c.distance_m) + " m of " + agents[j].name + "'s " +
             whose + " at " + at_time(c.tick, base_period_s_) +
             (c.holding ? " or later, both holding" : "") + " (separation " +
             number_text(safety.separation_m) + " m)";
    };
    // j's proposal of this tick heard: it carries j's committed plan, so i knows that
    // exactly, and, where j goes first, what j may adopt: its committed plan, its
    // proposal, or a part of it.
    if (deciding && proposals_[k] && proposal_heard(j)) {
      const CommittedPlan& now = *committed_[k];
      // What j adopts is its committed plan or within revision_m of it.
      const double reach_m = together ? revision_m_[k] : 0.0;
      if (sphere_gap_m(proposal, now) > safety.separation_m + reach_m + safety_slack_m) continue;
      const std::vector<const CommittedPlan*> outcomes =
          together ? outcomes_of(j, agents[k], tick) : std::vector<const CommittedPlan*>{&now};
      for (const CommittedPlan* outcome : outcomes) {
        if (const auto c = first_conflict(proposal, *outcome, tick, safety.separation_m)) {
          return too_close(*c, outcome == &now ? "committed plan" : "proposal (or a part of it)");
        }
      }
      continue;
    }
    // Else what i last heard of j, its plan and when it was published (if nothing, j's
    // plan at the start, which every agent knows), in j's tube.
    const Mailbox* heard = board.heard(i, j);
    const bool known = heard && heard->plan;
    const CommittedPlan& plan = known ? *heard->plan : *start_[k];
    const int after_tick = known ? heard->published_after_tick : -1;
    // Where nothing is lost, a sender not heard when it would have been has stopped: it
    // dropped out before the first broadcast missing, and revises nothing after it. It
    // may still have adopted a plan at its decisions up to that broadcast's stamp, the
    // one that broadcast would have carried.
    const bool stopped = delivery_.silence_means_stopped && after_tick < newest;
    const int revised_through =
        stopped ? next_stamp_after(after_tick) : (together ? tick : tick - 1);
    const RevisionTube tube(reach_[k], revision_m_[k], base_period_s_, after_tick,
                            revised_through, period);
    // Plans whose spheres stay farther apart than the separation and the tube at its
    // widest cannot meet.
    if (sphere_gap_m(proposal, plan) > safety.separation_m + tube.widest_m() + safety_slack_m) {
      continue;
    }
    if (const auto c = first_conflict(proposal, plan, tube, tick, safety.separation_m)) {
      const double age_s = (tick - 1 - after_tick) * base_period_s_;
      return too_close(
          *c, "plan as last heard (" +
                  (known ? number_text(age_s) + " s old" : std::string("its start; never heard")) +
                  ", which it may have revised by " + number_text(tube.radius_m(c->tick)) +
                  " m there)");
    }
  }
  return {};
}

int VerifiedPlans::newest_stamp(int i, int tick) const {
  // Every agent publishes after each tick at which some agent decides (the loop's hear
  // phase, from tick 1 on), stamped with the tick before; the one at the start is
  // stamped -1. A broadcast reaches a receiver delay_rounds of its periods later.
  const int latest =
      tick - delivery_.delay_rounds * ticks_per_decision_[static_cast<std::size_t>(i)];
  int published = 0;  // the start's
  for (const int every : decision_periods_) {
    if (latest >= every) published = std::max(published, latest / every * every);
  }
  return published - 1;
}

int VerifiedPlans::next_stamp_after(int stamp) const {
  // The first tick after stamp + 1 at which some agent decides (the loop publishes then,
  // stamped with the tick before).
  int first = -1;
  for (const int every : decision_periods_) {
    const int tick = std::max(1, (stamp + 2 + every - 1) / every * every);
    first = first < 0 ? tick : std::min(first, tick);
  }
  return first - 1;
}

VerifiedPlans::Adoption VerifiedPlans::adopt(int i, const Agent& agent, int tick) {
  const auto k = static_cast<std::size_t>(i);
  const double share = shares_[k];
  Adoption adopted = Adoption::none;
  if (proposals_[k] && share >= 1.0) {
    committed_[k] = std::make_shared<const CommittedPlan>(std::move(*proposals_[k]));
    adopted = Adoption::whole;
  } else if (proposals_[k] && share > 0.0) {
    // Another process checked it and shared the share; the part is rebuilt here alike.
    if (!parts_[k]) parts_[k] = part_of(i, *committed_[k], agent, tick, share);
    committed_[k] = std::make_shared<const CommittedPlan>(std::move(*parts_[k]));
    adopted = Adoption::part;
  }
  proposals_[k].reset();
  parts_[k].reset();
  return adopted;
}

Eigen::VectorXd VerifiedPlans::control_at(int i, const Agent& agent, int tick) const {
  auto control = committed_[static_cast<std::size_t>(i)]->control_at(tick);
  if (!control) control = agent.dynamics->holding_control(agent.state, base_period_s_);
  return std::move(*control);
}

Eigen::VectorXd VerifiedPlans::plan_from(int i, int tick, int steps) const {
  return committed_[static_cast<std::size_t>(i)]->plan_from(
      tick, steps, ticks_per_plan_step_[static_cast<std::size_t>(i)]);
}

}  // namespace skein
