#pragma once
// Safety scheme: how the DMPC loop keeps every pair of agents at least separation_m
// apart, and every agent at or above floor_m, at every simulated tick, whichever solver
// runs (docs/reliability.md, "Safety by construction", has the argument).
//
// `verified`: every agent flies a committed plan (committed_plan.hpp) that ends at
// rest. Agents solve in parallel as before, against the committed plans their
// neighbours broadcast; a solver's answer is only a proposal. The loop adopts proposal
// P_i at a decision tick only if, tick by tick from now until both are at rest, P_i
// keeps separation_m from the committed plan of every agent i hears and from the
// proposal of every agent with a lower id that i hears at this tick, and keeps
// floor_m. Otherwise agent i keeps its committed plan (a `safety_fallback` event).
// Committed plans are pairwise safe at the start (checked; a start that is not is an
// error) and each adoption keeps them so, so the flown trajectories are.
//
// `none`: the solvers' answers are flown as they are (the paper's scheme).
#include <optional>
#include <string>
#include <string_view>

#include "skein/framework/loop/committed_plan.hpp"
#include "skein/framework/mpc/position_selector.hpp"

namespace skein {

enum class SafetyScheme { none, verified };
std::string_view to_string(SafetyScheme scheme);

struct SafetySettings {
  SafetyScheme scheme = SafetyScheme::none;
  double separation_m = 0.0;      // D: no two agents closer at any tick
  std::optional<double> floor_m;  // no agent lower (position up) at any tick
  // The solvers' constraints ask for separation_m + margin_m from the neighbours'
  // committed plans (and floor_m + margin_m), so that proposals made at the same time
  // still pass against each other; the check itself uses separation_m.
  double margin_m = 0.0;

  bool on() const { return scheme != SafetyScheme::none; }
  // "none", or "verified: separation 5 m, floor 20 m, margin 5 m".
  std::string describe() const;
  // InputError naming the setting unless the scheme is none or the distances are
  // finite, separation_m > 0 and margin_m >= 0.
  void validate() const;
};

// What a problem knows of its own safety needs (ProblemInstance::safety_defaults): the
// least distance its vehicles must keep, the lowest they may fly, and which state
// components are the position, for the constraints the scheme adds to every agent's
// problem. A scenario's `safety:` keys override the distances.
struct SafetyDefaults {
  std::optional<double> separation_m;
  std::optional<double> floor_m;
  std::optional<PositionSelector> position;
};

// The slack below which the check counts a distance as too close, so that rounding in
// a model's last braking step (at most 1e-12 m) can never take it under the limit.
inline constexpr double safety_slack_m = 1e-6;

// Where two committed plans first come closer than `distance_m`, from `from_tick` on:
// at a tick, or on the straight path between two ticks (closest_approach.hpp), which is
// how a fixed wing's step moves it; `tick` is the tick that ends that path.
struct Conflict {
  int tick = 0;
  double distance_m = 0.0;  // separation, or altitude for a floor breach
};
std::optional<Conflict> first_conflict(const CommittedPlan& a, const CommittedPlan& b,
                                       int from_tick, double distance_m);
// Where a committed plan first goes below `floor_m`, from `from_tick` on.
std::optional<Conflict> first_floor_breach(const CommittedPlan& plan, int from_tick,
                                           double floor_m);

}  // namespace skein
