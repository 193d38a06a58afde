#include "leader_takeover.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "agent_costs.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/wire.hpp"

namespace skein::formation {

namespace {

// Copies the weight and switch of every term `from` also carries: the scenario's
// `costs:` settings, applied once to the agents' own costs, hold for the swapped ones.
void copy_settings(const Cost& from, Cost& to) {
  for (const auto& entry : to.entries()) {
    const std::string name = entry.term->name();
    if (!from.contains(name)) continue;
    to.set_weight(name, from.weight(name));
    to.set_enabled(name, from.enabled(name));
  }
}

// Decision rounds of `dt_s` since the broadcast a vehicle uses was its sender's newest.
// The loop ages a broadcast from the base tick after it was sent, so the newest one of a
// sender deciding every dt_s is up to dt_s - base_period_s old: whole rounds count.
long long rounds_silent(const NeighbourWord& heard, double dt_s) {
  return static_cast<long long>(std::floor(heard.age_s / dt_s + 1e-9));
}

}  // namespace

LeadView view_lead(int self, int step, double dt_s, double timeout_s,
                   std::span<const NeighbourWord> heard) {
  LeadView view;
  if (self == 0) {
    // The leader decides, so it is alive: its broadcast of this step is heard fresh at
    // step + 1.
    view.heartbeat = step + 2;
    return view;
  }
  for (const auto& neighbour : heard)
    view.heartbeat = std::max<long long>(view.heartbeat, neighbour.mode);
  if (view.heartbeat == 0) return view;  // never heard of the leader: no takeover
  const double heartbeat_age_s = static_cast<double>(step + 1 - view.heartbeat) * dt_s;
  view.leader_lost = heartbeat_age_s > timeout_s;
  if (!view.leader_lost) return view;
  view.leader = self;
  for (const auto& neighbour : heard) {
    if (neighbour.agent_id > 0 &&
        static_cast<double>(rounds_silent(neighbour, dt_s)) * dt_s <= timeout_s) {
      view.leader = std::min(view.leader, neighbour.agent_id);
    }
  }
  return view;
}

void TakeoverCosts::set_applied(int agent, std::shared_ptr<const Cost> cost) {
  if (static_cast<int>(applied_.size()) <= agent)
    applied_.resize(static_cast<std::size_t>(agent) + 1);
  applied_[static_cast<std::size_t>(agent)] = std::move(cost);
}

Eigen::Vector3d TakeoverCosts::slot_m(int agent) const {
  return agent == 0 ? Eigen::Vector3d::Zero()
                    : config_->wing_slots_m[static_cast<std::size_t>(agent - 1)];
}

std::shared_ptr<const Cost> TakeoverCosts::cost(int self, int leader) const {
  SKEIN_ASSERT(self < static_cast<int>(applied_.size()) && applied_[self] && applied_[0],
               "takeover costs are read after every agent's cost is applied");
  if (leader == 0) return applied_[self];
  const Vehicle& vehicle = config_->vehicles[static_cast<std::size_t>(self)];
  if (self == leader) {
    auto lead = leader_cost(*config_, vehicle);
    copy_settings(*applied_[0], *lead);
    return lead;
  }
  auto wing = wing_cost(*config_, vehicle, slot_m(self) - slot_m(leader), leader);
  copy_settings(*applied_[self], *wing);
  return wing;
}

LeaderTakeover::LeaderTakeover(int self, std::shared_ptr<const TakeoverCosts> costs,
                               std::unique_ptr<MpcController> mpc)
    : self_(self), costs_(std::move(costs)), mpc_(std::move(mpc)) {
  SKEIN_ASSERT(costs_ && mpc_, "LeaderTakeover needs its costs and an MPC controller");
}

Prediction LeaderTakeover::initial_broadcast(const Eigen::VectorXd& state, double time_s) const {
  Prediction out = mpc_->initial_broadcast(state, time_s);
  out.mode = self_ == 0 ? 1 : 0;  // the leader's first word is heard fresh at step 0
  return out;
}

NeighbourInterest LeaderTakeover::neighbour_interest(const ControlInput& input) const {
  NeighbourInterest interest = mpc_->neighbour_interest(input);
  const LeadView view = view_lead(self_, input.step, mpc_->period_s(),
                                  costs_->config().leader_timeout_s, input.heard);
  if (view.leader != self_) interest.merge(NeighbourInterest::only({view.leader}));
  return interest;
}

void LeaderTakeover::save_state(wire::Writer& out) const {
  out.put(leader_);
  out.put(unheard_);
  mpc_->save_state(out);
}

void LeaderTakeover::restore_state(wire::Reader& in) {
  const int leader = in.get<int>();
  unheard_ = in.get<bool>();
  if (leader != leader_) follow(leader);
  mpc_->restore_state(in);
}

void LeaderTakeover::follow(int leader) {
  leader_ = leader;
  auto& cached = cost_by_leader_[leader_];
  if (!cached) cached = costs_->cost(self_, leader_);
  mpc_->set_cost(cached);
}

ControlDecision LeaderTakeover::decide(const ControlInput& input) {
  const Config& config = costs_->config();
  const double timeout_s = config.leader_timeout_s;
  const double dt_s = mpc_->period_s();
  const LeadView view = view_lead(self_, input.step, dt_s, timeout_s, input.heard);
  const auto name = [&](int agent) {
    return config.vehicles[static_cast<std::size_t>(agent)].name;
  };
  std::vector<std::string> events;
  if (view.leader != leader_) {
    follow(view.leader);
    unheard_ = false;
    events.push_back(std::string(kTakeoverEvent) + name(leader_) + std::string(kTakeoverSuffix));
  }
  if (leader_ != self_) {
    const auto heard =
        std::find_if(input.heard.begin(), input.heard.end(),
                     [&](const NeighbourWord& n) { return n.agent_id == leader_; });
    // Only a leader heard before can fall silent; one never heard gets the summary's
    // warning instead.
    const bool silent = heard != input.heard.end() &&
                        static_cast<double>(rounds_silent(*heard, dt_s)) * dt_s > timeout_s;
    if (silent != unheard_) {
      unheard_ = silent;
      events.push_back(std::string(silent ? kUnheardEvent : kHeardEvent) + name(leader_));
    }
  }
  ControlDecision decision = mpc_->decide(input);
  decision.broadcast.mode =
      static_cast<int>(std::min<long long>(view.heartbeat, std::numeric_limits<int>::max()));
  decision.events.insert(decision.events.begin(), events.begin(), events.end());
  return decision;
}

std::optional<std::string> takeover_leader(std::string_view event) {
  if (!event.starts_with(kTakeoverEvent) || !event.ends_with(kTakeoverSuffix)) return std::nullopt;
  event.remove_prefix(kTakeoverEvent.size());
  event.remove_suffix(kTakeoverSuffix.size());
  return std::string(event);
}

}  // namespace skein::formation
