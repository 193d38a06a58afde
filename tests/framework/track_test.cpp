#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "skein/framework/error.hpp"
#include "skein/framework/loop/run_record.hpp"
#include "skein/framework/loop/track.hpp"

namespace skein {
namespace {

TEST(Track, TakesItsSizeFromTheFirstVectorAndKeepsEveryTick) {
  Track track;
  EXPECT_TRUE(track.empty());
  EXPECT_EQ(track.dim(), 0);
  // Past several reallocations of the block: earlier ticks must survive each move.
  constexpr int ticks = 1000;
  for (int t = 0; t < ticks; ++t) track.push_back(Eigen::Vector3d(t, -t, 0.5 * t));
  EXPECT_EQ(track.dim(), 3);
  ASSERT_EQ(track.size(), ticks);
  EXPECT_FALSE(track.empty());
  for (int t = 0; t < ticks; ++t) {
    EXPECT_EQ(track[t], Eigen::Vector3d(t, -t, 0.5 * t)) << t;
  }
  EXPECT_EQ(track.front(), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(track.back(), Eigen::Vector3d(999, -999, 499.5));
  // The matrix is the same block: tick t is column t.
  EXPECT_EQ(track.matrix().rows(), 3);
  EXPECT_EQ(track.matrix().cols(), ticks);
  EXPECT_EQ(track.matrix()(1, 7), -7.0);
}

TEST(Track, ViewsReadAndWriteTheStoredColumn) {
  Track track{Eigen::Vector2d(1, 2), Eigen::Vector2d(3, 4)};
  const Track& readonly = track;
  const Track::View view = readonly[1];
  EXPECT_EQ(view.size(), 2);
  EXPECT_DOUBLE_EQ((view - track[0]).norm(), std::sqrt(8.0));
  EXPECT_EQ(view.head<1>()[0], 3.0);
  const Eigen::VectorXd copy = track[1];  // converts where a VectorXd is wanted
  EXPECT_EQ(copy, Eigen::Vector2d(3, 4));
  track[1][0] = 30.0;
  EXPECT_EQ(view[0], 30.0);  // a view, not a copy
  EXPECT_EQ(copy[0], 3.0);
}

TEST(Track, RefusesAVectorOfAnotherSize) {
  Track track(2);
  track.push_back(Eigen::Vector2d(1, 2));
  EXPECT_THROW(track.push_back(Eigen::Vector3d(1, 2, 3)), Error);
  PositionTrack positions;
  EXPECT_EQ(positions.dim(), 3);
  EXPECT_THROW(positions.push_back(Eigen::Vector2d(1, 2)), Error);
  EXPECT_THROW(static_cast<void>(track[1]), Error);  // one tick only
  EXPECT_THROW(static_cast<void>(track[-1]), Error);
}

TEST(Track, CountsTicksOfVectorsWithNoEntries) {
  Track controls;  // an agent whose dynamics take no control
  for (int t = 0; t < 5; ++t) controls.push_back(Eigen::VectorXd());
  EXPECT_EQ(controls.size(), 5);
  EXPECT_EQ(controls.dim(), 0);
  EXPECT_EQ(controls[4].size(), 0);
  EXPECT_EQ(controls.heap_bytes(), 0u);
}

TEST(Track, AReservedTrackHoldsExactlyItsDoubles) {
  constexpr int ticks = 601;
  Track sized;
  sized.reserve(ticks);  // before its size is known, as the loop does
  PositionTrack positions;
  positions.reserve(ticks);
  for (int t = 0; t < ticks; ++t) {
    sized.push_back(Eigen::VectorXd::Constant(6, t));
    positions.push_back(Eigen::Vector3d::Constant(t));
  }
  EXPECT_EQ(sized.heap_bytes(), ticks * 6 * sizeof(double));
  EXPECT_EQ(positions.heap_bytes(), ticks * 3 * sizeof(double));
  // Unreserved growth by doubling stays within twice the doubles.
  Track grown;
  for (int t = 0; t < ticks; ++t) grown.push_back(Eigen::VectorXd::Constant(6, t));
  EXPECT_LE(grown.heap_bytes(), 2 * ticks * 6 * sizeof(double));
  EXPECT_EQ(grown, sized);
  grown[3][0] = -1.0;
  EXPECT_NE(grown, sized);
}

TEST(RecordedSolve, DropsTheLogAndPopulationAndKeepsTheStatistics) {
  SolveResult solve;
  solve.status = SolveStatus::stalled;
  solve.best = Eigen::Vector3d(1, 2, 3);
  solve.cost = 4.5;
  solve.iterations = 300;
  solve.iterations_to_best = 120;
  solve.evaluations = 9000;
  solve.wall_time_s = 0.002;
  solve.constraint_violation = 0.0;
  solve.message = "stalled for 20 generations";
  solve.best_cost_log.assign(301, 4.5);
  solve.final_population = Eigen::MatrixXd::Ones(15, 30);
  const auto kept = recorded_solve(solve);
  ASSERT_TRUE(kept.has_value());
  EXPECT_TRUE(kept->best_cost_log.empty());
  EXPECT_EQ(kept->best_cost_log.capacity(), 0u);
  EXPECT_EQ(kept->final_population.size(), 0);
  EXPECT_EQ(kept->status, solve.status);
  EXPECT_EQ(kept->best, solve.best);
  EXPECT_EQ(kept->cost, solve.cost);
  EXPECT_EQ(kept->iterations, solve.iterations);
  EXPECT_EQ(kept->iterations_to_best, solve.iterations_to_best);
  EXPECT_EQ(kept->evaluations, solve.evaluations);
  EXPECT_EQ(kept->wall_time_s, solve.wall_time_s);
  EXPECT_EQ(kept->message, solve.message);
  EXPECT_TRUE(kept->usable());
  EXPECT_FALSE(recorded_solve(std::nullopt).has_value());
}

using ::testing::HasSubstr;

TEST(SolveFailures, AShareAboveHalfIsTooMany) {
  SolveFailures failures;
  EXPECT_FALSE(failures.too_many());  // no solves at all: guidance-only runs
  failures.solves = 10;
  failures.failed = 5;
  EXPECT_FALSE(failures.too_many());
  failures.failed = 6;
  EXPECT_TRUE(failures.too_many());
  EXPECT_THAT(failures.describe(), HasSubstr("6 of 10 solves failed"));
}

}  // namespace
}  // namespace skein
