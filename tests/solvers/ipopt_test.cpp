// The Ipopt backend: exact Hessians against L-BFGS on Rosenbrock, the warm start,
// option pass-through and validation, failures as statuses.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "skein/framework/error.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "skein/solvers/ipopt_solver.hpp"
#include "framework_support.hpp"

namespace skein::solvers {
namespace {

using ::testing::HasSubstr;

TEST(Ipopt, SolvesRosenbrockWithExactHessiansInFewerIterationsThanLbfgs) {
  ASSERT_TRUE(ipopt_compiled_in());
  const auto problem = testing::smooth_rosenbrock(15);
  const auto exact = builtin_solvers().make("ipopt")->solve(problem);
  const auto lbfgs = builtin_solvers()
                         .make("ipopt", {{"hessian", "limited-memory"}, {"max_iterations", "1000"}})
                         ->solve(problem);
  ASSERT_EQ(exact.status, SolveStatus::converged) << exact.message;
  ASSERT_EQ(lbfgs.status, SolveStatus::converged) << lbfgs.message;
  EXPECT_LT(exact.cost, 1e-12);
  EXPECT_LT((exact.best - Eigen::VectorXd::Ones(15)).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(lbfgs.cost, 1e-10);
  // Measured: 19 iterations with the exact Hessian, 68 with L-BFGS.
  EXPECT_LT(exact.iterations, 40);
  EXPECT_LT(exact.iterations, lbfgs.iterations);
  // The shared log format.
  ASSERT_EQ(exact.best_cost_log.size(), static_cast<std::size_t>(exact.iterations) + 1);
  EXPECT_EQ(exact.best_cost_log.back(), exact.cost);
  EXPECT_EQ(exact.best_cost_log[exact.iterations_to_best], exact.cost);
  for (std::size_t k = 1; k < exact.best_cost_log.size(); ++k) {
    EXPECT_LE(exact.best_cost_log[k], exact.best_cost_log[k - 1]);
  }
}

TEST(Ipopt, StartsFromTheShiftedPreviousPlanAndRepeats) {
  const auto solver = builtin_solvers().make("ipopt", {{"warm_start_multipliers", "false"}});
  WarmStart warm;
  warm.previous_best = Eigen::VectorXd::Constant(15, 0.9);  // near the optimum
  const auto cold = solver->solve(testing::smooth_rosenbrock(15));
  const auto warmed = solver->solve(testing::smooth_rosenbrock(15), warm);
  const auto again = solver->solve(testing::smooth_rosenbrock(15), warm);
  EXPECT_LT(warmed.iterations, cold.iterations);
  // Without the multipliers the reused application carries nothing between solves.
  EXPECT_EQ(warmed.best_cost_log, again.best_cost_log);
  EXPECT_EQ(warmed.best, again.best);
}

// With the previous solve's multipliers (the default), a solve that starts where the
// last one ended needs fewer iterations; HS071's multipliers are all non-trivial.
TEST(Ipopt, ThePreviousMultipliersShortenTheNextSolve) {
  const auto hs071 = testing::hs071();
  WarmStart at_optimum;
  at_optimum.previous_best = testing::kHs071Optimum;
  WarmStart classic;
  classic.previous_best = Eigen::Vector4d(1.0, 5.0, 5.0, 1.0);
  // Measured: 8 then 7 iterations primal only, 8 then 2 with the multipliers.
  std::vector<int> second_iterations;
  for (const bool reuse : {false, true}) {
    SCOPED_TRACE(reuse ? "with multipliers" : "primal only");
    const auto solver =
        builtin_solvers().make("ipopt", {{"warm_start_multipliers", reuse ? "true" : "false"}});
    const auto first = solver->solve(hs071, classic);
    const auto second = solver->solve(hs071, at_optimum);
    ASSERT_TRUE(first.usable() && second.usable());
    EXPECT_NEAR(second.cost, 17.0140173, 1e-6);
    second_iterations.push_back(second.iterations);
  }
  EXPECT_LE(second_iterations[1], 3);
  EXPECT_LT(second_iterations[1], second_iterations[0]);
}

TEST(Ipopt, NeedsDerivativesAndSaysWhichOnes) {
  const auto message = [](const std::string& hessian) {
    try {
      builtin_solvers().make("ipopt", {{"hessian", hessian}})->solve(testing::rosenbrock(4));
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("exact"), HasSubstr("rosenbrock-4"));
  EXPECT_THAT(message("limited-memory"), HasSubstr("needs gradients and the problem offers none"));
}

TEST(Ipopt, OptionsPassThroughByNameAndTypeAndAreChecked) {
  const auto message = [](const std::string& extra) {
    try {
      builtin_solvers().make("ipopt", {{"extra", extra}});
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("mu_strategy=adaptive; acceptable_iter=5; bound_push=0.001"), "no error");
  EXPECT_THAT(message("no_such_option=1"), HasSubstr("Ipopt has no option 'no_such_option'"));
  EXPECT_THAT(message("mu_strategy=sideways"),
              HasSubstr("'sideways' is not a valid value for Ipopt's 'mu_strategy'"));
  EXPECT_THAT(message("acceptable_iter=many"), HasSubstr("'many' is not a valid value"));
  EXPECT_THAT(message("bound_push"), HasSubstr("expected name=value, got 'bound_push'"));
  try {
    builtin_solvers().make("ipopt", {{"hessian", "bfgs"}});
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("one of exact, limited-memory"));
  }
}

struct Broken {
  template <class Vector>
  typename Vector::Scalar operator()(const Vector& x) const {
    if (value_of(x[0]) > 0.7) throw std::runtime_error("model blew up");
    return x.squaredNorm();
  }
};

TEST(Ipopt, AThrowingObjectiveIsAFailedSolveNotACrash) {
  const DifferentiableFunctionProblem<Broken> broken("broken", Eigen::VectorXd::Constant(3, -1.0),
                                                     Eigen::VectorXd::Constant(3, 1.0), Broken{});
  WarmStart warm;
  warm.previous_best = Eigen::VectorXd::Constant(3, 0.9);
  const auto result = builtin_solvers().make("ipopt")->solve(broken, warm);
  EXPECT_EQ(result.status, SolveStatus::failed);
  EXPECT_THAT(result.message, HasSubstr("model blew up"));
}

}  // namespace
}  // namespace skein::solvers
