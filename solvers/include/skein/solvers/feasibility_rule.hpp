#pragma once
// How the evolutionary backends compare two points of a problem with constraints:
// feasibility first (Deb, "An efficient constraint handling method for genetic
// algorithms", 2000). A point is feasible when its total violation is within the
// problem's constraint_tolerance(); then
//   - a feasible point beats an infeasible one,
//   - two feasible points compare by cost,
//   - two infeasible points compare by total violation, whatever their costs.
// No penalty weight is involved, so there is none to tune and no cost scale at which
// an infeasible point could look better than a feasible one.
//
// The total violation is sum_i max(0, c_i) + sum_j |h_j|, in the constraints' units;
// it is never below the worst single violation, so a point feasible under this rule
// also passes Solver::solve's check of the answer. A NaN constraint value counts as
// an infinite violation. On a problem without constraints every violation is 0 and
// every comparison is the plain cost comparison the backends made before (the same
// operator, so the same ties and the same NaN behaviour).
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "skein/framework/optimization/local_problem.hpp"

namespace skein::solvers {

struct Fitness {
  double cost = 0.0;
  double violation = 0.0;  // total violation, >= 0
};

inline bool is_feasible(const Fitness& point, double tolerance) {
  return point.violation <= tolerance;
}

// a strictly better than b under the rule (for feasible points: a.cost < b.cost).
inline bool better(const Fitness& a, const Fitness& b, double tolerance) {
  const bool a_feasible = is_feasible(a, tolerance);
  const bool b_feasible = is_feasible(b, tolerance);
  if (a_feasible && b_feasible) return a.cost < b.cost;
  if (a_feasible != b_feasible) return a_feasible;
  return a.violation < b.violation;
}

// a at least as good as b (for feasible points: a.cost <= b.cost), the test a DE trial
// passes to replace its target.
inline bool no_worse(const Fitness& a, const Fitness& b, double tolerance) {
  const bool a_feasible = is_feasible(a, tolerance);
  const bool b_feasible = is_feasible(b, tolerance);
  if (a_feasible && b_feasible) return a.cost <= b.cost;
  if (a_feasible != b_feasible) return a_feasible;
  return a.violation <= b.violation;
}

// The total violation of constraint `values` (the first `inequalities` kept <= 0, the
// rest at 0). `!(value <= 0)` is true for NaN, which must not pass as satisfied.
inline double total_violation(const Eigen::Ref<const Eigen::VectorXd>& values, int inequalities) {
  double total = 0.0;
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const double value = i < inequalities ? values[i] : std::abs(values[i]);
    if (!(value <= 0.0))
      total += std::isnan(value) ? std::numeric_limits<double>::infinity() : value;
  }
  return total;
}

// A population's fitness, one entry per member; `violations` stays all zero on a
// problem without constraints.
struct PopulationFitness {
  Eigen::VectorXd costs;
  Eigen::VectorXd violations;

  Fitness operator[](Eigen::Index i) const { return {costs[i], violations[i]}; }
  void set(Eigen::Index i, const Fitness& fitness) {
    costs[i] = fitness.cost;
    violations[i] = fitness.violation;
  }
  void resize(Eigen::Index size) {
    costs.resize(size);
    violations.setZero(size);
  }
  void swap(PopulationFitness& other) {
    costs.swap(other.costs);
    violations.swap(other.violations);
  }
};

// Evaluates cost and total violation. The constraints are evaluated only when the
// problem has some, into a work vector allocated once per solve: an unconstrained
// problem costs exactly one objective evaluation per point, as before.
class FitnessEvaluator {
 public:
  explicit FitnessEvaluator(const LocalProblem& problem)
      : problem_(problem),
        inequalities_(problem.inequality_constraint_count()),
        tolerance_(problem.constraint_count() > 0 ? problem.constraint_tolerance() : 0.0),
        values_(problem.constraint_count()) {}

  bool constrained() const { return values_.size() > 0; }
  // Violations at or below this are feasible (0 without constraints, where every
  // violation is exactly 0).
  double tolerance() const { return tolerance_; }

  Fitness operator()(const Eigen::Ref<const Eigen::VectorXd>& decision) {
    Fitness fitness{problem_.evaluate(decision), 0.0};
    if (constrained()) {
      problem_.evaluate_constraints(decision, values_);
      fitness.violation = total_violation(values_);
    }
    return fitness;
  }

  // Every column of `decisions` in one call of the problem's batch evaluation
  // (LocalProblem::evaluate_batch), into fitness[first], fitness[first + 1], ...: the
  // fitness the scalar call gives each, the same sums in the same order.
  void operator()(const Eigen::Ref<const Eigen::MatrixXd>& decisions, PopulationFitness& fitness,
                  Eigen::Index first = 0) {
    const Eigen::Index count = decisions.cols();
    costs_.resize(count);  // no allocation while the batch size stays the same
    batch_values_.resize(values_.size(), count);
    problem_.evaluate_batch(decisions, costs_, batch_values_);
    for (Eigen::Index k = 0; k < count; ++k) {
      fitness.set(first + k,
                  Fitness{costs_[k], constrained() ? total_violation(batch_values_.col(k)) : 0.0});
    }
  }

  bool better(const Fitness& a, const Fitness& b) const {
    return solvers::better(a, b, tolerance_);
  }
  bool no_worse(const Fitness& a, const Fitness& b) const {
    return solvers::no_worse(a, b, tolerance_);
  }

 private:
  double total_violation(const Eigen::Ref<const Eigen::VectorXd>& values) const {
    return solvers::total_violation(values, inequalities_);
  }

  const LocalProblem& problem_;
  int inequalities_;
  double tolerance_;
  Eigen::VectorXd values_;
  // The batch's work space, sized to the batch at hand: it allocates only when the
  // batch size changes (ga's children after its initial population).
  Eigen::VectorXd costs_;
  Eigen::MatrixXd batch_values_;
};

// The index of the best member under the rule, the first of equals, among members
// `first` on (pre-dmpc-de asks for the best apart from its inherited member 0).
// Without constraints it is costs.minCoeff's answer, computed by minCoeff itself.
inline Eigen::Index best_member(const PopulationFitness& population,
                                const FitnessEvaluator& evaluator, Eigen::Index first = 0) {
  const Eigen::Index size = population.costs.size();
  Eigen::Index best = first;
  if (!evaluator.constrained()) {
    population.costs.tail(size - first).minCoeff(&best);
    return best + first;
  }
  for (Eigen::Index i = first + 1; i < size; ++i) {
    if (evaluator.better(population[i], population[best])) best = i;
  }
  return best;
}

}  // namespace skein::solvers
