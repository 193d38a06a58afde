#pragma once
// Whether a model's travel bound (Dynamics::travel_bound_m), which neighbour culling
// and the safety scheme rest on, holds for every control in the box, the extremes
// included, from any speed: random states and controls, many seeds, every prefix of
// the horizon.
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

}  // namespace skein::testing
