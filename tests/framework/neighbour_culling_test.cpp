// Neighbour culling (neighbour_interest.hpp, dmpc_loop.hpp): what a term declares it can
// feel, the travel bounds it rests on, and that runs are the same to the bit with
// culling on and off.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "skein/framework/random.hpp"
#include "skein/framework/mpc/terms/separation_term.hpp"
#include "test_model.hpp"
#include "travel_bound_check.hpp"

namespace skein {
namespace {

TEST(NeighbourInterest, MergeTakesTheLargerReachOnTheAxesBothMeasure) {
  NeighbourInterest interest = NeighbourInterest::nobody();
  interest.merge(NeighbourInterest::within(10.0, {true, true, false}));
  EXPECT_DOUBLE_EQ(interest.reach_m, 10.0);
  EXPECT_FALSE(interest.axes[2]);  // a planar reach stays planar
  interest.merge(NeighbourInterest::within(4.0));
  EXPECT_DOUBLE_EQ(interest.reach_m, 10.0);
  EXPECT_TRUE(interest.axes[0] && interest.axes[1]);
  EXPECT_FALSE(interest.axes[2]);  // fewer axes: never a longer distance
  interest.merge(NeighbourInterest::only({3, 0}));
  EXPECT_TRUE(interest.reads_always(0) && interest.reads_always(3));
  EXPECT_FALSE(interest.reads_always(1));
  EXPECT_DOUBLE_EQ(interest.reach_m, 10.0);
  interest.merge(NeighbourInterest::everyone());
  EXPECT_TRUE(interest.everyone_matters());
}

TEST(NeighbourInterest, TermsDeclareWhatTheyRead) {
  EXPECT_TRUE(NeighbourInterest{}.everyone_matters());  // a term that says nothing
  const SeparationTerm planar("x.separation", {0, 1}, {.activation_distance_m = 3.0});
  EXPECT_DOUBLE_EQ(planar.neighbour_interest().reach_m, 3.0);
  EXPECT_FALSE(planar.neighbour_interest().axes[2]);
}

TEST(PlanarDoubleIntegrator, CapsTheSpeedAndKeepsTheDirection) {
  const testing::PlanarDoubleIntegrator dynamics(3.0, 2.0);
  Eigen::VectorXd next(4);
  dynamics.step(Eigen::Vector4d(0, 0, 1.5, 1.5), Eigen::Vector2d(3.0, 3.0), 1.0, next);
  EXPECT_NEAR(next.tail<2>().norm(), 2.0, 1e-12);
  EXPECT_NEAR(next[2], next[3], 1e-12);
}

TEST(TravelBound, HoldsForThePlanarDoubleIntegratorWhateverTheControls) {
  const testing::PlanarDoubleIntegrator cart(2.0, 4.0);
  testing::expect_travel_within_bound(cart, [](Random& random) {
    Eigen::VectorXd s(4);
    s << random.uniform(-100, 100), random.uniform(-100, 100), random.uniform(-6, 6),
        random.uniform(-6, 6);
    return s;
  });
}

TEST(ReachBound, HoldsForThePlanarDoubleIntegratorWhateverTheControls) {
  const testing::PlanarDoubleIntegrator cart(2.0, 4.0);
  testing::expect_divergence_within_reach_bound(cart, [](Random& random) {
    Eigen::VectorXd s(4);
    s << random.uniform(-100, 100), random.uniform(-100, 100), random.uniform(-2.8, 2.8),
        random.uniform(-2.8, 2.8);
    return s;
  });
}

}  // namespace
}  // namespace skein
