// Exact derivatives in the core: a cost is differentiable only when every term it
// switches on is, and extracting derivatives from dual numbers (dual.hpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "skein/framework/error.hpp"
#include "skein/framework/mpc/cost.hpp"
#include "skein/framework/mpc/mpc_problem.hpp"
#include "skein/framework/mpc/terms/effort_term.hpp"
#include "skein/framework/optimization/dual.hpp"
#include "term_without_derivatives.hpp"
#include "test_model.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;

TEST(Derivatives, ACostWithAPlainTermOffersNone) {
  const Horizon horizon{4, 0.5};
  auto dynamics = std::make_shared<testing::PlanarDoubleIntegrator>(1.0, 5.0);
  auto cost = std::make_shared<Cost>();
  cost->add(std::make_shared<EffortTerm>("test.effort"), 1.0);
  cost->add(std::make_shared<testing::TermWithoutDerivatives>(), 1.0);
  const MpcProblem problem(0, 0.0, dynamics, horizon, Eigen::Vector4d(1.0, -2.0, 0.5, 0.0), cost,
                           {});
  EXPECT_FALSE(problem.has_gradient());
  EXPECT_FALSE(problem.has_hessian());
  Eigen::VectorXd z = Eigen::VectorXd::Zero(problem.dimension());
  Eigen::VectorXd gradient(problem.dimension());
  try {
    problem.evaluate_with_gradient(z, gradient);
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_THAT(error.what(), HasSubstr("agent 0 at t = 0"));
    EXPECT_THAT(error.what(), HasSubstr("offers no gradient"));
  }
  // Switched off, the plain term no longer stands in the way.
  cost->set_enabled("test.plain", false);
  EXPECT_TRUE(problem.has_gradient());
}

TEST(Derivatives, ExtractingFromAConstantGivesZeros) {
  const Dual constant = constant_like(dual_variables(Eigen::Vector2d(1.0, 2.0))[0], 3.0);
  Eigen::VectorXd gradient = Eigen::VectorXd::Constant(2, 9.0);
  extract_gradient(Dual(3.0), 2, gradient);
  EXPECT_EQ(gradient, Eigen::VectorXd::Zero(2));
  extract_gradient(constant, 2, gradient);
  EXPECT_EQ(gradient, Eigen::VectorXd::Zero(2));
  // x0^2 x1 at (1, 2): gradient (4, 1), Hessian [[4, 2], [2, 0]].
  const auto x = dual2_variables(Eigen::Vector2d(1.0, 2.0));
  const Dual2 y = x[0] * x[0] * x[1];
  Eigen::MatrixXd hessian(2, 2);
  extract_hessian(y, 2, gradient, hessian);
  EXPECT_EQ(gradient, Eigen::Vector2d(4.0, 1.0));
  EXPECT_EQ(hessian, (Eigen::Matrix2d() << 4.0, 2.0, 2.0, 0.0).finished());
}

TEST(Dual, DistanceAtZeroHasAFiniteSubgradientOnDualNumbers) {
  const Eigen::Vector3d x(2.0, -1.0, 4.0);
  const VectorX<Dual> a = dual_variables(x);
  const Dual d = distance(a, x);  // the same point: distance 0
  EXPECT_EQ(d.value(), 0.0);
  ASSERT_TRUE(d.derivatives().allFinite()) << d.derivatives().transpose();
  // A subgradient of |.| at 0 is any unit vector; skein takes the first axis.
  EXPECT_DOUBLE_EQ(d.derivatives()[0], 1.0);
  EXPECT_DOUBLE_EQ(d.derivatives().tail<2>().norm(), 0.0);

  const VectorX<Dual2> b = dual2_variables(x);
  const Dual2 d2 = distance(b, x);
  EXPECT_EQ(value_of(d2), 0.0);
  Eigen::VectorXd gradient(3);
  Eigen::MatrixXd hessian(3, 3);
  extract_hessian(d2, 3, gradient, hessian);
  EXPECT_TRUE(gradient.allFinite());
  EXPECT_TRUE(hessian.allFinite());
  EXPECT_DOUBLE_EQ(gradient[0], 1.0);
  EXPECT_DOUBLE_EQ(hessian.norm(), 0.0);

  // Below the coincidence threshold the chain rule through sqrt would underflow; the
  // value is still the distance.
  const Eigen::Vector3d tiny = x + Eigen::Vector3d(1e-200, 0, 0);
  const Dual near = distance(dual_variables(tiny), x);
  EXPECT_EQ(near.value(), 0.0);  // 1e-200 squared underflows; the distance is 0 to double
  const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  const Dual small = distance(dual_variables(Eigen::Vector3d(-1e-10, 0, 0)), origin);
  EXPECT_DOUBLE_EQ(small.value(), 1e-10);
  EXPECT_DOUBLE_EQ(small.derivatives()[0], -1.0) << "signed as the offset";
  EXPECT_TRUE(near.derivatives().allFinite());
}

TEST(Dual, DistanceAwayFromZeroIsTheExactDerivative) {
  const Eigen::Vector3d x(3.0, 4.0, 0.0);
  const Dual d = distance(dual_variables(x), Eigen::Vector3d::Zero().eval());
  EXPECT_DOUBLE_EQ(d.value(), 5.0);
  EXPECT_NEAR(d.derivatives()[0], 0.6, 1e-15);
  EXPECT_NEAR(d.derivatives()[1], 0.8, 1e-15);
  const Dual n = norm_of(dual_variables(x));
  EXPECT_DOUBLE_EQ(n.value(), 5.0);
  EXPECT_NEAR(n.derivatives()[1], 0.8, 1e-15);
  const Dual zero = norm_of(dual_variables(Eigen::Vector2d::Zero()));
  EXPECT_TRUE(zero.derivatives().allFinite());
}

}  // namespace
}  // namespace skein
