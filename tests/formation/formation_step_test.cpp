// One wing's local problem at the first step of paper-sim2 (the wing and the leader's
// prediction): the gradient backends, started from the middle of the box, against a
// long DE run.
#include <gtest/gtest.h>

#include "skein/framework/mpc/mpc_problem.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "test_support.hpp"

namespace skein::formation {
namespace {

MpcProblem wing_problem() {
  Horizon horizon;
  auto agents = testing::agents_of("scenarios/paper-sim2.yaml", &horizon);
  auto neighbours = testing::neighbours_of(agents, 1, horizon);
  neighbours.resize(1);  // the leader only: a two-vehicle problem
  return MpcProblem(1, 0.0, agents[1].dynamics, horizon, agents[1].initial_state, agents[1].cost,
                    neighbours);
}

// Measured: DE (60 x 4000) and every backend below but SLSQP agree on 1.96411e6 to
// within 1e-9; SLSQP stops after three evaluations at 1.98122e6 (0.87 % above) whatever
// its tolerances: from zero controls the wing's speed sits on its limit, where the
// clamp leaves the cost flat in acceleration on one side. In a run it starts from the
// shifted previous plan instead and forms the formation (formation_test.cpp).
TEST(FormationStep, GradientBackendsFindTheOptimumOfALongDeRun) {
  const MpcProblem problem = wing_problem();
  ASSERT_TRUE(problem.has_hessian());
  const auto reference =
      solvers::builtin_solvers()
          .make("de",
                {{"population", "60"}, {"max_generations", "4000"}, {"stall_generations", "0"}})
          ->solve(problem, {}, 1);
  double best = reference.cost;
  for (const std::string solver :
       {"nlopt:lbfgs", "nlopt:mma", "nlopt:ccsaq", "nlopt:tnewton", "nlopt:var2", "ipopt"}) {
    const auto result = solvers::builtin_solvers().make(solver)->solve(problem);
    ASSERT_TRUE(result.usable()) << solver << ": " << result.message;
    EXPECT_EQ(result.status, SolveStatus::converged) << solver;
    EXPECT_LE(result.cost, reference.cost * (1.0 + 1e-9)) << solver;
    best = std::min(best, result.cost);
  }
  // The DE reference is the optimum, not merely a point the others beat.
  EXPECT_LE(reference.cost, best * (1.0 + 1e-9));
  const auto slsqp = solvers::builtin_solvers().make("nlopt:slsqp")->solve(problem);
  EXPECT_LT(slsqp.cost, reference.cost * 1.01);
}

}  // namespace
}  // namespace skein::formation
