#pragma once
// What an evolutionary solver does with a trial component outside its box, and how
// it samples the box. One policy per algorithm, chosen by option, implemented once.
#include <algorithm>
#include <string>

#include <Eigen/Core>

#include "skein/framework/random.hpp"

namespace skein::solvers {

enum class BoundsPolicy {
  clip,      // to the violated bound
  reflect,   // mirrored back inside at the violated bound
  midpoint,  // halfway between the parent's value and the violated bound (JADE/SHADE)
  resample,  // uniformly anew inside the box
};

// Parses "clip" | "reflect" | "midpoint" | "resample"; InputError names the option.
BoundsPolicy parse_bounds_policy(const std::string& text, const std::string& owner);
void validate_bounds_policy(const std::string& text, const std::string& owner);

// One component `v` outside [lo, hi] (or NaN) repaired by a policy that draws nothing
// (clip, reflect, midpoint; `resample` leaves `v` as it is). `parent` is the parent's
// value there.
inline double repaired_without_draws(BoundsPolicy policy, double v, double parent, double lo,
                                     double hi) {
  switch (policy) {
    case BoundsPolicy::clip:
      return std::clamp(v, lo, hi);
    case BoundsPolicy::reflect:
      v = v < lo ? lo + (lo - v) : hi - (v - hi);
      return std::clamp(v, lo, hi);  // a reflection can overshoot the far bound
    case BoundsPolicy::midpoint:
      return v < lo ? 0.5 * (lo + parent) : 0.5 * (hi + parent);
    case BoundsPolicy::resample:
      break;
  }
  return v;
}

// One component `v` outside [lo, hi] (or NaN) repaired. Only `resample` draws from
// `random`, so a backend that fuses the repair into its trial loop must not do so for
// it (the draws would move in the stream).
inline double repaired(BoundsPolicy policy, double v, double parent, double lo, double hi,
                       Random& random) {
  if (policy == BoundsPolicy::resample) return random.uniform(lo, hi);
  return repaired_without_draws(policy, v, parent, lo, hi);
}

// `v` itself when inside [lo, hi], else repaired.
inline double within_bounds(BoundsPolicy policy, double v, double parent, double lo, double hi,
                            Random& random) {
  if (v >= lo && v <= hi) return v;
  return repaired(policy, v, parent, lo, hi, random);
}

// Repairs every component of `trial` outside [lower, upper] in place, in index order.
// Inline (with raw pointers) because every trial of every evolutionary backend passes
// through it.
inline void repair(BoundsPolicy policy, double* trial, const double* parent, const double* lower,
                   const double* upper, Eigen::Index size, Random& random) {
  for (Eigen::Index i = 0; i < size; ++i) {
    trial[i] = within_bounds(policy, trial[i], parent[i], lower[i], upper[i], random);
  }
}

inline void repair(BoundsPolicy policy, Eigen::Ref<Eigen::VectorXd> trial,
                   const Eigen::Ref<const Eigen::VectorXd>& parent, const Eigen::VectorXd& lower,
                   const Eigen::VectorXd& upper, Random& random) {
  repair(policy, trial.data(), parent.data(), lower.data(), upper.data(), trial.size(), random);
}

// `point` with every component clipped into [lower, upper] (a warm start that left the
// box, e.g. after the bounds changed).
inline Eigen::VectorXd clipped_into_box(const Eigen::VectorXd& point, const Eigen::VectorXd& lower,
                                        const Eigen::VectorXd& upper) {
  return point.cwiseMax(lower).cwiseMin(upper);
}

// A point drawn uniformly from the box.
void sample_uniform(Eigen::Ref<Eigen::VectorXd> point, const Eigen::VectorXd& lower,
                    const Eigen::VectorXd& upper, Random& random);

}  // namespace skein::solvers
