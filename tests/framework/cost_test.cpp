#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "skein/framework/mpc/cost.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/mpc/mpc_problem.hpp"
#include "test_model.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;

// A term whose value is a fixed number, to check the weighting arithmetic.
class ConstantTerm final : public CostTerm {
 public:
  ConstantTerm(std::string name, double value) : name_(std::move(name)), value_(value) {}
  std::string name() const override { return name_; }
  std::string description() const override { return "constant"; }
  double value(const CostContext&) const override { return value_; }

 private:
  std::string name_;
  double value_;
};

// Sum of squared controls: depends on the plan, to check MpcProblem's wiring.
class EffortTerm final : public CostTerm {
 public:
  std::string name() const override { return "test.effort"; }
  std::string description() const override { return "sum of squared controls"; }
  double value(const CostContext& context) const override { return context.controls.squaredNorm(); }
};

struct Fixture {
  Horizon horizon{2, 0.5};
  testing::PlanarDoubleIntegrator dynamics{1.0, 5.0};
  Eigen::MatrixXd states = Eigen::MatrixXd::Zero(4, 3);
  Eigen::MatrixXd controls = Eigen::MatrixXd::Zero(2, 2);
  Eigen::Ref<const Eigen::MatrixXd> states_view{states};
  Eigen::Ref<const Eigen::MatrixXd> controls_view{controls};
  CostContext context() const {
    return {0, 0.0, horizon, dynamics, states_view, controls_view, {}};
  }
};

Cost three_terms() {
  Cost cost;
  cost.add(std::make_shared<ConstantTerm>("a.one", 1.0), 2.0);
  cost.add(std::make_shared<ConstantTerm>("a.two", 10.0), 0.5);
  cost.add(std::make_shared<ConstantTerm>("b.three", 100.0));
  return cost;
}

TEST(Cost, IsTheWeightedSumOfEnabledTerms) {
  const Fixture f;
  Cost cost = three_terms();
  EXPECT_DOUBLE_EQ(cost.evaluate(f.context()), 2.0 + 5.0 + 100.0);
  cost.set_enabled("b.three", false);
  EXPECT_DOUBLE_EQ(cost.evaluate(f.context()), 7.0);
  cost.set_weight("a.one", 4.0);
  EXPECT_DOUBLE_EQ(cost.evaluate(f.context()), 9.0);
  const auto breakdown = cost.breakdown(f.context());
  ASSERT_EQ(breakdown.size(), 2u);
  EXPECT_EQ(breakdown[0].first, "a.one");
  EXPECT_DOUBLE_EQ(breakdown[0].second, 4.0);
}

TEST(Cost, ListsTermsInOrder) {
  EXPECT_EQ(three_terms().names(), (std::vector<std::string>{"a.one", "a.two", "b.three"}));
}

TEST(Cost, UnknownNamesListTheValidOnes) {
  Cost cost = three_terms();
  try {
    cost.set_weight("a.tree", 1.0);
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("unknown cost term 'a.tree'"));
    EXPECT_THAT(error.what(), HasSubstr("a.one, a.two, b.three"));
  }
  EXPECT_THROW(cost.set_enabled("nope", false), InputError);
  EXPECT_THROW(static_cast<void>(cost.weight("nope")), InputError);
}

TEST(Cost, RejectsNegativeOrNonFiniteWeights) {
  Cost cost = three_terms();
  EXPECT_THROW(cost.set_weight("a.one", -1.0), InputError);
  EXPECT_THROW(cost.set_weight("a.one", std::nan("")), InputError);
  EXPECT_THROW(cost.add(std::make_shared<ConstantTerm>("a.one", 1.0)), Error);
}

TEST(MpcProblem, EvaluatesTheCostOfTheRolledOutPlan) {
  auto dynamics = std::make_shared<testing::PlanarDoubleIntegrator>(1.0, 5.0);
  auto cost = std::make_shared<Cost>();
  cost->add(std::make_shared<EffortTerm>(), 3.0);
  const MpcProblem problem(0, 0.0, dynamics, Horizon{3, 0.5}, Eigen::VectorXd::Zero(4), cost, {});
  EXPECT_EQ(problem.dimension(), 6);
  EXPECT_EQ(problem.lower_bounds(), Eigen::VectorXd::Constant(6, -1.0));
  Eigen::VectorXd plan(6);
  plan << 1, 0, 0, 1, 0.5, 0.5;
  EXPECT_DOUBLE_EQ(problem.evaluate(plan), 3.0 * (1 + 1 + 0.25 + 0.25));
  const Prediction p = problem.predict(plan);
  EXPECT_EQ(p.count(), 4);
  EXPECT_NEAR(p.states(0, 1), 0.125, 1e-12);
}

}  // namespace
}  // namespace skein
