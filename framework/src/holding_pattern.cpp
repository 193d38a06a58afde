#include "skein/framework/mpc/holding_pattern.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

namespace skein {

namespace {

using Plane = std::complex<double>;

Plane on_circle(const HoldingPattern& p) { return std::polar(p.radius_m, p.phase_rad); }

// The centres' horizontal offset, as a point of the plane (the height between the
// patterns, both level, is taken apart by the callers).
Plane centre_offset(const HoldingPattern& a, const HoldingPattern& b) {
  return {a.centre_m.x() - b.centre_m.x(), a.centre_m.y() - b.centre_m.y()};
}

// How far inside its circle a step's chord may pass: a chord spanning an angle t lies
// at least r cos(t / 2) from the centre.
double chord_radius_m(double radius_m, double turn_rad) {
  return radius_m * std::cos(std::min(std::abs(turn_rad), std::numbers::pi) / 2.0);
}

}  // namespace

Eigen::Vector3d HoldingPattern::position_m(long ticks) const {
  if (!moving()) return centre_m;
  const double angle = phase_rad + static_cast<double>(ticks) * turn_rad_per_tick;
  return centre_m + Eigen::Vector3d(radius_m * std::cos(angle), radius_m * std::sin(angle), 0.0);
}

HoldingPattern HoldingPattern::advanced(long ticks) const {
  HoldingPattern out = *this;
  if (moving()) {
    out.phase_rad =
        std::remainder(phase_rad + static_cast<double>(ticks) * turn_rad_per_tick, 2.0 * std::numbers::pi);
  }
  return out;
}

double least_distance_m(const HoldingPattern& a, const HoldingPattern& b) {
  const double height_m = a.centre_m.z() - b.centre_m.z();
  const double apart_m = std::abs(centre_offset(a, b));
  double across_m = 0.0;
  if (a.turn_rad_per_tick == b.turn_rad_per_tick) {
    // a - b = c + e^{i k t} w: a circle of radius |w| about c, its chords inside it.
    const double w_m = std::abs(on_circle(a) - on_circle(b));
    across_m = apart_m >= w_m ? apart_m - w_m
                              : std::max(0.0, chord_radius_m(w_m, a.turn_rad_per_tick) - apart_m);
  } else {
    // Each within its ring (between the chords' radius and the circle's) about its centre.
    across_m = std::max({0.0, apart_m - a.radius_m - b.radius_m,
                         chord_radius_m(a.radius_m, a.turn_rad_per_tick) - apart_m - b.radius_m,
                         chord_radius_m(b.radius_m, b.turn_rad_per_tick) - apart_m - a.radius_m});
  }
  return std::hypot(height_m, across_m);
}

double greatest_distance_m(const HoldingPattern& a, const HoldingPattern& b) {
  const double height_m = a.centre_m.z() - b.centre_m.z();
  const double apart_m = std::abs(centre_offset(a, b));
  const double across_m = a.turn_rad_per_tick == b.turn_rad_per_tick
                              ? apart_m + std::abs(on_circle(a) - on_circle(b))
                              : apart_m + a.radius_m + b.radius_m;
  return std::hypot(height_m, across_m);
}

}  // namespace skein
