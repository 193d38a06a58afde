// Minimise a function with a solver chosen by name: the smallest use of skein's
// solver layer. Any backend in `skein solvers` can be named here.
#include <cstdio>

#include "skein/framework/optimization/function_problem.hpp"
#include "skein/solvers/builtin_solvers.hpp"

int main() {
  // 6-D Rosenbrock on the box [-5, 10]^6; its minimum is 0 at x = (1, ..., 1).
  const int dim = 6;
  const skein::FunctionProblem rosenbrock(
      "rosenbrock-6", Eigen::VectorXd::Constant(dim, -5.0), Eigen::VectorXd::Constant(dim, 10.0),
      [](const Eigen::Ref<const Eigen::VectorXd>& x) {
        double sum = 0.0;
        for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
          sum += 100.0 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1.0 - x[i], 2);
        }
        return sum;
      });

  // Options arrive as strings, exactly as from a scenario file; a typo is an error
  // that lists the valid names.
  auto solver = skein::solvers::builtin_solvers().make(
      "de", {{"population", "40"}, {"max_generations", "3000"}, {"stall_generations", "200"}});
  const skein::SolveResult result = solver->solve(rosenbrock, {}, /*seed=*/1);

  std::printf("%s: cost %.3g after %d generations (%s, %lld evaluations), x = (", "rosenbrock-6",
              result.cost, result.iterations, std::string(skein::to_string(result.status)).c_str(),
              result.evaluations);
  for (int i = 0; i < dim; ++i) std::printf(i ? ", %.4f" : "%.4f", result.best[i]);
  std::printf(")\n");
  return result.cost < 1e-6 ? 0 : 1;
}
