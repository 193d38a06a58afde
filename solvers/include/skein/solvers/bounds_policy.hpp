#pragma once
// What an evolutionary solver does with a trial component outside its box, and how
// it samples the box. One policy per algorithm, chosen by option, implemented once.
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

// Repairs every component of `trial` outside [lower, upper] in place.
void repair(BoundsPolicy policy, Eigen::Ref<Eigen::VectorXd> trial,
            const Eigen::Ref<const Eigen::VectorXd>& parent, const Eigen::VectorXd& lower,
            const Eigen::VectorXd& upper, Random& random);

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
