#pragma once
// MpcController: the DMPC controller of one agent. Each step it builds the agent's
// MpcProblem from its state and the neighbours' predictions, solves it (warm-started
// from its shifted previous plan), applies the first control and broadcasts the plan's
// predicted states extended by one held step.
//
// The warm start holds the previous plan and, for population-based solvers, the last
// population, each shifted by one step.
//
// A solve without a usable answer (status `failed` or `infeasible`, or an exception
// inside the backend) is recorded and the agent follows its shifted previous plan
// instead; with no previous plan, the neutral control. The run goes on.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "skein/framework/mpc/controller.hpp"
#include "skein/framework/mpc/cost.hpp"
#include "skein/framework/mpc/mpc_problem.hpp"
#include "skein/framework/mpc/plan_constraint.hpp"

namespace skein {

class MpcController final : public Controller {
 public:
  MpcController(std::shared_ptr<const Dynamics> dynamics, Horizon horizon,
                std::shared_ptr<const Cost> cost, std::unique_ptr<Solver> solver,
                std::vector<std::shared_ptr<const PlanConstraint>> constraints = {});

  std::string name() const override { return "mpc"; }
  double period_s() const override { return horizon_.dt_s; }
  std::optional<Horizon> prediction_horizon() const override { return horizon_; }
  Prediction initial_broadcast(const Eigen::VectorXd& state, double time_s) const override;
  // What the cost's enabled terms of non-zero weight and the constraint families can
  // feel, merged.
  NeighbourInterest neighbour_interest(const ControlInput& input) const override;
  ControlDecision decide(const ControlInput& input) override;
  bool proposes_plans() const override { return true; }
  void proposal_refused(const Eigen::VectorXd& state, const Eigen::VectorXd& kept_plan,
                        double time_s) override;
  bool migrates() const override { return true; }
  void save_state(wire::Writer& out) const override;
  void restore_state(wire::Reader& in) override;

  const Solver& solver() const { return *solver_; }
  // Replaces the cost from the next decision on (a wing taking over the lead); the
  // warm start is kept.
  void set_cost(std::shared_ptr<const Cost> cost);

  // Sees every local problem this controller solves, with the warm start and seed it
  // was solved from and the solver's answer, after the solve; for comparing other
  // solvers on the very same problems (problem_comparison.hpp). It cannot change what
  // the controller applies. Called on the thread that runs this agent's step.
  using ProblemObserver =
      std::function<void(const MpcProblem& problem, const WarmStart& warm, std::uint64_t seed,
                         int step, const SolveResult& answer)>;
  void observe_problems(ProblemObserver observer) { observer_ = std::move(observer); }

 private:
  Prediction broadcast_of(const Eigen::VectorXd& state, const Eigen::VectorXd& plan,
                          double time_s) const;

  std::shared_ptr<const Dynamics> dynamics_;
  Horizon horizon_;
  std::shared_ptr<const Cost> cost_;
  std::unique_ptr<Solver> solver_;
  std::vector<std::shared_ptr<const PlanConstraint>> constraints_;
  std::optional<Eigen::VectorXd> previous_plan_;
  Eigen::MatrixXd previous_population_;  // the solver's last population, if it has one
  std::optional<Prediction> previous_broadcast_;
  ProblemObserver observer_;
};

}  // namespace skein
