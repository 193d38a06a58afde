// Constraints: every backend that takes them solves HS071 (inequality and equality;
// optimum 17.014) and NLopt's two-cubics problem (inequalities only) to a stated
// tolerance, with feasible answers; the backends that cannot take constraints refuse
// them by name; an answer outside the constraints is `infeasible`, never used. The
// evolutionary backends' feasibility-first selection gets its own problems over 20
// seeds (EvolutionaryConstrained).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework_support.hpp"
#include "skein/framework/error.hpp"
#include "skein/solvers/builtin_solvers.hpp"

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
const std::vector<ConstrainedCase> kConstrainedCases = {
    {"ipopt", {}, 1e-6, 1e-6},         // 2e-8, 1.5e-8; 4e-9, 6e-9
    {"nlopt:slsqp", {}, 1e-6, 1e-6},   // 5e-8, 8.2e-8; 1.2e-7, 2.6e-7
    {"nlopt:mma", {}, 0.0, 1e-6},      //               3.4e-8, 6.2e-8
    {"nlopt:ccsaq", {}, 0.0, 1e-6},    //               9.5e-9, 2.3e-8
    {"nlopt:cobyla", {}, 1e-6, 1e-6},  // 3.6e-7, 9.6e-7; 6.0e-7, 9.0e-7
    // ISRES meets an equality only approximately (stochastic ranking trades it off
    // against the cost): HS071 is posed with a looser tolerance for it.
    {"nlopt:isres", {{"max_evaluations", "20000"}}, 0.5, 1e-5, 1e-3},  // 0.25, 9.6e-4; 9e-7
    // The evolutionary backends, feasibility first (HS071's equality is refused), at
    // their default budgets; ga's paper settings refine too slowly for that, so it gets
    // a population of 100 and 3000 generations without the stall rule.
    {"de", {}, 0.0, 1e-5},           // 6.1e-7, 9.9e-7
    {"pre-dmpc-de", {}, 0.0, 0.02},  // 0.0088 (seed 3 stalls after 40 generations), 9.9e-7
    {"pso", {}, 0.0, 1e-5},          // 6.0e-7, 9.9e-7
    {"ga",
     {{"population", "100"}, {"max_generations", "3000"}, {"stall_generations", "0"}},
     0.0,
     0.15},                    // 0.071, 0
    {"glpso", {}, 0.0, 1e-5},  // 2.8e-6, 1.0e-6
    {"shade", {}, 0.0, 1e-5},  // 6.1e-7, 9.9e-7
    // pagmo's two that take constraints, through pagmo's own handling; equalities are
    // refused (they left HS071 infeasible at the default budget).
    {"pagmo:gaco", {}, 0.0, 0.1},  // 0.040
    {"pagmo:ihs", {}, 0.0, 1e-4},  // 3.8e-5
};

class Constrained : public ::testing::TestWithParam<ConstrainedCase> {};

TEST_P(Constrained, SolvesHs071AndTwoCubicsWithFeasibleAnswers) {
  if (!builtin_solvers().info(GetParam().solver).available) {
    GTEST_SKIP() << GetParam().solver << " not compiled in";
  }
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

INSTANTIATE_TEST_SUITE_P(Backends, Constrained, ::testing::ValuesIn(kConstrainedCases),
                         [](const auto& param_info) {
                           std::string name = param_info.param.solver;
                           for (char& c : name) c = std::isalnum(c) ? c : '_';
                           return name;
                         });

TEST(ConstrainedBackends, EveryBackendThatTakesConstraintsHasACase) {
  for (const SolverInfo& info : builtin_solvers().list()) {
    if (!info.capabilities.handles_constraints) continue;
    const bool covered = std::any_of(kConstrainedCases.begin(), kConstrainedCases.end(),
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
  for (const std::string name : {"nlopt:lbfgs", "nlopt:bobyqa", "nlopt:neldermead"}) {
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

// The evolutionary backends take inequality constraints by feasibility-first
// selection (feasibility_rule.hpp). Over 20 seeds each, at its default budget: a
// sphere whose centre lies outside a feasible ball (optimum on the boundary), a
// feasible region too small to hit by sampling (about 3e-9 of the box) away from the
// unconstrained optimum, and a problem with no feasible point at all.

// min |x - c|^2 s.t. |x|^2 <= 1, c = (2, -2, 1, 0), |c| = 3: x* = c / 3, cost 4.
struct OffsetSphere {
  template <class Vector>
  typename Vector::Scalar operator()(const Vector& x) const {
    const Eigen::Vector4d centre(2.0, -2.0, 1.0, 0.0);
    typename Vector::Scalar sum(0.0);
    for (int i = 0; i < 4; ++i) sum += (x[i] - centre[i]) * (x[i] - centre[i]);
    return sum;
  }
};
struct InsideUnitBall {
  template <class Vector>
  VectorX<typename Vector::Scalar> operator()(const Vector& x) const {
    VectorX<typename Vector::Scalar> c(1);
    c[0] = x.squaredNorm() - 1.0;
    return c;
  }
};
// min |x|^2 s.t. |x - p|^2 <= r^2, p = (2, 2, 2, 2), r = 0.05: the nearest point of
// the small ball, x* = p (1 - r / 4), cost (4 - r)^2 = 15.6025.
struct SquaredNorm {
  template <class Vector>
  typename Vector::Scalar operator()(const Vector& x) const {
    return x.squaredNorm();
  }
};
struct InsideSmallBall {
  template <class Vector>
  VectorX<typename Vector::Scalar> operator()(const Vector& x) const {
    VectorX<typename Vector::Scalar> c(1);
    typename Vector::Scalar sum(0.0);
    for (int i = 0; i < 4; ++i) sum += (x[i] - 2.0) * (x[i] - 2.0);
    c[0] = sum - 0.05 * 0.05;
    return c;
  }
};

ConstrainedFunctionProblem<OffsetSphere, InsideUnitBall> offset_sphere() {
  return {"offset-sphere",
          Eigen::VectorXd::Constant(4, -4.0),
          Eigen::VectorXd::Constant(4, 4.0),
          OffsetSphere{},
          InsideUnitBall{},
          1,
          0};
}
ConstrainedFunctionProblem<SquaredNorm, InsideSmallBall> small_ball() {
  return {"small-ball",
          Eigen::VectorXd::Constant(4, -5.0),
          Eigen::VectorXd::Constant(4, 5.0),
          SquaredNorm{},
          InsideSmallBall{},
          1,
          0};
}

struct EvolutionaryCase {
  std::string solver;
  OptionMap options;
  double offset_sphere_tolerance;  // worst |cost - 4| over seeds 1-20
  double small_ball_tolerance;     // worst |cost - 15.6025| over seeds 1-20
  double impossible_tolerance;     // worst |violation - 1| on the impossible problem
};
void PrintTo(const EvolutionaryCase& c, std::ostream* out) { *out << c.solver; }

// Measured worst cost errors over seeds 1-20 in the comments (every violation below
// the 1e-6 tolerance); ga as in the HS071 table above.
const std::vector<EvolutionaryCase> kEvolutionaryCases = {
    {"de", {}, 0.02, 0.02, 1e-9},           // 0.0063, 0.0057
    {"pre-dmpc-de", {}, 0.02, 0.02, 1e-9},  // as de: no warm start given
    {"pso", {}, 0.005, 0.005, 1e-9},        // 0.00096, 0.0015
    {"ga",
     {{"population", "100"}, {"max_generations", "3000"}, {"stall_generations", "0"}},
     1.5,
     0.5,
     0.05},                            // 0.82, 0.15; 0.024 on the impossible problem
    {"glpso", {}, 0.01, 1e-3, 1e-9},   // 0.0028, 8.2e-5
    {"shade", {}, 0.005, 2e-3, 1e-9},  // 0.0010, 0.00029
};

class EvolutionaryConstrained : public ::testing::TestWithParam<EvolutionaryCase> {};

template <class Problem>
void expect_feasible_near(const EvolutionaryCase& c, const Problem& problem, double optimum,
                          double tolerance) {
  const std::string& solver = c.solver;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto result = builtin_solvers().make(solver, c.options)->solve(problem, {}, seed);
    ASSERT_TRUE(result.usable()) << to_string(result.status) << " " << result.message;
    EXPECT_LE(problem.constraint_violation(result.best).amount, problem.constraint_tolerance());
    EXPECT_NEAR(result.cost, optimum, tolerance);
    EXPECT_DOUBLE_EQ(result.best_cost_log.back(), result.cost);
  }
}

TEST_P(EvolutionaryConstrained, FindsTheBoundaryOptimumOfASphereCentredOutsideTheBall) {
  expect_feasible_near(GetParam(), offset_sphere(), 4.0, GetParam().offset_sphere_tolerance);
}

TEST_P(EvolutionaryConstrained, FindsASmallFeasibleRegionAwayFromTheUnconstrainedOptimum) {
  expect_feasible_near(GetParam(), small_ball(), 3.95 * 3.95, GetParam().small_ball_tolerance);
}

TEST_P(EvolutionaryConstrained, AProblemWithoutAFeasiblePointComesBackInfeasible) {
  const ConstrainedFunctionProblem<Identity, AtLeastTwo> impossible(
      "impossible", Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1), Identity{}, AtLeastTwo{}, 1,
      0);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto result =
        builtin_solvers().make(GetParam().solver, GetParam().options)->solve(impossible, {}, seed);
    EXPECT_EQ(result.status, SolveStatus::infeasible) << result.message;
    EXPECT_FALSE(result.usable());
    // The least infeasible point is x = 1, one short of 2.
    EXPECT_GE(result.constraint_violation, 1.0);
    EXPECT_LE(result.constraint_violation, 1.0 + GetParam().impossible_tolerance);
    EXPECT_THAT(result.message, HasSubstr("constraint 0 violated by 1"));
    EXPECT_THAT(result.message, HasSubstr("; no feasible point among " +
                                          std::to_string(result.evaluations) + " evaluations"));
  }
}

TEST_P(EvolutionaryConstrained, TheSameSeedGivesTheSameResult) {
  const auto problem = small_ball();
  const auto solver = builtin_solvers().make(GetParam().solver, GetParam().options);
  const auto first = solver->solve(problem, {}, 7);
  const auto again = solver->solve(problem, {}, 7);
  const auto other = solver->solve(problem, {}, 8);
  testing::expect_same_solve(first, again);
  EXPECT_NE(first.best, other.best);
}

TEST_P(EvolutionaryConstrained, EqualityConstraintsAreRefusedByName) {
  try {
    builtin_solvers().make(GetParam().solver)->solve(testing::hs071());
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("solver '" + GetParam().solver + "' on hs071"));
    EXPECT_THAT(error.what(), HasSubstr("1 equality constraints and this solver cannot take them"));
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, EvolutionaryConstrained, ::testing::ValuesIn(kEvolutionaryCases),
                         [](const auto& param_info) {
                           std::string name = param_info.param.solver;
                           for (char& c : name) c = std::isalnum(c) ? c : '_';
                           return name;
                         });

}  // namespace
}  // namespace skein::solvers
