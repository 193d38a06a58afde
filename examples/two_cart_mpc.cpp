// Compose a new multi-agent MPC problem in C++ without a scenario file: two carts on
// one rail both want to stop at the same spot. Each has its own MPC and keeps 3 m of
// clearance using only the prediction the other broadcast the step before, so they
// settle side by side around the spot instead of on it.
#include <cmath>
#include <cstdio>

#include "skein/framework/loop/dmpc_loop.hpp"
#include "skein/framework/mpc/mpc_controller.hpp"
#include "skein/solvers/builtin_solvers.hpp"

namespace {

// A cart on a rail: state [position_m, velocity_mps], control [acceleration_mps2].
class Cart final : public skein::Dynamics {
 public:
  int state_dim() const override { return 2; }
  int control_dim() const override { return 1; }
  std::vector<std::string> state_names() const override { return {"x_m", "v_mps"}; }
  std::vector<std::string> control_names() const override { return {"a_mps2"}; }
  Eigen::VectorXd control_lower() const override { return Eigen::VectorXd::Constant(1, -1.0); }
  Eigen::VectorXd control_upper() const override { return Eigen::VectorXd::Constant(1, 1.0); }
  void step(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
            double dt_s, Eigen::Ref<Eigen::VectorXd> next) const override {
    next[0] = x[0] + x[1] * dt_s + 0.5 * u[0] * dt_s * dt_s;
    next[1] = x[1] + u[0] * dt_s;
  }
  // The rail is the east axis.
  Eigen::Vector3d position_m(const Eigen::Ref<const Eigen::VectorXd>& x) const override {
    return {x[0], 0.0, 0.0};
  }
};

// Squared distance to the goal along the horizon, and squared speed at its end.
class GoalTerm final : public skein::CostTerm {
 public:
  explicit GoalTerm(double goal_m) : goal_m_(goal_m) {}
  std::string name() const override { return "cart.goal"; }
  std::string description() const override { return "distance to the goal, speed at the end"; }
  double value(const skein::CostContext& c) const override {
    double sum = 0.0;
    for (Eigen::Index q = 1; q < c.states.cols(); ++q) sum += std::pow(c.states(0, q) - goal_m_, 2);
    return sum + 10.0 * std::pow(c.states(1, c.states.cols() - 1), 2);
  }

 private:
  double goal_m_;
};

// Penalty for coming within 3 m of the other cart's step-(k-1) prediction. The gap is
// the smallest over each prediction interval: zero if the carts' order changes within
// it, so that a fast cart cannot jump through the other between two samples.
class ClearanceTerm final : public skein::CostTerm {
 public:
  std::string name() const override { return "cart.clearance"; }
  std::string description() const override { return "intrusion into 3 m of the other cart"; }
  double value(const skein::CostContext& c) const override {
    double sum = 0.0;
    for (const auto& other : c.neighbours) {
      for (Eigen::Index q = 1; q < c.states.cols(); ++q) {
        const double before = c.states(0, q - 1) - other.positions_m(0, q - 1);
        const double after = c.states(0, q) - other.positions_m(0, q);
        const double gap =
            before * after <= 0.0 ? 0.0 : std::min(std::abs(before), std::abs(after));
        sum += gap < 3.0 ? std::pow(3.0 - gap, 2) : 0.0;
      }
    }
    return sum;
  }
};

// Squared deviation from the cart's own step-(k-1) broadcast: the other cart planned
// around that prediction, so staying close to it keeps its assumption true.
class ConsistencyTerm final : public skein::CostTerm {
 public:
  std::string name() const override { return "cart.consistency"; }
  std::string description() const override { return "deviation from the previous broadcast"; }
  double value(const skein::CostContext& c) const override {
    if (c.own_previous_states == nullptr) return 0.0;  // first step: nothing was promised
    return (c.states.row(0) - c.own_previous_states->row(0)).squaredNorm();
  }
};

}  // namespace

int main() {
  const auto cart = std::make_shared<Cart>();
  const skein::Horizon horizon{6, 0.5};
  std::vector<skein::Agent> agents;
  const double starts_m[2] = {-10.0, 10.0};
  for (int i = 0; i < 2; ++i) {
    auto cost = std::make_shared<skein::Cost>();
    cost->add(std::make_shared<GoalTerm>(0.0));  // both want x = 0
    cost->add(std::make_shared<ClearanceTerm>(), 1000.0);
    cost->add(std::make_shared<ConsistencyTerm>(), 5.0);
    // Solvers by name, as a scenario file names them: any backend `skein solvers` lists
    // ("pso", "shade", ...) fits here; an unknown name or option is an error that lists
    // the valid ones.
    auto solver = skein::solvers::builtin_solvers().make("de", {{"max_generations", "150"}});
    agents.push_back(
        {i, "cart" + std::to_string(i), "cart", cart, Eigen::Vector2d(starts_m[i], 0.0),
         std::make_unique<skein::MpcController>(cart, horizon, cost, std::move(solver))});
  }

  skein::LoopSettings settings;
  settings.base_period_s = 0.1;
  settings.duration_s = 30.0;
  settings.seed = 3;
  skein::DmpcLoop loop(std::move(agents), nullptr, settings);
  const skein::RunRecord record = loop.run();

  const auto closest = skein::min_separation(record);
  std::printf("cart 0 ends at %.2f m, cart 1 at %.2f m; closest approach %.2f m (kept apart: %s)\n",
              record.states[0].back()[0], record.states[1].back()[0], closest.min_distance_m,
              closest.min_distance_m > 2.5 ? "yes" : "no");
  return 0;
}
