#include "skein/solvers/stopping_rule.hpp"

#include <cmath>
#include <utility>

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

void ConvergenceTracker::record(double best_cost, long long evaluations) {
  if (!log_.empty() && best_cost < log_[static_cast<std::size_t>(iterations_to_best_)]) {
    iterations_to_best_ = static_cast<int>(log_.size());
  }
  log_.push_back(best_cost);
  evaluations_ = evaluations;
}

std::optional<SolveStatus> ConvergenceTracker::stop_reason() const {
  if (log_.empty()) return std::nullopt;
  const double best = log_.back();
  if (best <= options_.target_cost) return SolveStatus::converged;
  if (options_.max_evaluations > 0 &&
      evaluations_ + evaluations_per_generation_ > options_.max_evaluations) {
    return SolveStatus::evaluation_limit;
  }
  const int g = generation();
  const int window = options_.stall_generations;
  if (window > 0 && g >= window) {
    const double before = log_[static_cast<std::size_t>(g - window)];
    if (before - best <= options_.stall_tolerance * std::abs(before)) return SolveStatus::stalled;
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
  return result;
}

}  // namespace skein::solvers
