// The NLopt backends: every algorithm by name on 15-D problems with exact gradients
// (stated tolerances within 20 000 evaluations), the warm start, determinism, the
// budget, failure handling and options.
#include <algorithm>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework_support.hpp"
#include "skein/framework/error.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "skein/solvers/nlopt_solver.hpp"

namespace skein::solvers {
namespace {

using ::testing::HasSubstr;

struct NloptCase {
  std::string algorithm;
  double sphere_tolerance;      // shifted sphere, optimum 0 at x = 1
  double rosenbrock_tolerance;  // optimum 0 at x = 1; local minimum about 3.99
};

// Measured (seeds 1-3 for the stochastic ones, the worst) in the comments. Local
// algorithms start from the middle of the box.
const std::vector<NloptCase> kNloptCases = {
    {"slsqp", 1e-12, 1e-12},     // 0, 2.9e-18
    {"lbfgs", 1e-12, 1e-12},     // 0, 4.0e-19
    {"mma", 1e-12, 1e-6},        // 1.2e-20, 1.0e-8
    {"ccsaq", 1e-12, 1e-6},      // 2.7e-20, 5.8e-9
    {"tnewton", 1e-12, 1e-12},   // 0, 6.7e-20
    {"var2", 1e-12, 1e-12},      // 0, 8.0e-20
    {"cobyla", 1e-10, 3.0},      // 5.6e-16, 1.9 (budget spent in the valley)
    {"bobyqa", 1e-12, 1e-10},    // 7.4e-31, 3.4e-13
    {"sbplx", 1e-10, 0.05},      // 3.1e-17, 0.016
    {"neldermead", 1e-10, 4.5},  // 1.0e-15, 3.987: the local minimum
    {"isres", 10.0, 5000.0},     // 4.9, 2294: global search at a small budget
    {"crs2", 1e-10, 3.0},        // 8.6e-15, 1.74
    {"esch", 0.01, 300.0},       // 0.0029, 191
    {"direct", 1e-12, 20.0},     // 1.5e-20, 13.4
};

class Nlopt : public ::testing::TestWithParam<NloptCase> {
 protected:
  std::unique_ptr<Solver> make(const OptionMap& options = {{"max_evaluations", "20000"}}) const {
    return builtin_solvers().make("nlopt:" + GetParam().algorithm, options);
  }
};

TEST_P(Nlopt, ReachesTheStatedToleranceWithin20000Evaluations) {
  const auto solver = make();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    for (const bool rosenbrock : {false, true}) {
      const auto result = rosenbrock ? solver->solve(testing::smooth_rosenbrock(15), {}, seed)
                                     : solver->solve(testing::smooth_sphere(15), {}, seed);
      ASSERT_TRUE(result.usable()) << result.message;
      EXPECT_LT(result.cost,
                rosenbrock ? GetParam().rosenbrock_tolerance : GetParam().sphere_tolerance)
          << (rosenbrock ? "rosenbrock" : "sphere");
      EXPECT_LE(result.evaluations, 20000);
      // The log format every backend shares.
      ASSERT_EQ(result.best_cost_log.size(), static_cast<std::size_t>(result.iterations) + 1);
      EXPECT_EQ(result.best_cost_log.back(), result.cost);
      EXPECT_EQ(result.best_cost_log[result.iterations_to_best], result.cost);
      for (std::size_t k = 1; k < result.best_cost_log.size(); ++k) {
        ASSERT_LE(result.best_cost_log[k], result.best_cost_log[k - 1]);
      }
    }
  }
}

TEST_P(Nlopt, TheBudgetIsHardAndTheSameSeedRepeats) {
  const auto solver = make({{"max_evaluations", "300"}, {"ftol_rel", "0"}, {"xtol_rel", "0"}});
  const auto a = solver->solve(testing::smooth_rosenbrock(8), {}, 5);
  const auto b = solver->solve(testing::smooth_rosenbrock(8), {}, 5);
  EXPECT_LE(a.evaluations, 300);
  EXPECT_EQ(a.best_cost_log, b.best_cost_log);
  EXPECT_EQ(a.best, b.best);
}

// The warm-start claim is true for every algorithm that makes it: started at the
// optimum, a tiny budget gives the optimum (a global algorithm puts the start in its
// first population). One that makes no claim must indeed not depend on the start.
TEST_P(Nlopt, AWarmStartIsClaimedExactlyWhenItIsUsed) {
  const auto& algorithms = nlopt_algorithms();
  const auto it = std::find_if(algorithms.begin(), algorithms.end(),
                               [&](const auto& a) { return a.name == GetParam().algorithm; });
  ASSERT_NE(it, algorithms.end());
  const auto solver = make({{"max_evaluations", "30"}});
  const bool claimed = solver->capabilities().uses_previous_best;
  EXPECT_EQ(claimed, it->uses_start_point);
  WarmStart at_optimum;
  at_optimum.previous_best = Eigen::VectorXd::Ones(15);  // Rosenbrock's optimum, cost 0
  const auto warm = solver->solve(testing::smooth_rosenbrock(15), at_optimum, 1);
  ASSERT_TRUE(warm.usable()) << warm.message;
  EXPECT_LE(warm.evaluations, 30);
  if (claimed) {
    EXPECT_EQ(warm.cost, 0.0);
    EXPECT_EQ(warm.best, Eigen::VectorXd::Ones(15));
    if (it->nlopt_name[0] == 'L') {
      // A local algorithm's first evaluation is the start.
      EXPECT_EQ(warm.best_cost_log.front(), 0.0);
      EXPECT_EQ(warm.iterations_to_best, 0);
    }
  } else {
    // Not even close at this budget, and exactly what it does without a warm start.
    EXPECT_GT(warm.cost, 1.0);
    const auto cold = solver->solve(testing::smooth_rosenbrock(15), {}, 1);
    EXPECT_EQ(warm.best_cost_log, cold.best_cost_log);
    EXPECT_EQ(warm.best, cold.best);
  }
}

TEST(NloptBackends, OnlyDirectIgnoresItsStartPoint) {
  for (const auto& algorithm : nlopt_algorithms()) {
    EXPECT_EQ(algorithm.uses_start_point, algorithm.name != "direct") << algorithm.name;
  }
  EXPECT_FALSE(builtin_solvers().info("nlopt:direct").capabilities.uses_previous_best);
  EXPECT_TRUE(builtin_solvers().info("nlopt:isres").capabilities.uses_previous_best);
}

INSTANTIATE_TEST_SUITE_P(EveryAlgorithm, Nlopt, ::testing::ValuesIn(kNloptCases),
                         [](const ::testing::TestParamInfo<NloptCase>& param) {
                           return param.param.algorithm;
                         });

TEST(NloptBackends, EveryListedAlgorithmHasAConformanceCase) {
  ASSERT_TRUE(nlopt_compiled_in());
  for (const auto& algorithm : nlopt_algorithms()) {
    EXPECT_TRUE(std::any_of(kNloptCases.begin(), kNloptCases.end(), [&](const NloptCase& c) {
      return c.algorithm == algorithm.name;
    })) << algorithm.name;
    EXPECT_TRUE(builtin_solvers().info("nlopt:" + algorithm.name).available);
  }
}

TEST(NloptBackends, AGradientAlgorithmRefusesAProblemWithoutGradients) {
  const auto solver = builtin_solvers().make("nlopt:slsqp");
  try {
    solver->solve(testing::rosenbrock(4));  // FunctionProblem: values only
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("nlopt:slsqp"));
    EXPECT_THAT(error.what(), HasSubstr("rosenbrock-4"));
  }
  // A derivative-free one takes it.
  EXPECT_TRUE(builtin_solvers().make("nlopt:bobyqa")->solve(testing::rosenbrock(4)).usable());
}

TEST(NloptBackends, AThrowingObjectiveIsAFailedSolveNotACrash) {
  const FunctionProblem broken("broken", Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3),
                               [](const Eigen::Ref<const Eigen::VectorXd>& x) -> double {
                                 if (x[0] > 0.2) throw std::runtime_error("model blew up");
                                 return x.squaredNorm();
                               });
  const auto result = builtin_solvers().make("nlopt:cobyla")->solve(broken);
  EXPECT_EQ(result.status, SolveStatus::failed);
  EXPECT_THAT(result.message, HasSubstr("model blew up"));
}

TEST(NloptBackends, OptionsAreValidatedByName) {
  const auto message = [](const OptionMap& options) {
    try {
      builtin_solvers().make("nlopt:slsqp", options);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({{"ftol_rel", "-1"}}),
            "option 'ftol_rel' of solver 'nlopt:slsqp' must be finite and >= 0 (got -1)");
  EXPECT_THAT(message({{"max_evaluations", "-5"}}), HasSubstr("must be >= 0"));
  EXPECT_THAT(message({{"max_evaluations", "0"}, {"ftol_rel", "0"}, {"xtol_rel", "0"}}),
              HasSubstr("> 0 when no other stopping rule is set"));
  EXPECT_THAT(message({{"tolerance", "1"}}), HasSubstr("unknown option 'tolerance'"));
  EXPECT_EQ(message({{"max_time_s", "0.5"}}), "no error");
}

}  // namespace
}  // namespace skein::solvers
