// The formation plugin on inputs that once hung or crashed: coincident vehicles (the
// derivative of a distance at zero) and distances that overflow (slot assignment).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "skein/formation/random_start.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/mpc/mpc_problem.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "test_support.hpp"

namespace skein::formation {
namespace {

using ::testing::HasSubstr;

// Wing uav2 of paper-sim2 moved onto uav3's start: at q = 0 the two are 0 m apart, and
// while both fly the same heading at the same speed they stay so over the horizon.
MpcProblem coincident_wing_problem(const std::string& collision) {
  Horizon horizon;
  auto agents = testing::agents_of("scenarios/paper-sim2.yaml", &horizon,
                                   {"problem.collision=" + collision,
                                    "problem.vehicles=[{name: uav1, start_m: [0, 0, 60]},"
                                    " {name: uav2, start_m: [-100, -100, 60]},"
                                    " {name: uav3, start_m: [-100, -100, 60]}]",
                                    "problem.formation.slots=[[-50, 50, 0], [-50, -50, 0]]"});
  const auto neighbours = testing::neighbours_of(agents, 1, horizon);
  return MpcProblem(1, 0.0, agents[1].dynamics, horizon, agents[1].initial_state, agents[1].cost,
                    neighbours, std::nullopt, agents[1].constraints);
}

TEST(FormationHardening, CoincidentVehiclesHaveFiniteDerivatives) {
  for (const std::string collision : {"penalty", "constraint"}) {
    const MpcProblem problem = coincident_wing_problem(collision);
    const int n = problem.dimension();
    // Zero controls hold the wing on its neighbour for the whole horizon.
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    Eigen::VectorXd gradient(n);
    Eigen::MatrixXd hessian(n, n);
    const double value = problem.evaluate_with_hessian(zero, gradient, hessian);
    EXPECT_TRUE(std::isfinite(value)) << collision;
    EXPECT_TRUE(gradient.allFinite()) << collision << ": " << gradient.transpose();
    EXPECT_TRUE(hessian.allFinite()) << collision;
    EXPECT_DOUBLE_EQ(problem.evaluate_with_gradient(zero, gradient), value) << collision;
    EXPECT_TRUE(gradient.allFinite()) << collision;
    if (collision == "penalty") {
      // The collision penalty is at its largest there, and its gradient must not be
      // zero: a gradient backend has to be able to leave the point.
      EXPECT_GT(gradient.norm(), 0.0);
      continue;
    }
    const int m = problem.constraint_count();
    ASSERT_GT(m, 0);
    Eigen::VectorXd values(m);
    Eigen::MatrixXd jacobian(m, n);
    problem.evaluate_constraint_jacobian(zero, values, jacobian);
    EXPECT_TRUE(values.allFinite());
    EXPECT_TRUE(jacobian.allFinite());
    Eigen::MatrixXd weighted(n, n);
    problem.evaluate_constraint_hessian(zero, Eigen::VectorXd::Ones(m), weighted);
    EXPECT_TRUE(weighted.allFinite());
  }
}

// Before, Ipopt's linear solver received NaN and crashed (SIGSEGV in MUMPS), and
// nlopt:mma spun; every gradient backend now returns a usable plan from the point.
TEST(FormationHardening, GradientBackendsSolveFromACoincidentStart) {
  const MpcProblem problem = coincident_wing_problem("penalty");
  for (const std::string solver : {"ipopt", "nlopt:mma", "nlopt:lbfgs", "nlopt:slsqp"}) {
    WarmStart start;
    start.previous_best = Eigen::VectorXd::Zero(problem.dimension());
    const auto result = solvers::builtin_solvers().make(solver)->solve(problem, start, 1);
    EXPECT_TRUE(result.usable()) << solver << ": " << result.message;
    EXPECT_TRUE(std::isfinite(result.cost)) << solver;
  }
  // Under the separation constraint the coincident wing cannot be 2D away one step
  // later (it turns at most 36 deg/s): Ipopt must say so, not die on invalid numbers.
  const MpcProblem constrained = coincident_wing_problem("constraint");
  const auto result = solvers::builtin_solvers().make("ipopt")->solve(constrained, {}, 1);
  EXPECT_FALSE(result.usable());
  EXPECT_THAT(result.message, HasSubstr("Infeasible_Problem_Detected"));
}

// The Hungarian assignment loops until it finds a finite reduced cost; with overflowing
// distances it used to search forever.
TEST(FormationHardening, SlotAssignmentRefusesDistancesThatOverflow) {
  const std::vector<Eigen::Vector3d> wings{{0, 1e200, 0}, {0, -1e200, 0}};
  const std::vector<Eigen::Vector3d> slots{{-50, 50, 0}, {-50, -50, 0}};
  try {
    assign_slots(wings, slots);
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("cannot assign slots"));
  }
  const std::vector<Eigen::Vector3d> nan_wing{{std::numeric_limits<double>::quiet_NaN(), 0, 0},
                                              {0, 0, 0}};
  EXPECT_THROW(assign_slots(nan_wing, slots), InputError);
  // Finite, far apart: still the nearest assignment (wing 0 is nearer slot 1).
  const std::vector<Eigen::Vector3d> far{{0, -1e6, 0}, {0, 1e6, 0}};
  EXPECT_EQ(assign_slots(far, slots), (std::vector<int>{1, 0}));
}

}  // namespace
}  // namespace skein::formation
