#pragma once
// Whether a model's travel bound (Dynamics::travel_bound_m), which neighbour culling
// and the safety scheme rest on, holds for every control in the box, the extremes
// included, from any speed: random states and controls, many seeds, every prefix of
// the horizon.
#include <algorithm>
#include <cstdint>

#include <Eigen/Core>

#include <gtest/gtest.h>

#include "skein/framework/mpc/dynamics.hpp"
#include "skein/framework/random.hpp"

namespace skein::testing {

template <class MakeState>
void expect_travel_within_bound(const Dynamics& dynamics, MakeState make_state) {
  const Eigen::VectorXd lower = dynamics.control_lower();
  const Eigen::VectorXd upper = dynamics.control_upper();
  Eigen::VectorXd next(dynamics.state_dim());
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    Random random(seed);
    const Eigen::VectorXd start = make_state(random);
    Eigen::VectorXd state = start;
    const double dt_s = random.uniform() < 0.5 ? 0.5 : 0.1;
    for (int q = 1; q <= 8; ++q) {
      Eigen::VectorXd control(lower.size());
      for (Eigen::Index c = 0; c < control.size(); ++c) {
        const double pick = random.uniform();
        control[c] = pick < 0.3 ? lower[c] : pick < 0.6 ? upper[c] : random.uniform(lower[c], upper[c]);
      }
      dynamics.step(state, control, dt_s, next);
      state = next;
      const double moved_m = (dynamics.position_m(state) - dynamics.position_m(start)).norm();
      const auto bound_m = dynamics.travel_bound_m(start, q, dt_s);
      ASSERT_TRUE(bound_m.has_value());
      ASSERT_LE(moved_m, *bound_m + 1e-9) << "seed " << seed << ", step " << q;
    }
  }
}

// Whether a model's reach bound (Dynamics::reach_bound), on which the safety scheme's
// tubes rest, holds: two trajectories from one random state under random controls (the
// box's corners among them) part by at most its divergence, at every tick of 5 s.
template <class MakeState>
void expect_divergence_within_reach_bound(const Dynamics& dynamics, MakeState make_state) {
  const auto reach = dynamics.reach_bound();
  ASSERT_TRUE(reach.has_value());
  const Eigen::VectorXd lower = dynamics.control_lower();
  const Eigen::VectorXd upper = dynamics.control_upper();
  const auto draw_control = [&](Random& random) {
    Eigen::VectorXd control(lower.size());
    for (Eigen::Index c = 0; c < control.size(); ++c) {
      const double pick = random.uniform();
      control[c] = pick < 0.3   ? lower[c]
                   : pick < 0.6 ? upper[c]
                                : random.uniform(lower[c], upper[c]);
    }
    return control;
  };
  Eigen::VectorXd next(dynamics.state_dim());
  double closest_to_bound = 1.0;  // the largest share of the bound that two paths reached
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    Random random(seed);
    Eigen::VectorXd a = make_state(random);
    Eigen::VectorXd b = a;
    const double dt_s = 0.1;
    Eigen::VectorXd control_a = draw_control(random);
    Eigen::VectorXd control_b = draw_control(random);
    for (int q = 1; q <= 50; ++q) {
      // Controls held for five ticks, as a plan's step holds them.
      if (q % 5 == 0) control_a = draw_control(random), control_b = draw_control(random);
      dynamics.step(a, control_a, dt_s, next);
      a = next;
      dynamics.step(b, control_b, dt_s, next);
      b = next;
      const double apart_m = (dynamics.position_m(a) - dynamics.position_m(b)).norm();
      const double bound_m = reach->divergence_m(q * dt_s);
      ASSERT_LE(apart_m, bound_m + 1e-9) << "seed " << seed << ", tick " << q;
      if (bound_m > 0.0) closest_to_bound = std::min(closest_to_bound, 1.0 - apart_m / bound_m);
    }
  }
  // Not vacuous: some pair of paths comes within half of the bound.
  EXPECT_LT(closest_to_bound, 0.5);
}

}  // namespace skein::testing
