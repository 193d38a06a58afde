#include "skein/solvers/bounds_policy.hpp"

#include "skein/framework/error.hpp"
#include "skein/framework/optimization/options.hpp"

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

void sample_uniform(Eigen::Ref<Eigen::VectorXd> point, const Eigen::VectorXd& lower,
                    const Eigen::VectorXd& upper, Random& random) {
  for (Eigen::Index i = 0; i < point.size(); ++i) point[i] = random.uniform(lower[i], upper[i]);
}

}  // namespace skein::solvers
