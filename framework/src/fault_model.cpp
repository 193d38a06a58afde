#include "skein/framework/loop/fault_model.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "skein/framework/error.hpp"
#include "skein/framework/random.hpp"

namespace skein {

namespace {

// Stream tags: each kind of draw hashes its own tag in first, so the message-loss and
// solver-failure draws of the same (agent, step) are unrelated, and neither repeats a
// solver's own derive_seed(seed, agent, step) stream.
constexpr std::uint64_t kLossStream = 0x6d6573736167652dULL;     // "message-"
constexpr std::uint64_t kFailureStream = 0x736f6c7665722d66ULL;  // "solver-f"

// A uniform draw in [0, 1) from a counter: splitmix64 over the seed, the stream and the
// indices, 53 bits kept as Random::uniform keeps them.
double counter_uniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t a, std::uint64_t b,
                       std::uint64_t c) {
  std::uint64_t h = mix_seed(mix_seed(seed) ^ stream);
  h = mix_seed(h ^ a);
  h = mix_seed(h ^ b);
  h = mix_seed(h ^ c);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// Simulated times are sums of periods (0.1 + 0.1 + ... is not exactly 20): a dropout at
// 20 s must take effect at the tick whose time is 19.999999999999996.
bool at_or_after(double time_s, double threshold_s) {
  return time_s >= threshold_s - 1e-9 * std::max(1.0, std::abs(threshold_s));
}

// A message's "file:line: key '...': ", or the key alone when the settings were built in
// code rather than read from a scenario.
std::string prefix(const std::string& where, const char* key) {
  return (where.empty() ? std::string(key) : where) + ": ";
}

std::string percent_text(double probability) { return number_text(100.0 * probability) + " %"; }

}  // namespace

std::string describe(const FaultSettings& settings) {
  std::vector<std::string> parts;
  if (settings.message_loss_probability > 0.0) {
    parts.push_back(percent_text(settings.message_loss_probability) + " message loss");
  }
  if (settings.delay_steps > 0) {
    parts.push_back(std::to_string(settings.delay_steps) + "-step delay");
  }
  for (const auto& dropout : settings.dropouts) {
    parts.push_back(dropout.agent + " drops out at " + number_text(dropout.time_s) + " s");
  }
  if (settings.leader_loss_s) {
    parts.push_back("leader lost at " + number_text(*settings.leader_loss_s) + " s");
  }
  if (settings.solver_failure_probability > 0.0) {
    parts.push_back(percent_text(settings.solver_failure_probability) + " of solves fail");
  }
  return parts.empty() ? "no faults" : join(parts);
}

FaultModel::FaultModel(FaultSettings settings, std::uint64_t seed,
                       std::vector<std::string> agent_names, std::vector<std::string> roles)
    : settings_(std::move(settings)),
      seed_(seed),
      names_(std::move(agent_names)),
      dropout_time_s_(names_.size()) {
  SKEIN_ASSERT(roles.size() == names_.size(), "FaultModel needs one role per agent");
  // Settings built in code skip read_faults' range checks; a bad one is a caller's bug.
  SKEIN_ASSERT(
      settings_.message_loss_probability >= 0.0 && settings_.message_loss_probability <= 1.0,
      "message_loss_probability outside [0, 1]");
  SKEIN_ASSERT(
      settings_.solver_failure_probability >= 0.0 && settings_.solver_failure_probability <= 1.0,
      "solver_failure_probability outside [0, 1]");
  SKEIN_ASSERT(settings_.delay_steps >= 0 && settings_.delay_steps <= max_fault_delay_steps,
               "delay_steps outside [0, max_fault_delay_steps]");

  std::vector<int> leaders;
  for (std::size_t i = 0; i < roles.size(); ++i) {
    if (roles[i] == "leader") leaders.push_back(static_cast<int>(i));
  }
  if (leaders.size() == 1) leader_ = leaders.front();

  for (const auto& dropout : settings_.dropouts) {
    SKEIN_ASSERT(std::isfinite(dropout.time_s) && dropout.time_s >= 0.0,
                 "a dropout time must be finite and >= 0");
    const auto found = std::find(names_.begin(), names_.end(), dropout.agent);
    if (found == names_.end()) {
      throw InputError(prefix(dropout.where, "faults.dropouts") + "unknown agent " +
                       quote_input(dropout.agent) + "; valid: " + join(names_));
    }
    auto& time = dropout_time_s_[static_cast<std::size_t>(found - names_.begin())];
    if (time) {
      throw InputError(prefix(dropout.where, "faults.dropouts") + "agent " +
                       quote_input(dropout.agent) + " drops out twice (at " + number_text(*time) +
                       " s and " + number_text(dropout.time_s) + " s); give it once");
    }
    time = dropout.time_s;
  }

  if (settings_.leader_loss_s) {
    SKEIN_ASSERT(std::isfinite(*settings_.leader_loss_s) && *settings_.leader_loss_s >= 0.0,
                 "leader_loss_s must be finite and >= 0");
    if (!leader_) {
      std::vector<std::string> named;
      for (int index : leaders) named.push_back(names_[static_cast<std::size_t>(index)]);
      throw InputError(
          prefix(settings_.leader_loss_where, "faults.leader_loss_s") +
          "a leader loss needs exactly one agent with the role 'leader'; this run has " +
          (leaders.empty() ? std::string("none")
                           : std::to_string(leaders.size()) + " (" + join(named) + ")") +
          "; use faults.dropouts to drop an agent by name");
    }
    auto& time = dropout_time_s_[static_cast<std::size_t>(*leader_)];
    time = time ? std::min(*time, *settings_.leader_loss_s) : *settings_.leader_loss_s;
  }
}

bool FaultModel::any() const {
  return settings_.message_loss_probability > 0.0 || settings_.delay_steps > 0 ||
         !settings_.dropouts.empty() || settings_.leader_loss_s.has_value() ||
         settings_.solver_failure_probability > 0.0;
}

bool FaultModel::lost(int sender, int receiver, long long round) const {
  const double p = settings_.message_loss_probability;
  if (p <= 0.0) return false;
  // u is in [0, 1), so p = 1 loses every message.
  return counter_uniform(seed_, kLossStream, static_cast<std::uint64_t>(sender),
                         static_cast<std::uint64_t>(receiver),
                         static_cast<std::uint64_t>(round)) < p;
}

std::optional<double> FaultModel::dropout_time_s(int agent) const {
  SKEIN_ASSERT(agent >= 0 && agent < agent_count(), "FaultModel: agent id out of range");
  return dropout_time_s_[static_cast<std::size_t>(agent)];
}

bool FaultModel::dropped(int agent, double time_s) const {
  const auto time = dropout_time_s(agent);
  return time && at_or_after(time_s, *time);
}

bool FaultModel::solver_fails(int agent, long long step) const {
  const double p = settings_.solver_failure_probability;
  if (p <= 0.0) return false;
  // The third counter is fixed: a solve has one agent, not a sender and a receiver.
  return counter_uniform(seed_, kFailureStream, static_cast<std::uint64_t>(agent),
                         static_cast<std::uint64_t>(step), 0) < p;
}

}  // namespace skein
