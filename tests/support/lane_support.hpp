#pragma once
// Helpers for the lane tests: every dispatch target in turn, and the check that a
// problem's batch in SIMD lanes gives its scalar evaluate()'s bits for every candidate.
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <hwy/targets.h>
#include <Eigen/Core>

#include "skein/framework/mpc/mpc_problem.hpp"
#include "skein/framework/random.hpp"

namespace skein::testing {

// Runs body(target name) once on each Highway target this build compiled and this
// machine supports (AVX-512, AVX2, the portable baseline), then restores the normal
// choice.
template <class Body>
void on_every_target(Body body) {
  for (const int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    SCOPED_TRACE(hwy::TargetName(target));
    body(std::string(hwy::TargetName(target)));
  }
  hwy::SetSupportedTargetsForTest(0);
}

// `count` candidates over the control box widened by a third each way, so that a
// model's clamps bite.
inline Eigen::MatrixXd widened_candidates(const LocalProblem& problem, int count,
                                          std::uint64_t seed) {
  Random random(seed);
  const Eigen::VectorXd& lower = problem.lower_bounds();
  const Eigen::VectorXd& upper = problem.upper_bounds();
  Eigen::MatrixXd out(problem.dimension(), count);
  for (int k = 0; k < count; ++k) {
    for (int i = 0; i < problem.dimension(); ++i) {
      const double width = upper[i] - lower[i];
      out(i, k) = lower[i] - width / 3.0 + (5.0 / 3.0) * width * random.uniform();
    }
  }
  return out;
}

// On every target: evaluate_batch of 37 candidates (no multiple of any lane count, so
// the last block is short) gives each candidate's evaluate() and evaluate_constraints()
// bit for bit.
inline void expect_lanes_give_scalar_bits(const MpcProblem& problem, std::uint64_t seed) {
  const Eigen::MatrixXd decisions = widened_candidates(problem, 37, seed);
  const int m = problem.constraint_count();
  Eigen::VectorXd scalar(decisions.cols());
  Eigen::MatrixXd scalar_values(m, decisions.cols());
  for (Eigen::Index k = 0; k < decisions.cols(); ++k) {
    scalar[k] = problem.evaluate(decisions.col(k));
    if (m > 0) problem.evaluate_constraints(decisions.col(k), scalar_values.col(k));
  }
  int targets = 0;
  on_every_target([&](const std::string&) {
    ++targets;
    Eigen::VectorXd costs(decisions.cols());
    Eigen::MatrixXd values(m, decisions.cols());
    problem.evaluate_batch(decisions, costs, values);
    for (Eigen::Index k = 0; k < decisions.cols(); ++k) {
      EXPECT_EQ(costs[k], scalar[k]) << "candidate " << k;
      for (int c = 0; c < m; ++c) {
        EXPECT_EQ(values(c, k), scalar_values(c, k)) << "candidate " << k << ", constraint " << c;
      }
    }
  });
  EXPECT_GE(targets, 1);
}

}  // namespace skein::testing
