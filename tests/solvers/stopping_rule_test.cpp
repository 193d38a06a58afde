#include <gtest/gtest.h>

#include "skein/solvers/stopping_rule.hpp"

namespace skein::solvers {
namespace {

TEST(StoppingRule, StopsAtTheGenerationCap) {
  StoppingOptions options;
  options.max_generations = 3;
  options.stall_generations = 0;
  ConvergenceTracker tracker(options, 10);
  for (int g = 0; g <= 2; ++g) {
    tracker.record(10.0 - g, 10 * (g + 1));
    EXPECT_FALSE(tracker.stop_reason());
  }
  tracker.record(5.0, 40);
  EXPECT_EQ(tracker.stop_reason(), SolveStatus::iteration_limit);
  const SolveResult result =
      tracker.result(*tracker.stop_reason(), Eigen::VectorXd::Zero(2), 5.0, Eigen::MatrixXd());
  EXPECT_EQ(result.iterations, 3);
  EXPECT_EQ(result.iterations_to_best, 3);
  EXPECT_EQ(result.evaluations, 40);
  EXPECT_EQ(result.best_cost_log, (std::vector<double>{10, 9, 8, 5}));
}

TEST(StoppingRule, StallNeedsAWholeWindowWithoutRelativeImprovement) {
  StoppingOptions options;
  options.stall_generations = 2;
  options.stall_tolerance = 1e-3;
  ConvergenceTracker tracker(options, 10);
  tracker.record(100.0, 1);
  tracker.record(99.0, 2);  // improves by 1 %
  EXPECT_FALSE(tracker.stop_reason());
  tracker.record(98.95, 3);  // 1.05 over the window of two: still more than 0.1 %
  EXPECT_FALSE(tracker.stop_reason());
  tracker.record(98.94, 4);  // 0.06 over the last two generations: below 0.1 % of 99
  EXPECT_EQ(tracker.stop_reason(), SolveStatus::stalled);
}

TEST(StoppingRule, TargetAndBudgetComeFirst) {
  StoppingOptions options;
  options.target_cost = 1.0;
  options.max_evaluations = 100;
  ConvergenceTracker target(options, 10);
  target.record(0.5, 1000);
  EXPECT_EQ(target.stop_reason(), SolveStatus::converged);
  ConvergenceTracker budget(options, 10);
  budget.record(5.0, 90);
  EXPECT_EQ(budget.stop_reason(), std::nullopt);  // one more generation fits exactly
  budget.record(5.0, 100);
  EXPECT_EQ(budget.stop_reason(), SolveStatus::evaluation_limit);
}

TEST(StoppingRule, StopsBeforeAGenerationThatWouldOverrunTheBudget) {
  StoppingOptions options;
  options.max_evaluations = 100;
  ConvergenceTracker budget(options, 30);
  budget.record(5.0, 60);
  EXPECT_EQ(budget.stop_reason(), std::nullopt);
  budget.record(4.0, 90);  // a further 30 would make 120
  EXPECT_EQ(budget.stop_reason(), SolveStatus::evaluation_limit);
}

TEST(StoppingRule, IterationsToBestIgnoresEqualValues) {
  ConvergenceTracker tracker(StoppingOptions{}, 10);
  tracker.record(3.0, 1);
  tracker.record(2.0, 2);
  tracker.record(2.0, 3);
  tracker.record(2.0, 4);
  EXPECT_EQ(tracker.iterations_to_best(), 1);
}

}  // namespace
}  // namespace skein::solvers
