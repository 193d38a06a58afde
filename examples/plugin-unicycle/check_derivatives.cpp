// Checks the plugin's exact derivatives against central differences: one robot's MPC
// problem (unicycle dynamics, its whole cost, a neighbour close enough for the
// separation term to act) at plans that turn and at one that drives straight (the
// dynamics' Taylor branch). Prints the worst relative errors; exits 1 above 1e-5. Then
// checks the lane versions (unicycle_lanes.cpp): a batch of plans evaluated in SIMD
// lanes on every dispatch target the machine has must give each plan's scalar cost bit
// for bit; exits 1 if one does not.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include <hwy/targets.h>
#include <skein/framework/mpc/mpc_problem.hpp>

#include "formation_cost.hpp"
#include "unicycle.hpp"

int main() {
  const auto dynamics = std::make_shared<unicycle::Unicycle>(2.0, 1.5);
  unicycle::FormationConfig config;  // the defaults: the centre drives east at 0.5 m/s
  unicycle::Robot robot;
  robot.offset_m = Eigen::Vector2d(3.0, 0.0);
  config.robots.push_back(robot);
  const auto cost = unicycle::robot_cost(config, robot);

  const skein::Horizon horizon{5, 0.5};
  skein::NeighbourPrediction neighbour;
  neighbour.agent_id = 1;
  neighbour.states = Eigen::MatrixXd::Zero(3, horizon.steps + 1);
  neighbour.positions_m = Eigen::Matrix3Xd::Zero(3, horizon.steps + 1);
  for (int q = 0; q <= horizon.steps; ++q) neighbour.positions_m.col(q) << 0.5 + 0.3 * q, 0.4, 0.0;
  const skein::MpcProblem problem(0, 1.0, dynamics, horizon, Eigen::Vector3d(0.0, 0.0, 0.3), cost,
                                  {neighbour});
  const int n = problem.dimension();

  double gradient_error = 0.0;
  double hessian_error = 0.0;
  for (int trial = 0; trial < 6; ++trial) {
    Eigen::VectorXd plan(n);
    for (int i = 0; i < n; i += 2) {
      plan[i] = 0.3 + 0.15 * ((i + trial) % 5);                          // speed, m/s
      plan[i + 1] = trial == 0 ? 0.0 : 0.4 * std::sin(i + 1.0 + trial);  // turn rate, rad/s
    }
    Eigen::VectorXd gradient(n);
    Eigen::MatrixXd hessian(n, n);
    problem.evaluate_with_hessian(plan, gradient, hessian);
    for (int i = 0; i < n; ++i) {
      const double h = 1e-6;
      Eigen::VectorXd up = plan, down = plan;
      up[i] += h;
      down[i] -= h;
      const double difference = (problem.evaluate(up) - problem.evaluate(down)) / (2.0 * h);
      gradient_error = std::max(
          gradient_error, std::abs(difference - gradient[i]) / std::max(1.0, std::abs(difference)));
      Eigen::VectorXd gradient_up(n), gradient_down(n);
      problem.evaluate_with_gradient(up, gradient_up);
      problem.evaluate_with_gradient(down, gradient_down);
      const Eigen::VectorXd column = (gradient_up - gradient_down) / (2.0 * h);
      hessian_error = std::max(hessian_error, (column - hessian.col(i)).cwiseAbs().maxCoeff() /
                                                  std::max(1.0, column.cwiseAbs().maxCoeff()));
    }
  }
  std::printf("unicycle derivatives: worst relative error %.3g (gradient), %.3g (Hessian)\n",
              gradient_error, hessian_error);

  // 21 plans (no multiple of any lane count), some straight, some turning hard.
  Eigen::MatrixXd plans(n, 21);
  for (int k = 0; k < plans.cols(); ++k) {
    for (int i = 0; i < n; i += 2) {
      plans(i, k) = 2.0 * std::sin(0.7 * i + 1.3 * k);
      plans(i + 1, k) = k % 4 == 0 ? 0.0 : 1.5 * std::cos(0.9 * i + 0.4 * k);
    }
  }
  int mismatches = 0;
  int targets = 0;
  for (const int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    ++targets;
    Eigen::VectorXd costs(plans.cols());
    Eigen::MatrixXd no_constraints(0, plans.cols());
    problem.evaluate_batch(plans, costs, no_constraints);
    for (int k = 0; k < plans.cols(); ++k) {
      if (costs[k] != problem.evaluate(plans.col(k))) ++mismatches;
    }
  }
  hwy::SetSupportedTargetsForTest(0);
  std::printf("unicycle lanes: %d of %d plans differ from the scalar cost, over %d targets\n",
              mismatches, static_cast<int>(plans.cols()) * targets, targets);
  return gradient_error < 1e-5 && hessian_error < 1e-5 && mismatches == 0 ? 0 : 1;
}
