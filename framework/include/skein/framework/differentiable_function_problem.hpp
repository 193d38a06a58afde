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
// and evaluated on double, Dual and Dual2 vectors (dual.hpp).
#include <string>
#include <utility>

#include "skein/framework/dual.hpp"
#include "skein/framework/local_problem.hpp"

namespace skein {

template <class Function>
class DifferentiableFunctionProblem final : public LocalProblem {
 public:
  DifferentiableFunctionProblem(std::string label, Eigen::VectorXd lower, Eigen::VectorXd upper,
                                Function function)
      : label_(std::move(label)),
        lower_(std::move(lower)),
        upper_(std::move(upper)),
        function_(std::move(function)) {}

  int dimension() const override { return static_cast<int>(lower_.size()); }
  const Eigen::VectorXd& lower_bounds() const override { return lower_; }
  const Eigen::VectorXd& upper_bounds() const override { return upper_; }
  std::string label() const override { return label_; }

  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& decision) const override {
    return function_(Eigen::VectorXd(decision));
  }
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
  std::string label_;
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
  Function function_;
};

}  // namespace skein
