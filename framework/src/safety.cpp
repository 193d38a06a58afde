#include "skein/framework/loop/safety.hpp"

#include <algorithm>
#include <cmath>

#include "skein/framework/mpc/terms/closest_approach.hpp"
#include "skein/framework/error.hpp"

namespace skein {

std::string_view to_string(SafetyScheme scheme) {
  switch (scheme) {
    case SafetyScheme::none:
      return "none";
    case SafetyScheme::verified:
      return "verified";
  }
  return "unknown";
}

void SafetySettings::validate() const {
  if (!on()) return;
  if (!std::isfinite(separation_m) || separation_m <= 0.0) {
    throw InputError("safety separation_m must be > 0 (got " + number_text(separation_m) + ")");
  }
  if (floor_m && !std::isfinite(*floor_m)) {
    throw InputError("safety floor_m must be finite (got " + number_text(*floor_m) + ")");
  }
  if (!std::isfinite(margin_m) || margin_m < 0.0) {
    throw InputError("safety margin_m must be >= 0 (got " + number_text(margin_m) + ")");
  }
  if (revision_m && (!std::isfinite(*revision_m) || *revision_m <= 0.0)) {
    throw InputError("safety revision_m must be > 0 (got " + number_text(*revision_m) + ")");
  }
}

std::string SafetySettings::describe() const {
  if (!on()) return "none";
  return std::string(to_string(scheme)) + ": separation " + number_text(separation_m) + " m" +
         (floor_m ? ", floor " + number_text(*floor_m) + " m" : std::string(", no floor")) +
         ", margin " + number_text(margin_m) + " m" +
         (revision_m ? ", revision " + number_text(*revision_m) + " m" : std::string());
}

namespace {

// The first tick from `from_tick` on at which the offset between the plans, or the
// path to it from the tick before, is closer than `limit_m(tick)` (which grows with the
// tick), up to `last`; from there on, where both are settled and the limit is
// limit_m(last), their holding patterns decide in closed form.
template <class Limit>
std::optional<Conflict> first_closer(const CommittedPlan& a, const CommittedPlan& b, int first,
                                     int last, Limit limit_m) {
  // Each tick's position, and the straight path to the next: a fixed wing's step moves
  // it along a straight segment, so two vehicles that cross between ticks are caught. A
  // model whose step strays from that chord has the path within its deviation of it.
  const double off_chords_m = a.chord_deviation_m() + b.chord_deviation_m();
  Eigen::Vector3d before = a.position_at(first) - b.position_at(first);
  if (before.norm() < limit_m(first)) return Conflict{first, before.norm()};
  for (int tick = first + 1; tick <= last; ++tick) {
    const Eigen::Vector3d offset = a.position_at(tick) - b.position_at(tick);
    const double limit = limit_m(tick);
    if (!certainly_apart(before, offset, limit + off_chords_m)) {
      const double closest = closest_approach_m(before, offset) - off_chords_m;
      if (closest < limit) return Conflict{tick, closest};
    }
    before = offset;
  }
  const HoldingPattern held_a = a.holding_at(last);
  const HoldingPattern held_b = b.holding_at(last);
  // Two plans at rest stay as the last tick left them.
  if (!held_a.moving() && !held_b.moving()) return std::nullopt;
  const double closest = least_distance_m(held_a, held_b) - off_chords_m;
  if (closest < limit_m(last)) return Conflict{last, closest, /*holding=*/true};
  return std::nullopt;
}

int first_shared_tick(const CommittedPlan& a, const CommittedPlan& b, int from_tick) {
  return std::max({from_tick, a.start_tick(), b.start_tick()});
}

// The tick from which both plans are in their holding patterns.
int both_settled_tick(const CommittedPlan& a, const CommittedPlan& b, int first) {
  return std::max({first, a.settled_tick(), b.settled_tick()});
}

}  // namespace

std::optional<Conflict> first_conflict(const CommittedPlan& a, const CommittedPlan& b,
                                       int from_tick, double distance_m) {
  return first_conflict(a, b, RevisionTube(), from_tick, distance_m);
}

RevisionTube::RevisionTube(ReachBound reach, double revision_m, double base_period_s,
                           int after_tick, int through_tick, int period_ticks)
    : reach_(reach),
      revision_m_(revision_m),
      base_period_s_(base_period_s),
      period_ticks_(period_ticks) {
  SKEIN_ASSERT(period_ticks >= 1, "an agent decides every tick at most");
  // The agent's decision ticks after `after_tick`, through `through_tick`.
  first_tick_ = after_tick < 0 ? 0 : (after_tick / period_ticks + 1) * period_ticks;
  if (through_tick >= first_tick_) revisions_ = (through_tick - first_tick_) / period_ticks + 1;
  const int last_revision = first_tick_ + std::max(0, revisions_ - 1) * period_ticks;
  // A revision's term reaches revision_m once the divergence since it does.
  const double widest_after_s = reach_.max_acceleration_mps2 > 0.0
                                    ? std::sqrt(revision_m / reach_.max_acceleration_mps2)
                                    : 0.0;
  widest_from_tick_ = last_revision + static_cast<int>(std::ceil(widest_after_s / base_period_s));
}

double RevisionTube::radius_m(int tick) const {
  if (revisions_ == 0 || tick < first_tick_) return 0.0;
  const int last_revision = first_tick_ + (revisions_ - 1) * period_ticks_;
  int q =
      std::min(last_revision, first_tick_ + (tick - first_tick_) / period_ticks_ * period_ticks_);
  double radius_m = 0.0;
  // The recent revisions, still limited by the divergence since them; every older one
  // counts revision_m in full.
  for (; q >= first_tick_; q -= period_ticks_) {
    const double apart_m = reach_.divergence_m((tick - q) * base_period_s_);
    if (apart_m >= revision_m_) break;
    radius_m += apart_m;
  }
  if (q >= first_tick_) radius_m += ((q - first_tick_) / period_ticks_ + 1) * revision_m_;
  return radius_m;
}

std::optional<Conflict> first_conflict(const CommittedPlan& a, const CommittedPlan& b,
                                       const RevisionTube& around_b, int from_tick,
                                       double distance_m) {
  // Past both settled ticks only the patterns move, and past widest_from_tick the tube
  // stops widening, so the last of them hands over to the closed form.
  const int first = first_shared_tick(a, b, from_tick);
  const int last = std::max(both_settled_tick(a, b, first), around_b.widest_from_tick());
  const double limit = distance_m + safety_slack_m;
  return first_closer(a, b, first, last, [&](int tick) { return limit + around_b.radius_m(tick); });
}

std::optional<Conflict> first_revision_breach(const CommittedPlan& proposal,
                                              const CommittedPlan& committed, int from_tick,
                                              double revision_m) {
  // Both plans are flown from one state at from_tick; a step's path stays within the
  // larger of its ends' distances (the same fraction of both steps) and the two paths'
  // deviations from their chords, so ticks suffice; then the patterns' farthest.
  const int first = first_shared_tick(proposal, committed, from_tick);
  const int last = both_settled_tick(proposal, committed, first);
  const double off_chords_m = proposal.chord_deviation_m() + committed.chord_deviation_m();
  for (int tick = first; tick <= last; ++tick) {
    // The path into `tick` (none into the first) may leave the chords by off_chords_m.
    const double apart_m = (proposal.position_at(tick) - committed.position_at(tick)).norm() +
                           (tick > first ? off_chords_m : 0.0);
    if (apart_m > revision_m) return Conflict{tick, apart_m};
  }
  const HoldingPattern held_proposal = proposal.holding_at(last);
  const HoldingPattern held_committed = committed.holding_at(last);
  if (held_proposal.moving() || held_committed.moving()) {
    const double farthest_m = greatest_distance_m(held_proposal, held_committed) + off_chords_m;
    if (farthest_m > revision_m) return Conflict{last, farthest_m, /*holding=*/true};
  }
  return std::nullopt;
}

std::optional<Conflict> first_floor_breach(const CommittedPlan& plan, int from_tick,
                                           double floor_m) {
  // A holding pattern is level: its altitude is the settled tick's.
  const int first = std::max(from_tick, plan.start_tick());
  for (int tick = first; tick <= std::max(first, plan.settled_tick()); ++tick) {
    const double up = plan.position_at(tick).z();
    if (up < floor_m + safety_slack_m) return Conflict{tick, up};
  }
  return std::nullopt;
}

}  // namespace skein
