#pragma once
// HoldingPattern: where the tail of a committed plan (safety.hpp) settles for ever. Either
// rest (a point: radius 0, no turn), or a level circle flown a fixed angle per tick, as a
// fixed wing with a stall speed loiters: each tick's position lies on the circle, and a
// step that moves along the chord between two of them (an Euler step) stays inside it.
//
// The safety checks need the whole future of two plans, which a circle makes endless;
// the bounds below give it in closed form instead of tick by tick.
#include <Eigen/Core>

namespace skein {

struct HoldingPattern {
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();  // the circle's, at the pattern's altitude
  double radius_m = 0.0;           // of the circle through the positions at the ticks
  double phase_rad = 0.0;          // where the position is now, about the centre (0 = east)
  double turn_rad_per_tick = 0.0;  // signed: counter-clockwise > 0

  // Rest at a point.
  static HoldingPattern rest_at(const Eigen::Vector3d& position_m) { return {position_m}; }
  bool moving() const { return radius_m > 0.0; }
  // The position `ticks` ticks from now.
  Eigen::Vector3d position_m(long ticks) const;
  // The same pattern `ticks` ticks from now.
  HoldingPattern advanced(long ticks) const;
};

// Lower and upper bounds on the distance between two agents flying their holding patterns
// (both as they are at one tick), over that tick, every later one, and the chords between
// them. Where both turn alike their offset itself moves on a circle (of radius |w| about
// the centres' offset c), so the bounds are exact at the extremes: | |c| - |w| | and
// |c| + |w| (the lower one less the chords' sag where the offset circles the origin);
// otherwise each position stays within its own circle's ring.
double least_distance_m(const HoldingPattern& a, const HoldingPattern& b);
double greatest_distance_m(const HoldingPattern& a, const HoldingPattern& b);

}  // namespace skein
