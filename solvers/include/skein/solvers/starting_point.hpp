#pragma once
// Where a local (single-point) backend starts: the warm start's shifted previous plan,
// clipped into the box, or the middle of the box when there is none (the first step).
#include <Eigen/Core>

#include "skein/framework/optimization/local_problem.hpp"
#include "skein/framework/optimization/solver.hpp"
#include "skein/solvers/bounds_policy.hpp"

namespace skein::solvers {

inline Eigen::VectorXd starting_point(const LocalProblem& problem, const WarmStart& warm_start) {
  const Eigen::VectorXd& lower = problem.lower_bounds();
  const Eigen::VectorXd& upper = problem.upper_bounds();
  if (warm_start.previous_best) return clipped_into_box(*warm_start.previous_best, lower, upper);
  return 0.5 * (lower + upper);
}

}  // namespace skein::solvers
