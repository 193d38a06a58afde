// Batch evaluation (LocalProblem::evaluate_batch): the population backends evaluate
// each generation in one call, and their results depend on the seed alone, not on how
// the problem evaluates a batch. A problem whose batch goes through its columns in
// reverse order gives the same answers, populations and logs bit for bit; and every
// evaluation a backend counts reaches the problem through a batch of the generation's
// size (GL-PSO, whose particles learn from each other within a generation, evaluates
// its initial swarm as one batch and then one point at a time).
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "framework_support.hpp"
#include "skein/solvers/builtin_solvers.hpp"

namespace skein::solvers {
namespace {

// Forwards to a problem, recording the batches asked for, and evaluates each batch
// one column at a time from the last to the first.
class ReversedBatches final : public LocalProblem {
 public:
  explicit ReversedBatches(const LocalProblem& inner) : inner_(inner) {}

  int dimension() const override { return inner_.dimension(); }
  const Eigen::VectorXd& lower_bounds() const override { return inner_.lower_bounds(); }
  const Eigen::VectorXd& upper_bounds() const override { return inner_.upper_bounds(); }
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& decision) const override {
    ++scalar_calls_;
    return inner_.evaluate(decision);
  }
  int inequality_constraint_count() const override { return inner_.inequality_constraint_count(); }
  int equality_constraint_count() const override { return inner_.equality_constraint_count(); }
  double constraint_tolerance() const override { return inner_.constraint_tolerance(); }
  void evaluate_constraints(const Eigen::Ref<const Eigen::VectorXd>& decision,
                            Eigen::Ref<Eigen::VectorXd> values) const override {
    inner_.evaluate_constraints(decision, values);
  }
  void evaluate_batch(const Eigen::Ref<const Eigen::MatrixXd>& decisions,
                      Eigen::Ref<Eigen::VectorXd> costs,
                      Eigen::Ref<Eigen::MatrixXd> values) const override {
    batches_.push_back(decisions.cols());
    for (Eigen::Index k = decisions.cols() - 1; k >= 0; --k) {
      costs[k] = inner_.evaluate(decisions.col(k));
      if (constraint_count() > 0) inner_.evaluate_constraints(decisions.col(k), values.col(k));
    }
  }
  std::string label() const override { return inner_.label(); }

  const std::vector<Eigen::Index>& batches() const { return batches_; }
  long long scalar_calls() const { return scalar_calls_; }

 private:
  const LocalProblem& inner_;
  // A solve runs on one thread; these are the test's record of it.
  mutable std::vector<Eigen::Index> batches_;
  mutable long long scalar_calls_ = 0;
};

struct BatchCase {
  std::string solver;
  OptionMap options;
  // The size of each generation's batch after the first (the population's); 0: the
  // backend evaluates its generations one point at a time.
  Eigen::Index generation_batch;
};
void PrintTo(const BatchCase& c, std::ostream* out) { *out << c.solver; }

const std::vector<BatchCase> kBatchCases = {
    {"de", {{"population", "12"}, {"max_generations", "30"}}, 12},
    {"pre-dmpc-de", {{"population", "12"}, {"max_generations", "30"}}, 12},
    {"pso", {{"population", "12"}, {"max_generations", "30"}}, 12},
    // Two elites carry over unevaluated.
    {"ga", {{"population", "12"}, {"elites", "2"}, {"max_generations", "30"}}, 10},
    {"shade", {{"population", "12"}, {"max_generations", "30"}}, 12},
    {"glpso", {{"population", "12"}, {"max_generations", "30"}}, 0},
};

class Batches : public ::testing::TestWithParam<BatchCase> {};

TEST_P(Batches, TheResultDoesNotDependOnHowTheProblemEvaluatesABatch) {
  const BatchCase& c = GetParam();
  const auto solver = builtin_solvers().make(c.solver, c.options);
  const auto constrained = testing::two_cubics();
  const FunctionProblem rosenbrock = testing::rosenbrock(6);
  WarmStart warm;
  warm.previous_best = Eigen::Vector2d(1.234, 5.678);
  for (const LocalProblem* problem : std::vector<const LocalProblem*>{&constrained, &rosenbrock}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      SCOPED_TRACE(problem->label() + ", seed " + std::to_string(seed));
      const WarmStart start = problem == &constrained ? warm : WarmStart{};
      const SolveResult direct = solver->solve(*problem, start, seed);
      const ReversedBatches reversed(*problem);
      const SolveResult other = solver->solve(reversed, start, seed);
      testing::expect_same_solve(direct, other);

      // Every counted evaluation came through a batch: the initial population's, then
      // one a generation.
      const auto& batches = reversed.batches();
      ASSERT_FALSE(batches.empty());
      const auto population = static_cast<Eigen::Index>(std::stoi(c.options.at("population")));
      EXPECT_EQ(batches.front(), population);
      if (c.generation_batch == 0) {
        EXPECT_EQ(batches.size(), 1u);
        EXPECT_EQ(reversed.scalar_calls() + population, other.evaluations);
        continue;
      }
      EXPECT_EQ(reversed.scalar_calls(), 0);
      long long total = 0;
      for (std::size_t b = 0; b < batches.size(); ++b) {
        if (b > 0) {
          EXPECT_EQ(batches[b], c.generation_batch) << "batch " << b;
        }
        total += batches[b];
      }
      EXPECT_EQ(total, other.evaluations);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryPopulationBackend, Batches, ::testing::ValuesIn(kBatchCases),
                         [](const ::testing::TestParamInfo<BatchCase>& param) {
                           std::string name = param.param.solver;
                           for (char& ch : name) {
                             if (ch == '-') ch = '_';
                           }
                           return name;
                         });

// The default batch is the scalar calls, column by column.
TEST(DefaultBatch, IsTheScalarEvaluationOfEachColumn) {
  const auto problem = testing::two_cubics();
  Eigen::MatrixXd decisions(2, 4);
  decisions << 0.1, 1.0, 2.0, 5.0, 0.5, 8.0, 0.2, 3.0;
  Eigen::VectorXd costs(4);
  Eigen::MatrixXd values(problem.constraint_count(), 4);
  problem.evaluate_batch(decisions, costs, values);
  Eigen::VectorXd scalar(problem.constraint_count());
  for (Eigen::Index k = 0; k < 4; ++k) {
    EXPECT_EQ(costs[k], problem.evaluate(decisions.col(k)));
    problem.evaluate_constraints(decisions.col(k), scalar);
    EXPECT_EQ(values.col(k), scalar);
  }
}

}  // namespace
}  // namespace skein::solvers
