#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "framework_support.hpp"
#include "lane_support.hpp"
#include "skein/framework/error.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "skein/solvers/de.hpp"

namespace skein::solvers {
namespace {

using ::testing::HasSubstr;

DeSolver de_with(int population, int generations) {
  DeOptions options;
  options.population = population;
  options.stopping.max_generations = generations;
  options.stopping.stall_generations = 0;  // run the full budget
  return DeSolver(options);
}

// Budget: 30 x 1000 generations = 30 030 evaluations. Measured: worst of seeds 1-5 is
// about 3e-21, so 1e-12 leaves nine orders of margin.
TEST(De, ReachesTheOptimumOf15DSphere) {
  auto de = de_with(30, 1000);
  const auto problem = testing::sphere(15);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto result = de.solve(problem, {}, seed);
    EXPECT_EQ(result.status, SolveStatus::iteration_limit);
    EXPECT_LT(result.cost, 1e-12) << "seed " << seed;
    EXPECT_LT(result.best.norm(), 1e-6) << "seed " << seed;
    EXPECT_EQ(result.evaluations, 30 + 30 * 1000);
  }
}

// Budget: 50 x 5000 generations = 250 050 evaluations. Measured: worst of seeds 1-5 at
// 4000 generations is about 2e-7; the optimum is x = 1, f = 0.
TEST(De, ReachesTheOptimumOf15DRosenbrock) {
  auto de = de_with(50, 5000);
  const auto problem = testing::rosenbrock(15);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto result = de.solve(problem, {}, seed);
    EXPECT_LT(result.cost, 1e-6) << "seed " << seed;
    EXPECT_LT((result.best - Eigen::VectorXd::Ones(15)).cwiseAbs().maxCoeff(), 1e-3)
        << "seed " << seed;
  }
}

TEST(De, SameSeedGivesAnIdenticalLogAndAnswer) {
  auto de = de_with(20, 200);
  const auto problem = testing::rosenbrock(6);
  const auto a = de.solve(problem, {}, 17);
  const auto b = de.solve(problem, {}, 17);
  EXPECT_EQ(a.best_cost_log, b.best_cost_log);
  EXPECT_EQ(a.best, b.best);
  const auto c = de.solve(problem, {}, 18);
  EXPECT_NE(a.best_cost_log, c.best_cost_log);
}

TEST(De, AnswersStayInsideTheBoxOverManySeeds) {
  // An optimum outside the box: the answer must sit on the bound, never beyond it.
  const FunctionProblem shifted(
      "shifted", Eigen::VectorXd::Constant(4, -1.0), Eigen::VectorXd::Constant(4, 1.0),
      [](const Eigen::Ref<const Eigen::VectorXd>& x) { return (x.array() - 3.0).square().sum(); });
  for (const std::string policy : {"clip", "reflect", "midpoint", "resample"}) {
    DeOptions options;
    options.bounds = policy;
    options.stopping.max_generations = 150;
    DeSolver de(options);
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      const auto result = de.solve(shifted, {}, seed);
      EXPECT_LE(result.best.maxCoeff(), 1.0) << policy;
      EXPECT_GE(result.best.minCoeff(), -1.0) << policy;
      EXPECT_NEAR(result.best.minCoeff(), 1.0, 1e-3) << policy << " seed " << seed;
    }
  }
}

// A trial's coins straddle the engine's refills and, past 64 components, the outside
// marks take a second word: at 1 and 70 dimensions, with an optimum outside the box so
// that trials are repaired, every dispatch target gives the same answer, population and
// log as the portable baseline (which builds the trials component by component).
TEST(De, EveryTargetGivesTheSameSolveAtOneAndAt70Dimensions) {
  for (const int dimension : {1, 70}) {
    const FunctionProblem shifted("shifted", Eigen::VectorXd::Constant(dimension, -1.0),
                                  Eigen::VectorXd::Constant(dimension, 1.0),
                                  [](const Eigen::Ref<const Eigen::VectorXd>& x) {
                                    return (x.array() - 1.5).square().sum();
                                  });
    for (const std::string policy : {"clip", "reflect", "midpoint", "resample"}) {
      DeOptions options;
      options.bounds = policy;
      options.stopping.max_generations = 40;
      options.stopping.stall_generations = 0;
      DeSolver de(options);
      std::vector<SolveResult> results;
      testing::on_every_target(
          [&](const std::string&) { results.push_back(de.solve(shifted, {}, 5)); });
      ASSERT_GE(results.size(), 1u);
      for (const SolveResult& result : results) {
        SCOPED_TRACE(policy + ", dimension " + std::to_string(dimension));
        EXPECT_EQ(result.cost, results.back().cost);
        EXPECT_EQ(result.best, results.back().best);
        EXPECT_EQ(result.final_population, results.back().final_population);
        EXPECT_EQ(result.best_cost_log, results.back().best_cost_log);
        EXPECT_LE(result.best.maxCoeff(), 1.0);
      }
    }
  }
}

TEST(De, LogIsNonIncreasingAndIterationsToBestPointsAtTheFinalBest) {
  auto de = de_with(20, 100);
  const auto result = de.solve(testing::rosenbrock(5), {}, 3);
  ASSERT_EQ(result.best_cost_log.size(), 101u);
  for (std::size_t g = 1; g < result.best_cost_log.size(); ++g) {
    EXPECT_LE(result.best_cost_log[g], result.best_cost_log[g - 1]);
  }
  EXPECT_DOUBLE_EQ(result.best_cost_log[result.iterations_to_best], result.cost);
  if (result.iterations_to_best > 0) {
    EXPECT_GT(result.best_cost_log[result.iterations_to_best - 1], result.cost);
  }
}

TEST(De, StallRuleStopsEarlyOnAFlatProblem) {
  const FunctionProblem flat("flat", Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3),
                             [](const Eigen::Ref<const Eigen::VectorXd>&) { return 1.0; });
  DeSolver de;  // paper defaults: 300 generations, stall window 30
  const auto result = de.solve(flat, {}, 1);
  EXPECT_EQ(result.status, SolveStatus::stalled);
  EXPECT_EQ(result.iterations, 30);
  EXPECT_EQ(result.iterations_to_best, 0);
}

// A box problem that keeps every point it is asked about, in order: the first
// `population` are the initial members, then one trial per target, target by target.
struct RecordingProblem {
  std::shared_ptr<std::vector<Eigen::VectorXd>> points =
      std::make_shared<std::vector<Eigen::VectorXd>>();
  FunctionProblem problem;
  RecordingProblem(int dim, std::function<double(const Eigen::VectorXd&)> cost)
      : problem(
            "recording", Eigen::VectorXd::Constant(dim, -2.0), Eigen::VectorXd::Constant(dim, 3.0),
            [points = points, cost = std::move(cost)](const Eigen::Ref<const Eigen::VectorXd>& x) {
              points->push_back(x);
              return cost(x);
            }) {}
};

int components_that_differ(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return static_cast<int>((a.array() != b.array()).count());
}

// Binomial crossover always takes one component (j_rand) from the mutant: with a
// crossover rate of 0 every trial differs from its target in exactly that one.
TEST(De, WithCrossoverRateZeroEveryTrialDiffersFromItsTargetInExactlyOneComponent) {
  for (const std::string name : {"de", "pre-dmpc-de"}) {
    const auto solver = builtin_solvers().make(name, {{"population", "10"},
                                                      {"crossover_rate", "0"},
                                                      {"max_generations", "1"},
                                                      {"stall_generations", "0"}});
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      RecordingProblem recording(6, [](const Eigen::VectorXd& x) { return x.squaredNorm(); });
      const auto result = solver->solve(recording.problem, {}, seed);
      const auto& points = *recording.points;
      ASSERT_EQ(points.size(), 20u) << name;
      EXPECT_EQ(result.evaluations, 20) << name;
      for (std::size_t i = 0; i < 10; ++i) {
        EXPECT_EQ(components_that_differ(points[10 + i], points[i]), 1)
            << name << " seed " << seed << " target " << i;
      }
    }
  }
}

// The same in one dimension for SHADE, whose crossover rate is drawn per trial: a trial
// that took no component from its mutant would be its target again.
TEST(Shade, EveryTrialTakesAComponentFromItsMutant) {
  const auto solver = builtin_solvers().make(
      "shade", {{"population", "10"}, {"max_generations", "1"}, {"stall_generations", "0"}});
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    RecordingProblem recording(1, [](const Eigen::VectorXd& x) { return x.squaredNorm(); });
    const auto result = solver->solve(recording.problem, {}, seed);
    const auto& points = *recording.points;
    ASSERT_EQ(points.size(), 20u);
    EXPECT_EQ(result.evaluations, 20);
    for (std::size_t i = 0; i < 10; ++i) {
      EXPECT_NE(points[10 + i][0], points[i][0]) << "seed " << seed << " target " << i;
    }
  }
}

// Selection keeps a trial that is as good as its target (<=, Storn and Price): on a
// flat cost every target is replaced, so the final population is the last generation's
// trials; a strict < would keep the initial population instead.
TEST(De, ATrialAsGoodAsItsTargetReplacesIt) {
  for (const std::string name : {"de", "pre-dmpc-de", "shade"}) {
    const auto solver = builtin_solvers().make(
        name, {{"population", "10"}, {"max_generations", "1"}, {"stall_generations", "0"}});
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      RecordingProblem recording(4, [](const Eigen::VectorXd&) { return 1.0; });
      const auto result = solver->solve(recording.problem, {}, seed);
      const auto& points = *recording.points;
      ASSERT_EQ(points.size(), 20u) << name;
      ASSERT_EQ(result.final_population.cols(), 10) << name;
      for (Eigen::Index i = 0; i < 10; ++i) {
        const auto target = static_cast<std::size_t>(i);
        EXPECT_EQ(Eigen::VectorXd(result.final_population.col(i)), points[10 + target])
            << name << " seed " << seed << " member " << i;
        EXPECT_NE(Eigen::VectorXd(result.final_population.col(i)), points[target])
            << name << " seed " << seed << " member " << i;
      }
      EXPECT_EQ(result.cost, 1.0);
    }
  }
}

TEST(De, DefaultsAreThePapersTable4) {
  const DeOptions options;
  EXPECT_EQ(options.population, 30);
  EXPECT_DOUBLE_EQ(options.differential_weight, 0.6);
  EXPECT_DOUBLE_EQ(options.crossover_rate, 0.6);
  EXPECT_EQ(options.stopping.max_generations, 300);
}

TEST(De, InvalidOptionsAreRejectedByName) {
  const auto& registry = builtin_solvers();
  const auto message = [&](const OptionMap& options) {
    try {
      registry.make("de", options);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({{"population", "3"}}),
            "option 'population' of solver 'de' must be in [4, 100000] (got 3)");
  EXPECT_THAT(message({{"crossover_rate", "1.5"}}),
              HasSubstr("'crossover_rate' of solver 'de' must be in [0, 1]"));
  EXPECT_THAT(message({{"differential_weight", "0"}}), HasSubstr("must be in (0, 2]"));
  EXPECT_THAT(message({{"bounds", "wrap"}}), HasSubstr("one of clip, reflect, midpoint, resample"));
  EXPECT_THAT(message({{"max_generations", "0"}}),
              HasSubstr("'max_generations' of solver 'de' must be >= 1"));
  EXPECT_THAT(message({{"stall_tolerance", "-1"}}), HasSubstr("must be >= 0"));
  EXPECT_EQ(message({{"population", "40"}, {"bounds", "clip"}}), "no error");
}

// The built-in registry as the tool sees it: names and options of the `de` backend.
TEST(SolverRegistry, UnknownNameListsTheValidOnes) {
  try {
    solvers::builtin_solvers().make("dee");
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("unknown solver 'dee'; valid solvers: de"));
  }
}

TEST(SolverRegistry, UnknownOptionListsTheValidOnes) {
  try {
    solvers::builtin_solvers().make("de", {{"popsize", "10"}});
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("unknown option 'popsize' for solver 'de'"));
    EXPECT_THAT(error.what(), HasSubstr("population, differential_weight, crossover_rate"));
  }
}

TEST(SolverRegistry, ListsEveryBackendWithItsOptionsAndDefaults) {
  const auto& info = solvers::builtin_solvers().info("de");
  EXPECT_TRUE(info.available);
  bool found = false;
  for (const auto& option : info.options) {
    if (option.name == "population") {
      found = true;
      EXPECT_EQ(option.default_value, "30");
    }
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace skein::solvers
