// Constraints: every backend that takes them solves HS071 (inequality and equality;
// optimum 17.014) and NLopt's two-cubics problem (inequalities only) to a stated
// tolerance, with feasible answers; the backends that cannot take constraints refuse
// them by name; an answer outside the constraints is `infeasible`, never used.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "skein/framework/error.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "test_support.hpp"

namespace skein::solvers {
namespace {

using ::testing::HasSubstr;

struct ConstrainedCase {
  std::string solver;
  OptionMap options;
  double hs071_tolerance;         // |cost - 17.0140173|; 0: cannot take equalities
  double two_cubics_tolerance;    // |cost - 0.5443311|
  double hs071_violation = 1e-6;  // the constraint tolerance HS071 is posed with
};
void PrintTo(const ConstrainedCase& c, std::ostream* out) { *out << c.solver; }

// Measured worst over seeds 1-3 (cost error, violation) in the comments.
const std::vector<ConstrainedCase> kCases = {
    {"ipopt", {}, 1e-6, 1e-6},         // 2e-8, 1.5e-8; 4e-9, 6e-9
    {"nlopt:slsqp", {}, 1e-6, 1e-6},   // 5e-8, 8.2e-8; 1.2e-7, 2.6e-7
    {"nlopt:mma", {}, 0.0, 1e-6},      //               3.4e-8, 6.2e-8
    {"nlopt:ccsaq", {}, 0.0, 1e-6},    //               9.5e-9, 2.3e-8
    {"nlopt:cobyla", {}, 1e-6, 1e-6},  // 3.6e-7, 9.6e-7; 6.0e-7, 9.0e-7
    // ISRES meets an equality only approximately (stochastic ranking trades it off
    // against the cost): HS071 is posed with a looser tolerance for it.
    {"nlopt:isres", {{"max_evaluations", "20000"}}, 0.5, 1e-5, 1e-3},  // 0.25, 9.6e-4; 9e-7
};

class Constrained : public ::testing::TestWithParam<ConstrainedCase> {};

TEST_P(Constrained, SolvesHs071AndTwoCubicsWithFeasibleAnswers) {
  const auto solver = builtin_solvers().make(GetParam().solver, GetParam().options);
  const auto hs071 = testing::hs071(GetParam().hs071_violation);
  const auto cubics = testing::two_cubics();
  WarmStart classic;  // HS071's classic start; the two-cubics start of NLopt's tutorial
  classic.previous_best = Eigen::Vector4d(1.0, 5.0, 5.0, 1.0);
  WarmStart tutorial;
  tutorial.previous_best = Eigen::Vector2d(1.234, 5.678);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    if (GetParam().hs071_tolerance > 0.0) {
      const auto result = solver->solve(hs071, classic, seed);
      ASSERT_TRUE(result.usable()) << to_string(result.status) << " " << result.message;
      EXPECT_NEAR(result.cost, 17.0140173, GetParam().hs071_tolerance);
      EXPECT_LE(result.constraint_violation, hs071.constraint_tolerance());
      if (GetParam().hs071_tolerance <= 1e-6) {
        EXPECT_LT((result.best - testing::kHs071Optimum).cwiseAbs().maxCoeff(), 1e-5)
            << result.best.transpose();
      }
    } else {
      try {
        solver->solve(hs071, classic, seed);
        FAIL() << "no error";
      } catch (const InputError& error) {
        EXPECT_THAT(error.what(), HasSubstr("1 equality constraints"));
        EXPECT_THAT(error.what(), HasSubstr(GetParam().solver));
      }
    }
    const auto result = solver->solve(cubics, tutorial, seed);
    ASSERT_TRUE(result.usable()) << to_string(result.status) << " " << result.message;
    EXPECT_NEAR(result.cost, std::sqrt(8.0 / 27.0), GetParam().two_cubics_tolerance);
    EXPECT_LE(result.constraint_violation, cubics.constraint_tolerance());
    // The log ends at the answer, as for every backend.
    ASSERT_FALSE(result.best_cost_log.empty());
    EXPECT_DOUBLE_EQ(result.best_cost_log.back(), result.cost);
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, Constrained, ::testing::ValuesIn(kCases),
                         [](const auto& param_info) {
                           std::string name = param_info.param.solver;
                           for (char& c : name) c = std::isalnum(c) ? c : '_';
                           return name;
                         });

TEST(ConstrainedBackends, EveryBackendThatTakesConstraintsHasACase) {
  for (const SolverInfo& info : builtin_solvers().list()) {
    if (!info.capabilities.handles_constraints) continue;
    const bool covered = std::any_of(kCases.begin(), kCases.end(),
                                     [&](const auto& c) { return c.solver == info.name; });
    EXPECT_TRUE(covered) << info.name;
  }
}

TEST(ConstrainedBackends, TheListingStatesWhatEachBackendDeclares) {
  for (const SolverInfo& info : builtin_solvers().list()) {
    if (!info.available) continue;
    const SolverCapabilities made = builtin_solvers().make(info.name)->capabilities();
    SCOPED_TRACE(info.name);
    EXPECT_EQ(made.needs_gradient, info.capabilities.needs_gradient);
    EXPECT_EQ(made.handles_constraints, info.capabilities.handles_constraints);
    EXPECT_EQ(made.handles_equality_constraints, info.capabilities.handles_equality_constraints);
    EXPECT_EQ(made.stochastic, info.capabilities.stochastic);
    EXPECT_EQ(made.uses_previous_best, info.capabilities.uses_previous_best);
    EXPECT_EQ(made.uses_previous_population, info.capabilities.uses_previous_population);
  }
}

TEST(ConstrainedBackends, ABackendThatCannotTakeConstraintsRefusesThem) {
  const auto cubics = testing::two_cubics();
  for (const std::string name : {"de", "pre-dmpc-de", "pso", "nlopt:lbfgs", "nlopt:bobyqa"}) {
    try {
      builtin_solvers().make(name)->solve(cubics);
      FAIL() << name << ": no error";
    } catch (const InputError& error) {
      EXPECT_THAT(error.what(), HasSubstr("solver '" + name + "' on two-cubics"));
      EXPECT_THAT(error.what(), HasSubstr("2 inequality constraints"));
      EXPECT_THAT(error.what(), HasSubstr("cannot take constraints"));
    }
  }
}

// x in [0, 1] with x >= 2: no backend can meet it.
struct Identity {
  template <class Vector>
  typename Vector::Scalar operator()(const Vector& x) const {
    return x[0];
  }
};
struct AtLeastTwo {
  template <class Vector>
  VectorX<typename Vector::Scalar> operator()(const Vector& x) const {
    VectorX<typename Vector::Scalar> c(1);
    c[0] = 2.0 - x[0];
    return c;
  }
};

TEST(ConstrainedBackends, AnAnswerOutsideTheConstraintsIsInfeasibleAndNotUsed) {
  const ConstrainedFunctionProblem<Identity, AtLeastTwo> impossible(
      "impossible", Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1), Identity{}, AtLeastTwo{}, 1,
      0);
  for (const std::string name : {"nlopt:slsqp", "nlopt:cobyla", "nlopt:mma", "ipopt"}) {
    SCOPED_TRACE(name);
    const auto result = builtin_solvers().make(name)->solve(impossible);
    EXPECT_FALSE(result.usable());
    if (result.status == SolveStatus::infeasible) {
      EXPECT_GE(result.constraint_violation, 1.0 - 1e-9);
      EXPECT_THAT(result.message, HasSubstr("constraint 0 violated by"));
    } else {
      EXPECT_EQ(result.status, SolveStatus::failed) << result.message;
    }
  }
}

}  // namespace
}  // namespace skein::solvers
