#pragma once
// The stopping rule every evolutionary solver shares, and the per-generation log it
// keeps. A solve stops at the first of:
//   converged         best cost <= target_cost
//   evaluation_limit  another generation would take evaluations past max_evaluations
//                     (so the budget is never exceeded; the initial population is
//                     always evaluated)
//   stalled           best cost improved by no more than stall_tolerance * |best|
//                     over the last stall_generations generations, counted from the
//                     generation the search reached an inherited best (below)
//   iteration_limit   max_generations generations done
// Generation 0 is the initial population; "iterations to best" is the generation at
// which the final best cost was first reached (Fig. 9b's "iterations").
//
// An inherited best is not convergence. A warm start (pre-dmpc-de's shifted previous
// plan) can put in generation 0 a point far better than anything the search has found;
// then the best stays flat for many generations while the rest of the population is
// still closing in, and a stall window counted from generation 0 would end the solve
// with the previous plan unrefined. So while the backend reports that the best is an
// inherited point the search's own points have not come within stall_tolerance of,
// no generation counts towards a stall: the window opens at the generation they do
// (or the search beats it), and the solve runs at most max_generations. A backend
// without a warm start never reports one, and the rule is the plain window.
//
// On a problem with constraints "best" means best under the feasibility rule
// (feasibility_rule.hpp): while no feasible point is known the best is the least
// infeasible one, and a drop of its total violation by more than stall_tolerance of
// itself counts as improvement, as does the first feasible point; target_cost is met
// only by a feasible best. The log holds the best's cost either way: before the first
// feasible point that is the least infeasible point's cost, which can rise.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "skein/framework/optimization/options.hpp"
#include "skein/framework/optimization/solver.hpp"
#include "skein/solvers/feasibility_rule.hpp"

namespace skein::solvers {

struct StoppingOptions {
  int max_generations = 300;
  int stall_generations = 30;
  double stall_tolerance = 1e-6;
  long long max_evaluations = 0;  // 0: no budget beyond max_generations
  double target_cost = -std::numeric_limits<double>::infinity();

  template <class Visitor>
  void visit(Visitor& v) {
    v("max_generations", max_generations, "generation cap (paper: 300)");
    v("stall_generations", stall_generations,
      "stop when the best cost has not improved over this many generations (0: never)");
    v("stall_tolerance", stall_tolerance,
      "relative improvement below which a generation counts as no improvement");
    v("max_evaluations", max_evaluations, "objective evaluation budget (0: unlimited)");
    v("target_cost", target_cost, "stop as converged once the best cost is at or below this");
  }
  void validate(const std::string& owner) const;
};

class ConvergenceTracker {
 public:
  // `evaluations_per_generation`: what one more generation costs, for the budget;
  // `constraint_tolerance`: the feasibility rule's (FitnessEvaluator::tolerance()).
  ConvergenceTracker(const StoppingOptions& options, long long evaluations_per_generation,
                     double constraint_tolerance = 0.0)
      : options_(options),
        evaluations_per_generation_(evaluations_per_generation),
        tolerance_(constraint_tolerance) {}

  // Record the best after the initial population, then after each generation.
  // `best_searched`: while the best is an inherited point, the best of the points the
  // search found itself (nullopt once the inherited point is gone, or for a fresh start).
  void record(const Fitness& best, long long evaluations,
              const std::optional<Fitness>& best_searched = std::nullopt);
  void record(double best_cost, long long evaluations) {
    record(Fitness{best_cost, 0.0}, evaluations);
  }
  // The reason to stop now, if any.
  std::optional<SolveStatus> stop_reason() const;

  int generation() const { return static_cast<int>(log_.size()) - 1; }
  int iterations_to_best() const { return iterations_to_best_; }
  const std::vector<double>& log() const { return log_; }

  // The solve's result: the answer and final population the backend hands over, with
  // status, iterations, iterations_to_best, evaluations and the log from the tracker;
  // when the best recorded is infeasible, a message saying no feasible point was found
  // (Solver::solve then marks the answer `infeasible`, naming the worst constraint).
  SolveResult result(SolveStatus status, Eigen::VectorXd best, double cost,
                     Eigen::MatrixXd final_population) const;

 private:
  bool stalled_between(const Fitness& before, const Fitness& now) const;

  StoppingOptions options_;
  long long evaluations_per_generation_;
  double tolerance_;
  std::vector<double> log_;       // the best's cost per generation
  std::vector<Fitness> history_;  // the best's fitness per generation
  int iterations_to_best_ = 0;
  long long evaluations_ = 0;
  int stall_window_opened_ = 0;     // the generation the stall window counts from
  bool inherited_unreached_ = false;  // the best is inherited and the search is behind
};

}  // namespace skein::solvers
