#include "skein/solvers/stopping_rule.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "skein/framework/error.hpp"

namespace skein::solvers {

void StoppingOptions::validate(const std::string& owner) const {
  if (max_generations < 1) {
    reject_option(owner, "max_generations", ">= 1", std::to_string(max_generations));
  }
  if (stall_generations < 0) {
    reject_option(owner, "stall_generations", ">= 0", std::to_string(stall_generations));
  }
  if (!(stall_tolerance >= 0.0)) {
    reject_option(owner, "stall_tolerance", ">= 0", format_option_value(stall_tolerance));
  }
  if (max_evaluations < 0) {
    reject_option(owner, "max_evaluations", ">= 0", std::to_string(max_evaluations));
  }
}

void ConvergenceTracker::record(const Fitness& best, long long evaluations,
                                const std::optional<Fitness>& best_searched) {
  const int generation = static_cast<int>(log_.size());
  if (!history_.empty() &&
      better(best, history_[static_cast<std::size_t>(iterations_to_best_)], tolerance_)) {
    iterations_to_best_ = generation;
  }
  // The search has reached the inherited best once the best no longer leads its own
  // points by more than the stall tolerance; the inherited point may still be there.
  const bool unreached = best_searched && !stalled_between(*best_searched, best);
  if (inherited_unreached_ && !unreached) stall_window_opened_ = generation;
  if (generation == 0 || inherited_unreached_) inherited_unreached_ = unreached;
  log_.push_back(best.cost);
  history_.push_back(best);
  evaluations_ = evaluations;
}

bool ConvergenceTracker::stalled_between(const Fitness& before, const Fitness& now) const {
  const bool was_feasible = is_feasible(before, tolerance_);
  const bool is_now_feasible = is_feasible(now, tolerance_);
  if (was_feasible && is_now_feasible) {
    return before.cost - now.cost <= options_.stall_tolerance * std::abs(before.cost);
  }
  if (is_now_feasible) return false;  // the first feasible point is progress
  if (was_feasible) return true;      // not reached: the best never gets worse
  return before.violation - now.violation <= options_.stall_tolerance * before.violation;
}

std::optional<SolveStatus> ConvergenceTracker::stop_reason() const {
  if (history_.empty()) return std::nullopt;
  const Fitness& best = history_.back();
  if (is_feasible(best, tolerance_) && best.cost <= options_.target_cost) {
    return SolveStatus::converged;
  }
  if (options_.max_evaluations > 0 &&
      evaluations_ + evaluations_per_generation_ > options_.max_evaluations) {
    return SolveStatus::evaluation_limit;
  }
  const int g = generation();
  const int window = options_.stall_generations;
  if (window > 0 && !inherited_unreached_ && g - stall_window_opened_ >= window &&
      stalled_between(history_[static_cast<std::size_t>(g - window)], best)) {
    return SolveStatus::stalled;
  }
  if (g >= options_.max_generations) return SolveStatus::iteration_limit;
  return std::nullopt;
}

SolveResult ConvergenceTracker::result(SolveStatus status, Eigen::VectorXd best, double cost,
                                       Eigen::MatrixXd final_population) const {
  SolveResult result;
  result.status = status;
  result.best = std::move(best);
  result.cost = cost;
  result.final_population = std::move(final_population);
  result.iterations = generation();
  result.iterations_to_best = iterations_to_best_;
  result.evaluations = evaluations_;
  result.best_cost_log = log_;
  if (!history_.empty() && !is_feasible(history_.back(), tolerance_)) {
    result.message = "no feasible point among " + std::to_string(evaluations_) +
                     " evaluations; least total violation " +
                     number_text(history_.back().violation);
  }
  return result;
}

}  // namespace skein::solvers
