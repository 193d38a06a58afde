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

// A term that prepares its problem's time, counting how often it is asked to, and whose
// value is the time it prepared (or the context's, where nothing was prepared).
class PreparedTime final : public CostTerm {
 public:
  struct Time final : PreparedTerm {
    double time_s = 0.0;
  };
  std::string name() const override { return "test.prepared_time"; }
  std::string description() const override { return "the problem's time, prepared"; }
  std::shared_ptr<const PreparedTerm> prepare(const ProblemSetting& setting) const override {
    ++prepared_;
    auto time = std::make_shared<Time>();
    time->time_s = setting.time_s;
    return time;
  }
  double value(const CostContext& context) const override {
    ++evaluated_;
    if (context.prepared != nullptr) {
      ++with_prepared_;
      return static_cast<const Time*>(context.prepared)->time_s;
    }
    return context.time_s;
  }
  mutable int prepared_ = 0;
  mutable int evaluated_ = 0;
  mutable int with_prepared_ = 0;
};

// The preparation step: a local problem asks each counting term once, when it is built,
// and every evaluation of it, scalar or batch, finds the term's own work in its context.
// A term switched off is not asked.
TEST(MpcProblem, PreparesEachTermOnceAndHandsItToEveryEvaluation) {
  auto dynamics = std::make_shared<testing::PlanarDoubleIntegrator>(1.0, 5.0);
  auto cost = std::make_shared<Cost>();
  const auto term = std::make_shared<PreparedTime>();
  const auto unused = std::make_shared<PreparedTime>();
  cost->add(std::make_shared<EffortTerm>());
  cost->add(term, 2.0);
  const MpcProblem problem(0, 4.5, dynamics, Horizon{3, 0.5}, Eigen::VectorXd::Zero(4), cost, {});
  EXPECT_EQ(term->prepared_, 1);
  Eigen::VectorXd plan(6);
  plan << 1, 0, 0, 1, 0.5, 0.5;
  EXPECT_DOUBLE_EQ(problem.evaluate(plan), 2.5 + 2.0 * 4.5);
  Eigen::MatrixXd batch = plan.replicate(1, 3);
  Eigen::VectorXd costs(3);
  Eigen::MatrixXd none(0, 3);
  problem.evaluate_batch(batch, costs, none);
  EXPECT_EQ(costs, Eigen::VectorXd::Constant(3, 2.5 + 2.0 * 4.5));
  EXPECT_EQ(term->prepared_, 1);
  EXPECT_EQ(term->evaluated_, 4);
  EXPECT_EQ(term->with_prepared_, 4);

  Cost off;
  off.add(unused);
  off.set_enabled("test.prepared_time", false);
  const Fixture f;
  const Cost::Prepared prepared = off.prepare(ProblemSetting{0, 0.0, f.horizon, f.dynamics, {}});
  ASSERT_EQ(prepared.size(), 1u);
  EXPECT_EQ(prepared[0], nullptr);
  EXPECT_EQ(unused->prepared_, 0);
}

}  // namespace
}  // namespace skein
