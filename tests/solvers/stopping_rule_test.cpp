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

// With constraints the tracker follows the best under the feasibility rule: a drop in
// the violation of an infeasible best is progress, the first feasible point too, and
// a target is met only by a feasible best.
TEST(StoppingRule, AnInfeasibleBestThatLosesViolationIsProgress) {
  StoppingOptions options;
  options.stall_generations = 2;
  options.stall_tolerance = 1e-3;
  options.target_cost = 1.0;
  const double tolerance = 1e-6;
  ConvergenceTracker tracker(options, 10, tolerance);
  tracker.record(Fitness{0.5, 4.0}, 1);  // below the target, but infeasible
  EXPECT_EQ(tracker.stop_reason(), std::nullopt);
  tracker.record(Fitness{0.5, 2.0}, 2);
  tracker.record(Fitness{0.5, 1.0}, 3);  // the cost never moved; the violation halved twice
  EXPECT_EQ(tracker.stop_reason(), std::nullopt);
  EXPECT_EQ(tracker.iterations_to_best(), 2);
  tracker.record(Fitness{0.999, 1.0}, 4);   // a cost change alone is no progress here
  tracker.record(Fitness{0.3, 0.9995}, 5);  // 0.05 % of 1 over the window: stalled
  EXPECT_EQ(tracker.stop_reason(), SolveStatus::stalled);
  EXPECT_EQ(tracker.iterations_to_best(), 4);
  // The first feasible point is progress even at a higher cost, and meets the target.
  tracker.record(Fitness{0.8, 0.0}, 6);
  EXPECT_EQ(tracker.iterations_to_best(), 5);
  EXPECT_EQ(tracker.stop_reason(), SolveStatus::converged);
  const SolveResult result =
      tracker.result(SolveStatus::converged, Eigen::VectorXd::Zero(1), 0.8, Eigen::MatrixXd());
  EXPECT_EQ(result.best_cost_log, (std::vector<double>{0.5, 0.5, 0.5, 0.999, 0.3, 0.8}));
  EXPECT_TRUE(result.message.empty()) << result.message;
}

TEST(StoppingRule, AnInfeasibleBestSaysSoInTheResult) {
  ConvergenceTracker tracker(StoppingOptions{}, 10, 1e-6);
  tracker.record(Fitness{2.0, 0.25}, 10);
  const SolveResult result = tracker.result(SolveStatus::iteration_limit, Eigen::VectorXd::Zero(1),
                                            2.0, Eigen::MatrixXd());
  EXPECT_EQ(result.message, "no feasible point among 10 evaluations; least total violation 0.25");
}

// An inherited best is not convergence: while the search's own best is still far
// behind it, flat generations do not count; the window opens when the search reaches it.
TEST(StoppingRule, AnInheritedBestOpensTheStallWindowOnlyOnceTheSearchReachesIt) {
  StoppingOptions options;
  options.stall_generations = 2;
  options.stall_tolerance = 1e-3;
  ConvergenceTracker tracker(options, 10);
  tracker.record(Fitness{1.0, 0.0}, 10, Fitness{50.0, 0.0});  // inherited 1, the rest 50
  tracker.record(Fitness{1.0, 0.0}, 20, Fitness{20.0, 0.0});
  tracker.record(Fitness{1.0, 0.0}, 30, Fitness{5.0, 0.0});
  tracker.record(Fitness{1.0, 0.0}, 40, Fitness{2.0, 0.0});
  EXPECT_EQ(tracker.stop_reason(), std::nullopt);  // four flat generations, no stall
  tracker.record(Fitness{1.0, 0.0}, 50, Fitness{1.0005, 0.0});  // within 0.1 %: reached
  EXPECT_EQ(tracker.stop_reason(), std::nullopt);  // the window opens here, at 4
  tracker.record(Fitness{1.0, 0.0}, 60, Fitness{1.0, 0.0});
  EXPECT_EQ(tracker.stop_reason(), std::nullopt);
  tracker.record(Fitness{1.0, 0.0}, 70, std::nullopt);  // the inherited point replaced
  EXPECT_EQ(tracker.stop_reason(), SolveStatus::stalled);  // two flat generations from 4
  EXPECT_EQ(tracker.iterations_to_best(), 0);
}

TEST(StoppingRule, BeatingTheInheritedBestOpensTheWindowAsWell) {
  StoppingOptions options;
  options.stall_generations = 2;
  options.stall_tolerance = 1e-3;
  ConvergenceTracker tracker(options, 10);
  tracker.record(Fitness{1.0, 0.0}, 10, Fitness{50.0, 0.0});
  tracker.record(Fitness{1.0, 0.0}, 20, Fitness{30.0, 0.0});
  tracker.record(Fitness{0.5, 0.0}, 30, std::nullopt);  // the search found better
  tracker.record(Fitness{0.5, 0.0}, 40, std::nullopt);
  EXPECT_EQ(tracker.stop_reason(), std::nullopt);
  tracker.record(Fitness{0.5, 0.0}, 50, std::nullopt);
  EXPECT_EQ(tracker.stop_reason(), SolveStatus::stalled);
  EXPECT_EQ(tracker.iterations_to_best(), 2);
}

// Without a report the rule is the plain window, as every fresh start has it.
TEST(StoppingRule, WithoutAnInheritedBestTheWindowCountsFromTheStart) {
  StoppingOptions options;
  options.stall_generations = 2;
  ConvergenceTracker tracker(options, 10);
  tracker.record(1.0, 10);
  tracker.record(1.0, 20);
  EXPECT_EQ(tracker.stop_reason(), std::nullopt);
  tracker.record(1.0, 30);
  EXPECT_EQ(tracker.stop_reason(), SolveStatus::stalled);
}

}  // namespace
}  // namespace skein::solvers
