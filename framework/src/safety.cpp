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
// straight path to it from the tick before, is closer than `limit_m(tick)` (which grows
// with the tick), up to `last_tick`, past which nothing changes.
template <class Limit>
std::optional<Conflict> first_closer(const CommittedPlan& a, const CommittedPlan& b, int first,
                                     int last, Limit limit_m) {
  // Each tick's position, and the straight path to the next: a fixed wing's step moves
  // it along a straight segment, so two vehicles that cross between ticks are caught.
  Eigen::Vector3d before = a.position_at(first) - b.position_at(first);
  if (before.norm() < limit_m(first)) return Conflict{first, before.norm()};
  for (int tick = first + 1; tick <= last; ++tick) {
    const Eigen::Vector3d offset = a.position_at(tick) - b.position_at(tick);
    const double limit = limit_m(tick);
    if (!certainly_apart(before, offset, limit)) {
      const double closest = closest_approach_m(before, offset);
      if (closest < limit) return Conflict{tick, closest};
    }
    before = offset;
  }
  return std::nullopt;
}

int first_shared_tick(const CommittedPlan& a, const CommittedPlan& b, int from_tick) {
  return std::max({from_tick, a.start_tick(), b.start_tick()});
}

}  // namespace

std::optional<Conflict> first_conflict(const CommittedPlan& a, const CommittedPlan& b,
                                       int from_tick, double distance_m) {
  // Past both rest ticks neither moves, so the last of them decides the rest.
  const int first = first_shared_tick(a, b, from_tick);
  const int last = std::max({first, a.rest_tick(), b.rest_tick()});
  const double limit = distance_m + safety_slack_m;
  return first_closer(a, b, first, last, [limit](int) { return limit; });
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
  // Past both rest ticks neither plan moves, and past widest_from_tick the tube stops
  // widening, so the last of them decides the rest.
  const int first = first_shared_tick(a, b, from_tick);
  const int last = std::max({first, a.rest_tick(), b.rest_tick(), around_b.widest_from_tick()});
  const double limit = distance_m + safety_slack_m;
  return first_closer(a, b, first, last, [&](int tick) { return limit + around_b.radius_m(tick); });
}

std::optional<Conflict> first_revision_breach(const CommittedPlan& proposal,
                                              const CommittedPlan& committed, int from_tick,
                                              double revision_m) {
  // Both plans are flown from one state at from_tick; a step's path stays within the
  // larger of its ends' distances (the same fraction of both steps), so ticks suffice.
  const int first = first_shared_tick(proposal, committed, from_tick);
  const int last = std::max({first, proposal.rest_tick(), committed.rest_tick()});
  for (int tick = first; tick <= last; ++tick) {
    const double apart_m = (proposal.position_at(tick) - committed.position_at(tick)).norm();
    if (apart_m > revision_m) return Conflict{tick, apart_m};
  }
  return std::nullopt;
}

std::optional<Conflict> first_floor_breach(const CommittedPlan& plan, int from_tick,
                                           double floor_m) {
  const int first = std::max(from_tick, plan.start_tick());
  for (int tick = first; tick <= std::max(first, plan.rest_tick()); ++tick) {
    const double up = plan.position_at(tick).z();
    if (up < floor_m + safety_slack_m) return Conflict{tick, up};
  }
  return std::nullopt;
}

}  // namespace skein
