#pragma once
// FunctionProblem: a LocalProblem from a plain function and a box, for test functions,
// benchmarks and users who just want to minimise something.
#include <functional>
#include <string>
#include <utility>

#include "skein/framework/optimization/local_problem.hpp"

namespace skein {

// Not final: DifferentiableFunctionProblem adds exact derivatives to it.
class FunctionProblem : public LocalProblem {
 public:
  using Objective = std::function<double(const Eigen::Ref<const Eigen::VectorXd>&)>;

  FunctionProblem(std::string label, Eigen::VectorXd lower, Eigen::VectorXd upper,
                  Objective objective)
      : label_(std::move(label)),
        lower_(std::move(lower)),
        upper_(std::move(upper)),
        objective_(std::move(objective)) {}

  int dimension() const override { return static_cast<int>(lower_.size()); }
  const Eigen::VectorXd& lower_bounds() const override { return lower_; }
  const Eigen::VectorXd& upper_bounds() const override { return upper_; }
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& decision) const override {
    return objective_(decision);
  }
  std::string label() const override { return label_; }

 private:
  std::string label_;
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
  Objective objective_;
};

}  // namespace skein
