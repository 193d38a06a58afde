#pragma once
// DifferentiableFunctionProblem: a LocalProblem from one generic function and a box,
// with exact gradients and Hessians. The function is written once for any scalar,
//
//   auto rosenbrock = [](const auto& x) {
//     using T = typename std::decay_t<decltype(x)>::Scalar;
//     T sum = skein::constant_like(x[0], 0.0);
//     ...
//     return sum;
//   };
//
// and evaluated on double vectors (as a FunctionProblem), Dual and Dual2 vectors
// (dual.hpp). Not final: ConstrainedFunctionProblem adds constraints to it.
#include <string>
#include <utility>

#include "skein/framework/optimization/dual.hpp"
#include "skein/framework/optimization/function_problem.hpp"

namespace skein {

template <class Function>
class DifferentiableFunctionProblem : public FunctionProblem {
 public:
  DifferentiableFunctionProblem(std::string label, Eigen::VectorXd lower, Eigen::VectorXd upper,
                                Function function)
      : FunctionProblem(
            std::move(label), std::move(lower), std::move(upper),
            [function](const Eigen::Ref<const Eigen::VectorXd>& x) { return function(x); }),
        function_(std::move(function)) {}

  bool has_gradient() const override { return true; }
  double evaluate_with_gradient(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                Eigen::Ref<Eigen::VectorXd> gradient) const override {
    const Dual value = function_(dual_variables(decision));
    extract_gradient(value, decision.size(), gradient);
    return value.value();
  }
  bool has_hessian() const override { return true; }
  double evaluate_with_hessian(const Eigen::Ref<const Eigen::VectorXd>& decision,
                               Eigen::Ref<Eigen::VectorXd> gradient,
                               Eigen::Ref<Eigen::MatrixXd> hessian) const override {
    const Dual2 value = function_(dual2_variables(decision));
    extract_hessian(value, decision.size(), gradient, hessian);
    return value_of(value);
  }

 private:
  Function function_;
};

}  // namespace skein
