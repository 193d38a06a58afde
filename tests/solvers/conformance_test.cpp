// Conformance: every evolutionary backend, by name through the registry, on 15-D
// sphere, Rosenbrock and Rastrigin with fixed seeds. Each case states its budget
// (population x generations, stall rule off) and the tolerance its worst seed must
// reach; docs/solvers.md prints the same table. The tolerances are the measured worst
// of seeds 1-10 with margin, so a change that makes a solver worse fails here.
#include <atomic>
#include <cctype>
#include <memory>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework_support.hpp"
#include "skein/framework/error.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "skein/solvers/pagmo_solver.hpp"

namespace skein::solvers {
namespace {

using ::testing::HasSubstr;

const std::vector<std::string> kEvolutionary = {"de", "pre-dmpc-de", "pso", "ga", "glpso", "shade"};

struct Case {
  std::string solver;
  std::string function;  // sphere, rosenbrock, rastrigin
  int population;
  int generations;
  double tolerance;  // worst best-cost over seeds 1-5 must be below this
};

std::ostream& operator<<(std::ostream& out, const Case& c) {
  return out << c.solver << " on " << c.function << " " << c.population << "x" << c.generations;
}

FunctionProblem function_named(const std::string& name) {
  if (name == "sphere") return testing::sphere(15);
  if (name == "rosenbrock") return testing::rosenbrock(15);
  return testing::rastrigin(15);
}

// Measured worst of seeds 1-10 in the comments.
const std::vector<Case> kConformanceCases = {
    // Sphere, 30 x 1000.
    {"de", "sphere", 30, 1000, 1e-15},           // 5.7e-21
    {"pre-dmpc-de", "sphere", 30, 1000, 1e-15},  // no warm start given: as de
    {"pso", "sphere", 30, 1000, 1e-15},          // 3.3e-35
    {"ga", "sphere", 30, 1000, 0.05},            // 0.015: uniform-reset mutation refines slowly
    {"glpso", "sphere", 30, 1000, 1e-15},        // 1.8e-42
    {"shade", "sphere", 30, 1000, 1e-15},        // 1.6e-53
    // Rosenbrock (optimum 0 at x = 1; a local minimum of about 3.99 near x0 = -1).
    {"de", "rosenbrock", 50, 4000, 1e-5},           // 1.8e-7
    {"pre-dmpc-de", "rosenbrock", 50, 4000, 1e-5},  // as de
    {"pso", "rosenbrock", 50, 4000, 5.0},           // 4.02: one seed of ten in the local minimum
    {"ga", "rosenbrock", 50, 4000, 100.0},          // 80: the paper's GA does not solve it
    {"glpso", "rosenbrock", 50, 4000, 1e-5},        // 9e-8
    {"shade", "rosenbrock", 30, 1000, 1e-5},        // 1.2e-14
    // Rastrigin (optimum 0 at the origin).
    {"de", "rastrigin", 50, 4000, 40.0},  // 31: CR 0.6 suits a separable problem poorly
    {"pre-dmpc-de", "rastrigin", 50, 4000, 40.0},
    {"pso", "rastrigin", 30, 3000, 30.0},    // 24.9: global-best PSO settles in a local minimum
    {"ga", "rastrigin", 50, 4000, 0.05},     // 0.016: uniform resets hop between basins
    {"glpso", "rastrigin", 50, 4000, 1e-9},  // 0
    {"shade", "rastrigin", 30, 1000, 1e-9},  // 0
    // pagmo's algorithms (pagmo_solver.hpp), sphere at the paper's budget, 30 x 300.
    {"pagmo:cmaes", "sphere", 30, 300, 1e-15},      // 3.7e-21
    {"pagmo:xnes", "sphere", 30, 300, 1.0},         // 0.30: xNES adapts slowly in 15-D
    {"pagmo:sade", "sphere", 30, 300, 1e-5},        // 6.9e-7
    {"pagmo:sade-ide", "sphere", 30, 300, 1e-4},    // 1.4e-5
    {"pagmo:de1220", "sphere", 30, 300, 1e-6},      // 3.3e-8
    {"pagmo:pso_gen", "sphere", 30, 300, 1e-4},     // 1.3e-5
    {"pagmo:sga", "sphere", 30, 300, 0.2},          // 0.059
    {"pagmo:gaco", "sphere", 30, 300, 0.02},        // 0.0046
    {"pagmo:bee_colony", "sphere", 30, 300, 1e-6},  // 9.3e-9 (two evaluations a bee)
    {"pagmo:ihs", "sphere", 30, 300, 0.2},          // 0.050
};

class Conformance : public ::testing::TestWithParam<Case> {};

TEST_P(Conformance, ReachesTheDocumentedToleranceWithinTheBudget) {
  const Case& c = GetParam();
  if (!builtin_solvers().info(c.solver).available) GTEST_SKIP() << c.solver << " not compiled in";
  const auto solver =
      builtin_solvers().make(c.solver, {{"population", std::to_string(c.population)},
                                        {"max_generations", std::to_string(c.generations)},
                                        {"stall_generations", "0"}});
  // Count evaluations independently of the solver's own account.
  const FunctionProblem inner = function_named(c.function);
  auto counted = std::make_shared<std::atomic<long long>>(0);
  const FunctionProblem problem(inner.label(), inner.lower_bounds(), inner.upper_bounds(),
                                [&inner, counted](const Eigen::Ref<const Eigen::VectorXd>& x) {
                                  ++*counted;
                                  return inner.evaluate(x);
                                });
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    counted->store(0);
    const SolveResult result = solver->solve(problem, {}, seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    ASSERT_TRUE(result.usable()) << result.message;
    EXPECT_EQ(result.status, SolveStatus::iteration_limit);
    EXPECT_EQ(result.iterations, c.generations);
    EXPECT_LT(result.cost, c.tolerance);
    EXPECT_EQ(result.cost, inner.evaluate(result.best));
    EXPECT_TRUE((result.best.array() >= inner.lower_bounds().array()).all());
    EXPECT_TRUE((result.best.array() <= inner.upper_bounds().array()).all());
    EXPECT_EQ(result.evaluations, counted->load());
    // One log format for every backend: the start, then one entry per generation,
    // never increasing, with iterations_to_best where the final best first appears.
    ASSERT_EQ(result.best_cost_log.size(), static_cast<std::size_t>(result.iterations) + 1);
    for (std::size_t g = 1; g < result.best_cost_log.size(); ++g) {
      ASSERT_LE(result.best_cost_log[g], result.best_cost_log[g - 1]) << "generation " << g;
    }
    EXPECT_EQ(result.best_cost_log.back(), result.cost);
    EXPECT_EQ(result.best_cost_log[result.iterations_to_best], result.cost);
    if (result.iterations_to_best > 0) {
      EXPECT_GT(result.best_cost_log[result.iterations_to_best - 1], result.cost);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EverySolver, Conformance, ::testing::ValuesIn(kConformanceCases),
                         [](const ::testing::TestParamInfo<Case>& param) {
                           std::string name = param.param.solver + "_" + param.param.function;
                           for (char& ch : name) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return name;
                         });

// pagmo's algorithms take skein's warm start: a good previous plan is in the first
// population, and no answer is worse than it, though cmaes, xnes and gaco replace their
// whole population each generation.
TEST(PagmoBackends, NoAnswerIsWorseThanTheWarmStart) {
  const FunctionProblem sphere = testing::sphere(15);
  WarmStart warm;
  warm.previous_best = Eigen::VectorXd::Constant(15, 1e-3);  // cost 1.5e-5
  const double warm_cost = sphere.evaluate(*warm.previous_best);
  int backends = 0;
  for (const SolverInfo& info : builtin_solvers().list()) {
    if (info.name.rfind("pagmo:", 0) != 0 || !info.available) continue;
    ++backends;
    const auto solver = builtin_solvers().make(info.name, {{"max_generations", "20"}});
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const SolveResult result = solver->solve(sphere, warm, seed);
      ASSERT_TRUE(result.usable()) << info.name << ": " << result.message;
      EXPECT_LE(result.cost, warm_cost) << info.name << " seed " << seed;
      EXPECT_EQ(result.best_cost_log.front(), warm_cost) << info.name;
    }
  }
  EXPECT_EQ(backends, solvers::pagmo_compiled_in() ? 10 : 0);
}

class EverySolver : public ::testing::TestWithParam<std::string> {};

std::string solver_test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  for (char& ch : name) {
    if (ch == '-') ch = '_';
  }
  return name;
}

TEST_P(EverySolver, SameSeedGivesAnIdenticalLogAndAnswer) {
  const auto solver = builtin_solvers().make(GetParam(), {{"max_generations", "150"}});
  const auto problem = testing::rosenbrock(6);
  const auto a = solver->solve(problem, {}, 17);
  const auto b = solver->solve(problem, {}, 17);
  EXPECT_EQ(a.best_cost_log, b.best_cost_log);
  EXPECT_EQ(a.best, b.best);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.final_population, b.final_population);
  const auto c = solver->solve(problem, {}, 18);
  EXPECT_NE(a.best_cost_log, c.best_cost_log);
}

TEST_P(EverySolver, TheEvaluationBudgetIsNeverExceeded) {
  const auto solver =
      builtin_solvers().make(GetParam(), {{"max_evaluations", "1000"}, {"stall_generations", "0"}});
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const auto result = solver->solve(testing::rastrigin(8), {}, seed);
    EXPECT_EQ(result.status, SolveStatus::evaluation_limit);
    EXPECT_LE(result.evaluations, 1000);
    EXPECT_GT(result.evaluations, 900);  // the budget is spent, not abandoned early
  }
}

TEST_P(EverySolver, TargetCostStopsAsConverged) {
  const auto solver = builtin_solvers().make(GetParam(), {{"target_cost", "1"}});
  const auto result = solver->solve(testing::sphere(4), {}, 5);
  EXPECT_EQ(result.status, SolveStatus::converged);
  EXPECT_LE(result.cost, 1.0);
  EXPECT_LT(result.iterations, 300);
}

TEST_P(EverySolver, AnswersStayInsideTheBoxForEveryBoundsPolicy) {
  // The optimum lies outside the box, so every answer presses against the bounds.
  const FunctionProblem outside(
      "outside", Eigen::VectorXd::Constant(4, -1.0), Eigen::VectorXd::Constant(4, 1.0),
      [](const Eigen::Ref<const Eigen::VectorXd>& x) { return (x.array() - 3.0).square().sum(); });
  const auto& info = builtin_solvers().info(GetParam());
  const bool has_bounds_option = std::any_of(info.options.begin(), info.options.end(),
                                             [](const auto& o) { return o.name == "bounds"; });
  const std::vector<std::string> policies =
      has_bounds_option ? std::vector<std::string>{"clip", "reflect", "midpoint", "resample"}
                        : std::vector<std::string>{""};
  for (const auto& policy : policies) {
    OptionMap options{{"max_generations", "100"}};
    if (!policy.empty()) options["bounds"] = policy;
    const auto solver = builtin_solvers().make(GetParam(), options);
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      const auto result = solver->solve(outside, {}, seed);
      EXPECT_LE(result.best.maxCoeff(), 1.0) << policy;
      EXPECT_GE(result.best.minCoeff(), -1.0) << policy;
      if (result.final_population.size() > 0) {
        EXPECT_LE(result.final_population.maxCoeff(), 1.0) << policy;
        EXPECT_GE(result.final_population.minCoeff(), -1.0) << policy;
      }
    }
  }
}

TEST_P(EverySolver, ATooSmallPopulationIsRejectedByName) {
  try {
    builtin_solvers().make(GetParam(), {{"population", "1"}});
    FAIL() << "population 1 accepted";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("option 'population' of solver '" + GetParam() + "'"));
    EXPECT_THAT(error.what(), HasSubstr("(got 1)"));
  }
}

INSTANTIATE_TEST_SUITE_P(Evolutionary, EverySolver, ::testing::ValuesIn(kEvolutionary),
                         solver_test_name);

// The warm start of eq. 3-11: pre-dmpc-de seeds its first population with the
// previous best; de ignores it by design.
TEST(PreDmpcDe, TheShiftedPreviousBestIsInTheFirstPopulation) {
  const auto problem = testing::rosenbrock(15);
  WarmStart warm;
  warm.previous_best = Eigen::VectorXd::Ones(15);  // the optimum
  const auto warm_solver = builtin_solvers().make("pre-dmpc-de");
  const auto cold_solver = builtin_solvers().make("de");
  EXPECT_TRUE(warm_solver->capabilities().uses_previous_best);
  EXPECT_FALSE(cold_solver->capabilities().uses_previous_best);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto warm_result = warm_solver->solve(problem, warm, seed);
    const auto cold_result = cold_solver->solve(problem, warm, seed);
    EXPECT_EQ(warm_result.best_cost_log.front(), 0.0);
    EXPECT_EQ(warm_result.cost, 0.0);
    EXPECT_EQ(warm_result.iterations_to_best, 0);
    EXPECT_GT(cold_result.best_cost_log.front(), 1.0);
  }
}

// The stopping rule's inherited best (stopping_rule.hpp): a shifted plan far better
// than the random rest is not taken for convergence at generation 30; the solve goes on
// until the search reaches or beats it. On a flat problem the rest is level with it at
// once, and the plain window stops the solve at 30 as it does for de.
TEST(PreDmpcDe, AnInheritedBestIsRefinedNotTakenForConvergence) {
  const auto problem = testing::sphere(15);
  WarmStart warm;
  warm.previous_best = Eigen::VectorXd::Constant(15, 0.05);  // cost 0.0375; random: ~125
  const auto solver = builtin_solvers().make("pre-dmpc-de");
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto result = solver->solve(problem, warm, seed);
    EXPECT_GT(result.iterations, 30) << "seed " << seed;
    EXPECT_GT(result.iterations_to_best, 0) << "seed " << seed;
    EXPECT_LT(result.cost, 0.0375) << "seed " << seed;
  }
  const FunctionProblem flat("flat", Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3),
                             [](const Eigen::Ref<const Eigen::VectorXd>&) { return 1.0; });
  WarmStart level;
  level.previous_best = Eigen::VectorXd::Constant(3, 0.5);
  const auto result = solver->solve(flat, level, 1);
  EXPECT_EQ(result.status, SolveStatus::stalled);
  EXPECT_EQ(result.iterations, 30);
}

TEST(PreDmpcDe, KeepsThePopulationSizeAndCutsIterationsFromANearbyStart) {
  // A warm start near (not at) the optimum: the best is reached sooner than from
  // scratch, averaged over seeds, and the population stays at its configured size.
  const auto problem = testing::sphere(15);
  WarmStart warm;
  warm.previous_best = Eigen::VectorXd::Constant(15, 0.05);
  const auto options = OptionMap{{"target_cost", "1e-6"}};
  const auto warm_solver = builtin_solvers().make("pre-dmpc-de", options);
  const auto cold_solver = builtin_solvers().make("de", options);
  long long warm_evaluations = 0;
  long long cold_evaluations = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const auto warm_result = warm_solver->solve(problem, warm, seed);
    const auto cold_result = cold_solver->solve(problem, warm, seed);
    EXPECT_EQ(warm_result.final_population.cols(), 30);
    warm_evaluations += warm_result.evaluations;
    cold_evaluations += cold_result.evaluations;
  }
  EXPECT_LT(warm_evaluations, cold_evaluations);
}

}  // namespace
}  // namespace skein::solvers
