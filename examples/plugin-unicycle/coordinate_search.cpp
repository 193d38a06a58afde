#include "coordinate_search.hpp"

#include <algorithm>

#include <skein/framework/error.hpp>
#include <skein/framework/optimization/options.hpp>

namespace unicycle {

void CoordinateSearchOptions::validate() const {
  const std::string owner = std::string("solver '") + CoordinateSearch::registered_name + "'";
  if (!(initial_step > 0.0 && initial_step <= 1.0)) {
    skein::reject_option(owner, "initial_step", "in (0, 1]", skein::number_text(initial_step));
  }
  if (!(min_step > 0.0 && min_step < initial_step)) {
    skein::reject_option(owner, "min_step", "in (0, initial_step)", skein::number_text(min_step));
  }
  if (!(shrink > 0.0 && shrink < 1.0)) {
    skein::reject_option(owner, "shrink", "in (0, 1)", skein::number_text(shrink));
  }
  if (max_evaluations < 1) {
    skein::reject_option(owner, "max_evaluations", ">= 1", std::to_string(max_evaluations));
  }
}

skein::SolverCapabilities CoordinateSearch::capabilities() const {
  skein::SolverCapabilities c;
  c.uses_previous_best = true;  // and nothing else: deterministic, no gradient, no constraints
  return c;
}

skein::SolveResult CoordinateSearch::do_solve(const skein::LocalProblem& problem,
                                              const skein::WarmStart& warm, std::uint64_t) {
  const Eigen::VectorXd& lower = problem.lower_bounds();
  const Eigen::VectorXd& upper = problem.upper_bounds();
  const Eigen::VectorXd range = upper - lower;

  skein::SolveResult result;
  result.best = warm.previous_best
                    ? Eigen::VectorXd(warm.previous_best->cwiseMax(lower).cwiseMin(upper))
                    : Eigen::VectorXd(0.5 * (lower + upper));
  result.cost = problem.evaluate(result.best);
  result.evaluations = 1;
  result.best_cost_log.push_back(result.cost);

  Eigen::VectorXd candidate = result.best;
  double step = options_.initial_step;
  while (true) {
    bool moved = false;
    for (Eigen::Index i = 0; i < problem.dimension(); ++i) {
      for (const double direction : {1.0, -1.0}) {
        if (result.evaluations >= options_.max_evaluations) break;
        candidate[i] = std::clamp(result.best[i] + direction * step * range[i], lower[i], upper[i]);
        if (candidate[i] == result.best[i]) continue;  // against the bound already
        const double cost = problem.evaluate(candidate);
        ++result.evaluations;
        if (cost < result.cost) {
          result.best[i] = candidate[i];
          result.cost = cost;
          moved = true;
          break;
        }
        candidate[i] = result.best[i];
      }
    }
    // One iteration is one sweep over every coordinate.
    ++result.iterations;
    result.best_cost_log.push_back(result.cost);
    if (moved) result.iterations_to_best = result.iterations;
    if (result.evaluations >= options_.max_evaluations) {
      result.status = skein::SolveStatus::evaluation_limit;
      break;
    }
    if (!moved) {
      step *= options_.shrink;
      if (step < options_.min_step) {
        result.status = skein::SolveStatus::converged;
        break;
      }
    }
  }
  return result;
}

}  // namespace unicycle
