#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "skein/framework/error.hpp"
#include "skein/framework/optimization/solver_registry.hpp"
#include "framework_support.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;

// A backend whose answer is scripted, to test Solver::solve's checks.
class ScriptedSolver final : public Solver {
 public:
  enum class Mode { answer_zero, throw_error, answer_nan, answer_wrong_size };
  explicit ScriptedSolver(Mode mode) : mode_(mode) {}
  std::string name() const override { return "scripted"; }
  SolverCapabilities capabilities() const override { return {}; }

 protected:
  SolveResult do_solve(const LocalProblem& problem, const WarmStart&, std::uint64_t) override {
    SolveResult result;
    result.status = SolveStatus::iteration_limit;
    switch (mode_) {
      case Mode::answer_zero:
        result.best = Eigen::VectorXd::Zero(problem.dimension());
        break;
      case Mode::throw_error:
        throw std::runtime_error("backend blew up");
      case Mode::answer_nan:
        result.best = Eigen::VectorXd::Constant(problem.dimension(), std::nan(""));
        break;
      case Mode::answer_wrong_size:
        result.best = Eigen::VectorXd::Zero(problem.dimension() + 1);
        break;
    }
    result.cost = problem.evaluate(result.best.head(problem.dimension()));
    return result;
  }

 private:
  Mode mode_;
};

TEST(Solver, MeasuresWallTimeAndPassesGoodAnswersThrough) {
  ScriptedSolver solver(ScriptedSolver::Mode::answer_zero);
  const auto result = solver.solve(testing::sphere(3));
  EXPECT_TRUE(result.usable());
  EXPECT_GE(result.wall_time_s, 0.0);
}

TEST(Solver, ABackendExceptionBecomesAFailedStatus) {
  ScriptedSolver solver(ScriptedSolver::Mode::throw_error);
  const auto result = solver.solve(testing::sphere(3));
  EXPECT_EQ(result.status, SolveStatus::failed);
  EXPECT_FALSE(result.usable());
  EXPECT_EQ(result.message, "backend blew up");
}

TEST(Solver, NonFiniteOrMisshapenAnswersAreFailures) {
  ScriptedSolver nan_solver(ScriptedSolver::Mode::answer_nan);
  EXPECT_EQ(nan_solver.solve(testing::sphere(3)).status, SolveStatus::failed);
  ScriptedSolver wrong_size(ScriptedSolver::Mode::answer_wrong_size);
  EXPECT_EQ(wrong_size.solve(testing::sphere(3)).status, SolveStatus::failed);
}

TEST(Solver, RejectsBadBoundsBeforeTheBackendRuns) {
  ScriptedSolver solver(ScriptedSolver::Mode::answer_zero);
  const FunctionProblem inverted("inverted", Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1),
                                 [](const Eigen::Ref<const Eigen::VectorXd>&) { return 0.0; });
  try {
    solver.solve(inverted);
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("solver 'scripted' on inverted: bound 0 is [1"));
  }
  const FunctionProblem unbounded(
      "unbounded", Eigen::Vector2d(0, -std::numeric_limits<double>::infinity()),
      Eigen::Vector2d(1, 1), [](const Eigen::Ref<const Eigen::VectorXd>&) { return 0.0; });
  EXPECT_THROW(solver.solve(unbounded), InputError);
  const FunctionProblem mismatched("mismatched", Eigen::Vector2d(0, 0), Eigen::Vector3d(1, 1, 1),
                                   [](const Eigen::Ref<const Eigen::VectorXd>&) { return 0.0; });
  EXPECT_THROW(solver.solve(mismatched), InputError);
}

TEST(Solver, RejectsAWarmStartOfTheWrongSize) {
  ScriptedSolver solver(ScriptedSolver::Mode::answer_zero);
  WarmStart warm;
  warm.previous_best = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(solver.solve(testing::sphere(3), warm), InputError);
}

// A registry of two scripted backends: an unknown name lists the registered ones.
TEST(SolverRegistry, AnUnknownNameListsTheRegisteredOnes) {
  SolverRegistry registry;
  for (const std::string name : {"de", "pso"}) {
    registry.add({name, "scripted", {}, true, "", {}}, [](const OptionMap&) -> std::unique_ptr<Solver> {
      return std::make_unique<ScriptedSolver>(ScriptedSolver::Mode::answer_zero);
    });
  }
  try {
    registry.make("dee");
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("unknown solver 'dee'; valid solvers: de, pso"));
  }
}

TEST(SolverRegistry, AnUnavailableBackendSaysWhy) {
  SolverRegistry registry;
  registry.add({"ipopt", "interior point", {}, false, "not compiled in (SKEIN_WITH_IPOPT=OFF)", {}},
               [](const OptionMap&) -> std::unique_ptr<Solver> { return nullptr; });
  try {
    registry.make("ipopt");
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "solver 'ipopt' is not compiled in (SKEIN_WITH_IPOPT=OFF)");
  }
  EXPECT_THROW(registry.add({"ipopt", "", {}, true, "", {}}, nullptr), Error);
}

class InfiniteCostSolver final : public Solver {
 public:
  std::string name() const override { return "infinite"; }
  SolverCapabilities capabilities() const override { return {}; }

 protected:
  SolveResult do_solve(const LocalProblem& problem, const WarmStart&, std::uint64_t) override {
    SolveResult result;
    result.status = SolveStatus::converged;
    result.best = Eigen::VectorXd::Zero(problem.dimension());
    result.cost = std::numeric_limits<double>::infinity();
    return result;
  }
};

TEST(Solver, AnInfiniteCostIsAFailedSolve) {
  const auto problem = testing::sphere(2);
  InfiniteCostSolver solver;
  const SolveResult result = solver.solve(problem);
  EXPECT_EQ(result.status, SolveStatus::failed);
  EXPECT_FALSE(result.usable());
  EXPECT_THAT(result.message, HasSubstr("not finite"));
}

}  // namespace
}  // namespace skein
