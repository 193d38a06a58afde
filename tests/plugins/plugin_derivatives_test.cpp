// Exact derivatives: every cost term of every built-in plugin, as the plugin builds it
// from a real scenario, has a gradient that matches central differences of its plain
// values and a Hessian that matches central differences of that gradient. Terms are
// checked one at a time (all others switched off) at several random plans.
#include <set>
#include <utility>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "skein/framework/optimization/dual.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/mpc/mpc_problem.hpp"
#include "skein/framework/random.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "test_support.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;

// Largest entry-wise difference, relative to the larger magnitude (floor 1).
double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double scale = std::max({1.0, a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff()});
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

struct Check {
  std::string scenario;
  int agent;
  std::string term;
};

// A plan inside the middle of the box, away from the models' limits.
Eigen::VectorXd plan_near_the_middle(const LocalProblem& problem, Random& random) {
  Eigen::VectorXd z(problem.dimension());
  for (int i = 0; i < problem.dimension(); ++i) {
    const double mid = 0.5 * (problem.lower_bounds()[i] + problem.upper_bounds()[i]);
    const double half = 0.5 * (problem.upper_bounds()[i] - problem.lower_bounds()[i]);
    z[i] = mid + 0.3 * half * (2.0 * random.uniform() - 1.0);
  }
  return z;
}

void check_term(const MpcProblem& problem, const std::string& what, std::uint64_t seed) {
  ASSERT_TRUE(problem.has_gradient()) << what;
  ASSERT_TRUE(problem.has_hessian()) << what;
  const int n = problem.dimension();
  Random random(seed);
  const Eigen::VectorXd z = plan_near_the_middle(problem, random);
  Eigen::VectorXd gradient(n);
  const double value = problem.evaluate_with_gradient(z, gradient);
  EXPECT_NEAR(value, problem.evaluate(z), 1e-12 * std::max(1.0, std::abs(value))) << what;

  Eigen::VectorXd fd_gradient(n);
  Eigen::MatrixXd fd_hessian(n, n);
  for (int i = 0; i < n; ++i) {
    const double h = 1e-6 * std::max(1.0, problem.upper_bounds()[i] - problem.lower_bounds()[i]);
    Eigen::VectorXd up = z, down = z;
    up[i] += h;
    down[i] -= h;
    fd_gradient[i] = (problem.evaluate(up) - problem.evaluate(down)) / (2.0 * h);
    Eigen::VectorXd g_up(n), g_down(n);
    const double hh = 1e3 * h;
    up = z;
    down = z;
    up[i] += hh;
    down[i] -= hh;
    problem.evaluate_with_gradient(up, g_up);
    problem.evaluate_with_gradient(down, g_down);
    fd_hessian.col(i) = (g_up - g_down) / (2.0 * hh);
  }
  EXPECT_LT(relative_error(gradient, fd_gradient), 1e-6)
      << what << "\nAD " << gradient.transpose() << "\nFD " << fd_gradient.transpose();

  Eigen::VectorXd hessian_gradient(n);
  Eigen::MatrixXd hessian(n, n);
  const double hessian_value = problem.evaluate_with_hessian(z, hessian_gradient, hessian);
  EXPECT_NEAR(hessian_value, value, 1e-12 * std::max(1.0, std::abs(value))) << what;
  EXPECT_LT(relative_error(hessian_gradient, gradient), 1e-12) << what;
  EXPECT_LT(relative_error(hessian, hessian.transpose()), 1e-14) << what;
  EXPECT_LT(relative_error(hessian, fd_hessian), 1e-4) << what << "\nAD\n"
                                                       << hessian << "\nFD\n"
                                                       << fd_hessian;
}

TEST(Derivatives, EveryPluginTermMatchesFiniteDifferences) {
  int checked = 0;
  std::set<std::string> terms_seen;
  // paper-sim2 twice: as the paper computes it, and with the leader holding its altitude.
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases{
      {"scenarios/paper-sim2.yaml", {}},
      {"scenarios/paper-sim2.yaml", {"problem.leader_holds_altitude=true"}},
      {"scenarios/rendezvous-4.yaml", {}}};
  for (const auto& [file, sets] : cases) {
    Horizon horizon;
    auto agents = testing::agents_of(file, &horizon, sets);
    for (int self = 0; self < static_cast<int>(agents.size()); ++self) {
      const auto neighbours = testing::neighbours_of(agents, self, horizon);
      // The agent's own previous broadcast, offset a little, for consistency terms.
      const Prediction own = rollout(
          *agents[self].dynamics, agents[self].initial_state,
          ControlSequence(agents[self].dynamics->control_dim(), horizon.steps), horizon.dt_s, 0.0);
      Eigen::MatrixXd own_previous = own.states;
      own_previous.topRows(2).array() += 0.7;
      for (const auto& name : agents[self].cost->names()) {
        auto single = std::make_shared<Cost>(*agents[self].cost);
        for (const auto& other : single->names()) single->set_enabled(other, other == name);
        single->set_weight(name, 1.0);
        const MpcProblem problem(self, 0.0, agents[self].dynamics, horizon,
                                 agents[self].initial_state, single, neighbours, own_previous);
        for (std::uint64_t seed = 1; seed <= 3; ++seed) {
          check_term(problem, file + " agent " + std::to_string(self) + " " + name, seed);
        }
        terms_seen.insert(name);
        ++checked;
      }
    }
  }
  // Every term each plugin documents was among those checked.
  for (const auto& plugin : plugins::builtin_plugins().list()) {
    for (const auto& info : plugin->cost_terms()) {
      EXPECT_TRUE(terms_seen.count(info.name)) << info.name << " was not checked";
    }
  }
  EXPECT_GT(checked, 20);
}

TEST(Derivatives, TheCollisionTermsAreDifferentiatedWhereTheyAreActive) {
  // The check above is only worth something if the proximity terms are non-zero there.
  Horizon horizon;
  auto agents = testing::agents_of("scenarios/rendezvous-4.yaml", &horizon);
  auto single = std::make_shared<Cost>(*agents[0].cost);
  for (const auto& other : single->names()) {
    single->set_enabled(other, other == "rendezvous.collision");
  }
  // A neighbour sitting on agent 0's path.
  NeighbourPrediction n;
  n.agent_id = 1;
  n.states = Eigen::MatrixXd::Zero(4, horizon.steps + 1);
  n.positions_m = Eigen::MatrixXd::Zero(3, horizon.steps + 1);
  for (int q = 0; q <= horizon.steps; ++q) {
    n.positions_m.col(q).head<2>() = agents[0].initial_state.head<2>() + Eigen::Vector2d(0.3, 0.2);
    n.states.col(q).head<2>() = n.positions_m.col(q).head<2>();
  }
  const MpcProblem problem(0, 0.0, agents[0].dynamics, horizon, agents[0].initial_state, single,
                           {n});
  Eigen::VectorXd z = Eigen::VectorXd::Constant(problem.dimension(), 0.1);
  Eigen::VectorXd gradient(problem.dimension());
  EXPECT_GT(problem.evaluate_with_gradient(z, gradient), 0.0);
  EXPECT_GT(gradient.norm(), 0.0);
  check_term(problem, "rendezvous.collision near a neighbour", 4);
}

// The constraint Jacobian (separation and floor) matches central differences of the
// constraint values, and the multiplier-weighted constraint Hessian central differences
// of lambda^T J.
TEST(Derivatives, TheSeparationConstraintsMatchFiniteDifferences) {
  Horizon horizon;
  auto agents =
      testing::agents_of("scenarios/paper-sim2.yaml", &horizon, {"problem.collision=constraint"});
  for (int self = 0; self < static_cast<int>(agents.size()); ++self) {
    ASSERT_EQ(agents[self].constraints.size(), 2u);  // separation, then the floor
    auto neighbours = testing::neighbours_of(agents, self, horizon);
    // Bring one neighbour's prediction close, where the constraint matters.
    neighbours[0].positions_m.colwise() += agents[self].initial_state.head<3>() -
                                           neighbours[0].positions_m.col(0) +
                                           Eigen::Vector3d(8.0, 3.0, 1.0);
    const MpcProblem problem(self, 0.0, agents[self].dynamics, horizon, agents[self].initial_state,
                             agents[self].cost, neighbours, std::nullopt, agents[self].constraints);
    const int n = problem.dimension();
    const int m = problem.constraint_count();
    ASSERT_EQ(m, horizon.steps * 4 + horizon.steps);
    ASSERT_TRUE(problem.has_hessian());
    Random random(static_cast<std::uint64_t>(self) + 11);
    const Eigen::VectorXd z = plan_near_the_middle(problem, random);
    Eigen::VectorXd lambda(m);
    for (int c = 0; c < m; ++c) lambda[c] = random.uniform();

    Eigen::VectorXd values(m), jacobian_values(m);
    Eigen::MatrixXd jacobian(m, n);
    problem.evaluate_constraints(z, values);
    problem.evaluate_constraint_jacobian(z, jacobian_values, jacobian);
    EXPECT_LT(relative_error(values, jacobian_values), 1e-12);
    Eigen::MatrixXd hessian(n, n);
    problem.evaluate_constraint_hessian(z, lambda, hessian);

    Eigen::MatrixXd fd_jacobian(m, n), fd_hessian(n, n);
    for (int i = 0; i < n; ++i) {
      const double h = 1e-6 * (problem.upper_bounds()[i] - problem.lower_bounds()[i]);
      Eigen::VectorXd up = z, down = z, v_up(m), v_down(m);
      up[i] += h;
      down[i] -= h;
      problem.evaluate_constraints(up, v_up);
      problem.evaluate_constraints(down, v_down);
      fd_jacobian.col(i) = (v_up - v_down) / (2.0 * h);
      Eigen::MatrixXd j_up(m, n), j_down(m, n);
      up = z;
      down = z;
      up[i] += 1e3 * h;
      down[i] -= 1e3 * h;
      problem.evaluate_constraint_jacobian(up, v_up, j_up);
      problem.evaluate_constraint_jacobian(down, v_down, j_down);
      fd_hessian.col(i) = (j_up - j_down).transpose() * lambda / (2e3 * h);
    }
    const std::string what = "agent " + std::to_string(self);
    EXPECT_LT(relative_error(jacobian, fd_jacobian), 1e-6) << what;
    EXPECT_LT(relative_error(hessian, hessian.transpose()), 1e-14) << what;
    EXPECT_LT(relative_error(hessian, fd_hessian), 1e-4) << what;
    // The near neighbour intrudes at some step of this plan or is near it.
    EXPECT_GT(values.head(horizon.steps).maxCoeff(), -40.0) << what;
    EXPECT_THAT(problem.constraint_label(horizon.steps + 1),
                HasSubstr("separation from agent " + std::to_string(neighbours[1].agent_id) +
                          " at k+2 of agent " + std::to_string(self)));
    EXPECT_THAT(problem.constraint_label(horizon.steps * 4 + 2),
                HasSubstr("floor at k+3 of agent " + std::to_string(self)));
  }
}

}  // namespace
}  // namespace skein
