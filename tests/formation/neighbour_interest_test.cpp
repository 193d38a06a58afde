// What the formation's terms declare they can feel (neighbour_interest.hpp), and the
// fixed wing's travel bound that neighbour culling rests on.
#include <gtest/gtest.h>

#include "skein/formation/fixed_wing.hpp"
#include "skein/formation/formation_costs.hpp"
#include "skein/framework/random.hpp"
#include "travel_bound_check.hpp"

namespace skein::formation {
namespace {

TEST(NeighbourInterest, FormationTermsDeclareWhatTheyRead) {
  const CollisionTerm collision(5.0);
  EXPECT_DOUBLE_EQ(collision.neighbour_interest().reach_m, 10.0);  // 2D
  const TerminalSlotTerm slot(0, Eigen::Vector3d(-50, 50, 0));
  EXPECT_DOUBLE_EQ(slot.neighbour_interest().reach_m, 0.0);
  EXPECT_TRUE(slot.neighbour_interest().reads_always(0));
}

TEST(TravelBound, HoldsForTheFixedWingWhateverTheControls) {
  const FixedWing wing(VehicleLimits{});
  testing::expect_travel_within_bound(wing, [](Random& random) {
    Eigen::VectorXd s(6);
    // Speeds up to twice V_max: a start may exceed the limit the first step clamps.
    s << random.uniform(-1e4, 1e4), random.uniform(-1e4, 1e4), random.uniform(0, 500),
        random.uniform(0, 160), random.uniform(-3.2, 3.2), random.uniform(-0.8, 0.8);
    return s;
  });
}

TEST(ReachBound, HoldsForTheFixedWingWhateverTheControls) {
  const FixedWing wing(VehicleLimits{});
  testing::expect_divergence_within_reach_bound(wing, [](Random& random) {
    Eigen::VectorXd s(6);
    s << random.uniform(-1e4, 1e4), random.uniform(-1e4, 1e4), random.uniform(0, 500),
        random.uniform(0, 80), random.uniform(-3.2, 3.2), random.uniform(-0.8, 0.8);
    return s;
  });
}

}  // namespace
}  // namespace skein::formation
