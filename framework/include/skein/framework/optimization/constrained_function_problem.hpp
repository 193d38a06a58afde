#pragma once
// ConstrainedFunctionProblem: a DifferentiableFunctionProblem with constraints, for
// test problems (HS071) and users with a constrained function to minimise. The
// constraints are one generic function returning every value, the inequalities
// (to be kept <= 0) first and the equalities (to be kept at 0) after them:
//
//   auto constraints = [](const auto& x) {
//     using T = typename std::decay_t<decltype(x)>::Scalar;
//     skein::VectorX<T> c(2);
//     c[0] = 25.0 - x[0] * x[1] * x[2] * x[3];   // x1 x2 x3 x4 >= 25
//     c[1] = x.squaredNorm() - 40.0;             // sum x_i^2 = 40
//     return c;
//   };
//   skein::ConstrainedFunctionProblem problem("hs071", lower, upper, objective,
//                                             constraints, /*inequalities=*/1,
//                                             /*equalities=*/1);
//
// Jacobians and constraint Hessians come from the same dual numbers as the objective's
// derivatives.
#include <string>
#include <utility>

#include "skein/framework/optimization/differentiable_function_problem.hpp"
#include "skein/framework/error.hpp"

namespace skein {

template <class Objective, class Constraints>
class ConstrainedFunctionProblem final : public DifferentiableFunctionProblem<Objective> {
 public:
  ConstrainedFunctionProblem(std::string label, Eigen::VectorXd lower, Eigen::VectorXd upper,
                             Objective objective, Constraints constraints, int inequalities,
                             int equalities, double tolerance = 1e-6)
      : DifferentiableFunctionProblem<Objective>(std::move(label), std::move(lower),
                                                 std::move(upper), std::move(objective)),
        constraints_(std::move(constraints)),
        inequalities_(inequalities),
        equalities_(equalities),
        tolerance_(tolerance) {
    if (inequalities < 0 || equalities < 0 || !(tolerance > 0.0)) {
      throw InputError(this->label() + ": constraint counts must be >= 0 and the tolerance > 0");
    }
  }

  int inequality_constraint_count() const override { return inequalities_; }
  int equality_constraint_count() const override { return equalities_; }
  double constraint_tolerance() const override { return tolerance_; }

  void evaluate_constraints(const Eigen::Ref<const Eigen::VectorXd>& decision,
                            Eigen::Ref<Eigen::VectorXd> values) const override {
    values = checked(constraints_(Eigen::VectorXd(decision)));
  }

  void evaluate_constraint_jacobian(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                    Eigen::Ref<Eigen::VectorXd> values,
                                    Eigen::Ref<Eigen::MatrixXd> jacobian) const override {
    extract_jacobian(checked(constraints_(dual_variables(decision))), decision.size(), values,
                     jacobian);
  }

  void evaluate_constraint_hessian(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                   const Eigen::Ref<const Eigen::VectorXd>& multipliers,
                                   Eigen::Ref<Eigen::MatrixXd> hessian) const override {
    extract_weighted_hessian(checked(constraints_(dual2_variables(decision))), multipliers,
                             decision.size(), hessian);
  }

 private:
  template <class Vector>
  Vector checked(Vector values) const {
    if (values.size() != inequalities_ + equalities_) {
      throw Error(this->label() + ": the constraint function returned " +
                  std::to_string(values.size()) + " values, expected " +
                  std::to_string(inequalities_ + equalities_));
    }
    return values;
  }

  Constraints constraints_;
  int inequalities_;
  int equalities_;
  double tolerance_;
};

}  // namespace skein
