#include "skein/framework/optimization/local_problem.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "skein/framework/error.hpp"

namespace skein {

double LocalProblem::evaluate_with_gradient(const Eigen::Ref<const Eigen::VectorXd>&,
                                            Eigen::Ref<Eigen::VectorXd>) const {
  throw Error(label() + " offers no gradient");
}

double LocalProblem::evaluate_with_hessian(const Eigen::Ref<const Eigen::VectorXd>&,
                                           Eigen::Ref<Eigen::VectorXd>,
                                           Eigen::Ref<Eigen::MatrixXd>) const {
  throw Error(label() + " offers no Hessian");
}

void LocalProblem::evaluate_constraints(const Eigen::Ref<const Eigen::VectorXd>&,
                                        Eigen::Ref<Eigen::VectorXd> values) const {
  if (constraint_count() > 0) throw Error(label() + " declares constraints but evaluates none");
  values.resize(0);
}

void LocalProblem::evaluate_constraint_jacobian(const Eigen::Ref<const Eigen::VectorXd>&,
                                                Eigen::Ref<Eigen::VectorXd>,
                                                Eigen::Ref<Eigen::MatrixXd>) const {
  throw Error(label() + " offers no constraint Jacobian");
}

void LocalProblem::evaluate_constraint_hessian(const Eigen::Ref<const Eigen::VectorXd>&,
                                               const Eigen::Ref<const Eigen::VectorXd>&,
                                               Eigen::Ref<Eigen::MatrixXd>) const {
  throw Error(label() + " offers no constraint Hessian");
}

std::string LocalProblem::constraint_label(int index) const {
  return "constraint " + std::to_string(index);
}

void LocalProblem::check_batch_shapes(const Eigen::Ref<const Eigen::MatrixXd>& decisions,
                                      const Eigen::Ref<Eigen::VectorXd>& costs,
                                      const Eigen::Ref<Eigen::MatrixXd>& constraint_values) const {
  SKEIN_ASSERT(decisions.rows() == dimension() && costs.size() == decisions.cols(),
               "batch evaluation: decisions must be dimension() x count, costs count long");
  SKEIN_ASSERT(constraint_count() == 0 || (constraint_values.rows() == constraint_count() &&
                                           constraint_values.cols() == decisions.cols()),
               "batch evaluation: constraint values must be constraint_count() x count");
}

void LocalProblem::evaluate_batch(const Eigen::Ref<const Eigen::MatrixXd>& decisions,
                                  Eigen::Ref<Eigen::VectorXd> costs,
                                  Eigen::Ref<Eigen::MatrixXd> constraint_values) const {
  check_batch_shapes(decisions, costs, constraint_values);
  const bool constrained = constraint_count() > 0;
  for (Eigen::Index k = 0; k < decisions.cols(); ++k) {
    costs[k] = evaluate(decisions.col(k));
    if (constrained) evaluate_constraints(decisions.col(k), constraint_values.col(k));
  }
}

LocalProblem::Violation LocalProblem::constraint_violation(
    const Eigen::Ref<const Eigen::VectorXd>& decision) const {
  Violation worst;
  const int count = constraint_count();
  if (count == 0) return worst;
  Eigen::VectorXd values(count);
  evaluate_constraints(decision, values);
  const int inequalities = inequality_constraint_count();
  for (int i = 0; i < count; ++i) {
    const double amount = i < inequalities ? values[i] : std::abs(values[i]);
    // NaN counts as the worst violation there is.
    if (amount > worst.amount || std::isnan(amount)) {
      worst = {std::isnan(amount) ? std::numeric_limits<double>::infinity() : amount, i};
      if (std::isnan(amount)) break;
    }
  }
  return worst;
}

}  // namespace skein
