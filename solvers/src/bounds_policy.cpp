#include "skein/solvers/bounds_policy.hpp"

#include <algorithm>

#include "skein/framework/error.hpp"
#include "skein/framework/options.hpp"

namespace skein::solvers {

BoundsPolicy parse_bounds_policy(const std::string& text, const std::string& owner) {
  if (text == "clip") return BoundsPolicy::clip;
  if (text == "reflect") return BoundsPolicy::reflect;
  if (text == "midpoint") return BoundsPolicy::midpoint;
  if (text == "resample") return BoundsPolicy::resample;
  reject_option(owner, "bounds", "one of clip, reflect, midpoint, resample", quote_input(text));
}

void validate_bounds_policy(const std::string& text, const std::string& owner) {
  static_cast<void>(parse_bounds_policy(text, owner));
}

void repair(BoundsPolicy policy, Eigen::Ref<Eigen::VectorXd> trial,
            const Eigen::Ref<const Eigen::VectorXd>& parent, const Eigen::VectorXd& lower,
            const Eigen::VectorXd& upper, Random& random) {
  for (Eigen::Index i = 0; i < trial.size(); ++i) {
    const double lo = lower[i];
    const double hi = upper[i];
    double& v = trial[i];
    if (v >= lo && v <= hi) continue;
    switch (policy) {
      case BoundsPolicy::clip:
        v = std::clamp(v, lo, hi);
        break;
      case BoundsPolicy::reflect:
        v = v < lo ? lo + (lo - v) : hi - (v - hi);
        v = std::clamp(v, lo, hi);  // a reflection can overshoot the far bound
        break;
      case BoundsPolicy::midpoint:
        v = v < lo ? 0.5 * (lo + parent[i]) : 0.5 * (hi + parent[i]);
        break;
      case BoundsPolicy::resample:
        v = random.uniform(lo, hi);
        break;
    }
  }
}

void sample_uniform(Eigen::Ref<Eigen::VectorXd> point, const Eigen::VectorXd& lower,
                    const Eigen::VectorXd& upper, Random& random) {
  for (Eigen::Index i = 0; i < point.size(); ++i) point[i] = random.uniform(lower[i], upper[i]);
}

}  // namespace skein::solvers
