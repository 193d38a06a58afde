#pragma once
// Safety scheme: how the DMPC loop keeps every pair of agents at least separation_m
// apart, and every agent at or above floor_m, at every simulated tick, whichever solver
// runs and whatever messages are lost or late (docs/reliability.md, "Safety by
// construction", has the argument).
//
// `verified`: every agent flies a committed plan (committed_plan.hpp) that ends at
// rest. Agents solve in parallel as before, against the committed plans their
// neighbours broadcast; a solver's answer is only a proposal. A proposal is adopted
// only if it is a *bounded revision*, within revision_m of the agent's committed plan
// at every tick, and keeps separation_m from every other agent's *tube*: the plan the
// agent last heard from it, widened by what that agent may have revised since (a
// RevisionTube). Silence widens a tube; it does not veto. Of two agents deciding at the
// same tick, one (by a priority that rotates with the tick) also counts the other's
// revision at this tick, so that two proposals made together pass against each other
// without either hearing the other's. Otherwise the agent keeps its committed plan (a
// `safety_fallback` event). Committed plans are pairwise safe at the start (checked; a
// start that is not is an error) and each adoption keeps them so, so the flown
// trajectories are.
//
// `none`: the solvers' answers are flown as they are (the paper's scheme).
#include <optional>
#include <string>
#include <string_view>

#include "skein/framework/loop/committed_plan.hpp"
#include "skein/framework/mpc/dynamics.hpp"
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
  // The bounded revision: how far an adopted plan may be from the committed plan it
  // replaces at any tick. nullopt: each agent's own, its reach bound's divergence over
  // its prediction horizon (A H^2: as far as the model can move a plan within the
  // horizon), so that a revision may re-plan the horizon as freely as the model allows.
  std::optional<double> revision_m;

  bool on() const { return scheme != SafetyScheme::none; }
  // "none", or "verified: separation 5 m, floor 20 m, margin 5 m" (and ", revision
  // 45 m" where it is set).
  std::string describe() const;
  // InputError naming the setting unless the scheme is none or the distances are
  // finite, separation_m > 0, margin_m >= 0 and revision_m > 0.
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
// how a fixed wing's step moves it, widened by each model's deviation from that chord
// (ReachBound::chord_deviation_m); `tick` is the tick that ends that path. Once both
// plans hold their patterns, the patterns' closed form covers every later tick.
struct Conflict {
  int tick = 0;
  double distance_m = 0.0;  // separation, or altitude for a floor breach
  // Found in the holding patterns' closed form (holding_pattern.hpp): somewhere from
  // `tick` on, while both plans hold, and distance_m is a bound rather than a sample.
  bool holding = false;
};
std::optional<Conflict> first_conflict(const CommittedPlan& a, const CommittedPlan& b,
                                       int from_tick, double distance_m);

// How far an agent's committed plan may be, at each tick, from the plan of it that a
// receiver last heard: one term for each tick after that plan at which the agent may
// have adopted a revision, each at most revision_m (the bounded revision) and at most
// the reach bound's divergence since that tick (a revision leaves from the state the
// plan it replaces reached there). Reads only the heard plan's time and common
// knowledge: the agent's decision ticks, its reach bound and its revision_m.
class RevisionTube {
 public:
  RevisionTube() = default;  // no revision since: the heard plan itself
  // The agent's revisions at its decision ticks (every `period_ticks`) after `after_tick`
  // (the heard plan's stamp; -1 for its plan at the start), through `through_tick`.
  RevisionTube(ReachBound reach, double revision_m, double base_period_s, int after_tick,
               int through_tick, int period_ticks);

  double radius_m(int tick) const;
  double widest_m() const { return static_cast<double>(revisions_) * revision_m_; }
  // From this tick on the radius is widest_m().
  int widest_from_tick() const { return widest_from_tick_; }
  int revisions() const { return revisions_; }

 private:
  ReachBound reach_;
  double revision_m_ = 0.0;
  double base_period_s_ = 0.0;
  int first_tick_ = 0;  // the earliest revision's tick
  int period_ticks_ = 1;
  int revisions_ = 0;
  int widest_from_tick_ = 0;
};

// Where plan `a` first comes closer than `distance_m` to the tube around plan `b`, from
// `from_tick` on: at a tick, or on the straight path between two ticks (a point of a
// path whose ends lie within r of b's ends lies within r of b's path at the same
// fraction of the step, so the tube's larger end radius covers the step).
std::optional<Conflict> first_conflict(const CommittedPlan& a, const CommittedPlan& b,
                                       const RevisionTube& around_b, int from_tick,
                                       double distance_m);
// Where `proposal` first strays more than `revision_m` from `committed`, from
// `from_tick` on; `distance_m` is how far.
std::optional<Conflict> first_revision_breach(const CommittedPlan& proposal,
                                              const CommittedPlan& committed, int from_tick,
                                              double revision_m);
// Where a committed plan first goes below `floor_m`, from `from_tick` on.
std::optional<Conflict> first_floor_breach(const CommittedPlan& plan, int from_tick,
                                           double floor_m);

}  // namespace skein
