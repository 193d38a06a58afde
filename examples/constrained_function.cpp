// Minimise a function under constraints: HS071, the problem Ipopt's manual opens with,
// solved by three backends chosen by name. Constraints come
// as one generic function, inequalities (<= 0) first, then equalities (= 0); exact
// Jacobians and Hessians follow from it.
#include <cmath>
#include <cstdio>
#include <string>
#include <type_traits>

#include "skein/framework/optimization/constrained_function_problem.hpp"
#include "skein/solvers/builtin_solvers.hpp"

int main() {
  // min x1 x4 (x1 + x2 + x3) + x3 over [1, 5]^4
  // s.t. x1 x2 x3 x4 >= 25 and x1^2 + x2^2 + x3^2 + x4^2 = 40.
  const auto objective = [](const auto& x) { return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]; };
  const auto constraints = [](const auto& x) {
    using T = typename std::decay_t<decltype(x)>::Scalar;
    skein::VectorX<T> c(2);
    c[0] = 25.0 - x[0] * x[1] * x[2] * x[3];                              // <= 0
    c[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] - 40.0;  // = 0
    return c;
  };
  const skein::ConstrainedFunctionProblem hs071("hs071", Eigen::VectorXd::Constant(4, 1.0),
                                                Eigen::VectorXd::Constant(4, 5.0), objective,
                                                constraints, /*inequalities=*/1, /*equalities=*/1);

  // Gradient backends start from the warm start's point: here the classic (1, 5, 5, 1).
  skein::WarmStart start;
  start.previous_best = Eigen::Vector4d(1.0, 5.0, 5.0, 1.0);
  int failures = 0;
  for (const std::string name : {"ipopt", "nlopt:slsqp", "nlopt:cobyla"}) {
    const auto& registry = skein::solvers::builtin_solvers();
    if (!registry.info(name).available) {
      std::printf("%-13s %s\n", name.c_str(), registry.info(name).unavailable_reason.c_str());
      continue;
    }
    const skein::SolveResult result = registry.make(name)->solve(hs071, start);
    std::printf("%-13s cost %.6f, violation %.1e (%s), x = (%.4f, %.4f, %.4f, %.4f)\n",
                name.c_str(), result.cost, result.constraint_violation,
                std::string(skein::to_string(result.status)).c_str(), result.best[0],
                result.best[1], result.best[2], result.best[3]);
    failures += result.usable() && std::abs(result.cost - 17.014017) < 1e-5 ? 0 : 1;
  }
  return failures;
}
