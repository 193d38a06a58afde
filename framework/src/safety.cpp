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
}

std::string SafetySettings::describe() const {
  if (!on()) return "none";
  return std::string(to_string(scheme)) + ": separation " + number_text(separation_m) + " m" +
         (floor_m ? ", floor " + number_text(*floor_m) + " m" : std::string(", no floor")) +
         ", margin " + number_text(margin_m) + " m";
}

std::optional<Conflict> first_conflict(const CommittedPlan& a, const CommittedPlan& b,
                                       int from_tick, double distance_m) {
  // Past both rest ticks neither moves, so the last of them decides the rest.
  const int first = std::max({from_tick, a.start_tick(), b.start_tick()});
  const int last = std::max({first, a.rest_tick(), b.rest_tick()});
  const double limit = distance_m + safety_slack_m;
  // Each tick's position, and the straight path to the next: a fixed wing's step moves
  // it along a straight segment, so two vehicles that cross between ticks are caught.
  Eigen::Vector3d before = a.position_at(first) - b.position_at(first);
  if (before.norm() < limit) return Conflict{first, before.norm()};
  for (int tick = first + 1; tick <= last; ++tick) {
    const Eigen::Vector3d offset = a.position_at(tick) - b.position_at(tick);
    if (!certainly_apart(before, offset, limit)) {
      const double closest = closest_approach_m(before, offset);
      if (closest < limit) return Conflict{tick, closest};
    }
    before = offset;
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
