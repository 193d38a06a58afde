#include "skein/framework/mpc/mpc_controller.hpp"

#include "skein/framework/error.hpp"
#include "skein/framework/wire.hpp"
#include "skein/framework/mpc/mpc_problem.hpp"

namespace skein {

MpcController::MpcController(std::shared_ptr<const Dynamics> dynamics, Horizon horizon,
                             std::shared_ptr<const Cost> cost, std::unique_ptr<Solver> solver,
                             std::vector<std::shared_ptr<const PlanConstraint>> constraints)
    : dynamics_(std::move(dynamics)),
      horizon_(horizon),
      cost_(std::move(cost)),
      solver_(std::move(solver)),
      constraints_(std::move(constraints)) {
  SKEIN_ASSERT(dynamics_ && cost_ && solver_, "MpcController needs dynamics, cost and solver");
  horizon_.validate();
}

Prediction MpcController::broadcast_of(const Eigen::VectorXd& state, const Eigen::VectorXd& plan,
                                       double time_s) const {
  const auto controls = ControlSequence::from_flat(plan, dynamics_->control_dim());
  return extend_held(*dynamics_, rollout(*dynamics_, state, controls, horizon_.dt_s, time_s));
}

Prediction MpcController::initial_broadcast(const Eigen::VectorXd& state, double time_s) const {
  const Eigen::VectorXd hold = dynamics_->neutral_control().replicate(horizon_.steps, 1);
  return broadcast_of(state, hold, time_s);
}

NeighbourInterest MpcController::neighbour_interest(const ControlInput& /*input*/) const {
  // Starts at "nobody" and widens: a cost of own-state terms alone reads no neighbour.
  NeighbourInterest interest = NeighbourInterest::nobody();
  for (const auto& entry : cost_->entries()) {
    // A term switched off or weighted 0 adds 0 whatever it reads.
    if (entry.enabled && entry.weight != 0.0) interest.merge(entry.term->neighbour_interest());
  }
  for (const auto& family : constraints_) interest.merge(family->neighbour_interest());
  return interest;
}

ControlDecision MpcController::decide(const ControlInput& input) {
  std::optional<Eigen::MatrixXd> own_previous;
  if (previous_broadcast_)
    own_previous = previous_broadcast_->window(input.time_s, horizon_.steps + 1);
  const MpcProblem problem(input.agent_id, input.time_s, dynamics_, horizon_, input.state, cost_,
                           input.neighbours, std::move(own_previous), constraints_);
  WarmStart warm;
  const int m = dynamics_->control_dim();
  if (previous_plan_) warm.previous_best = shift_held(*previous_plan_, m);
  warm.previous_population.resize(previous_population_.rows(), previous_population_.cols());
  for (Eigen::Index i = 0; i < previous_population_.cols(); ++i) {
    warm.previous_population.col(i) = shift_held(previous_population_.col(i), m);
  }

  ControlDecision decision;
  if (input.solver_fails) {
    SolveResult injected;
    injected.status = SolveStatus::failed;
    injected.message = "failure injected by the fault model (faults.solver_failure_probability)";
    decision.solve = std::move(injected);
  } else {
    decision.solve = solver_->solve(problem, warm, input.seed);
  }
  if (observer_) observer_(problem, warm, input.seed, input.step, *decision.solve);
  Eigen::VectorXd plan;
  if (decision.solve->usable()) {
    plan = decision.solve->best;
    decision.proposal = plan;
    previous_population_ = std::move(decision.solve->final_population);
  } else {
    decision.fell_back = true;
    previous_population_.resize(0, 0);
    plan = warm.previous_best
               ? *warm.previous_best
               : Eigen::VectorXd(dynamics_->neutral_control().replicate(horizon_.steps, 1));
  }
  previous_plan_ = plan;
  decision.control = plan.head(dynamics_->control_dim());
  decision.broadcast = broadcast_of(input.state, plan, input.time_s);
  previous_broadcast_ = decision.broadcast;
  return decision;
}

void MpcController::set_cost(std::shared_ptr<const Cost> cost) {
  SKEIN_ASSERT(cost, "MpcController needs a cost");
  cost_ = std::move(cost);
}

void MpcController::proposal_refused(const Eigen::VectorXd& state, const Eigen::VectorXd& kept_plan,
                                     double time_s) {
  previous_plan_ = kept_plan;
  previous_broadcast_ = broadcast_of(state, kept_plan, time_s);
}

// The warm start and the last broadcast; the cost is the owner's to set (set_cost), and
// the solver keeps nothing between solves.
void MpcController::save_state(wire::Writer& out) const {
  wire::Put put(out);
  put(previous_plan_);
  put(previous_population_);
  put(previous_broadcast_);
}

void MpcController::restore_state(wire::Reader& in) {
  wire::Get get(in);
  get(previous_plan_);
  get(previous_population_);
  get(previous_broadcast_);
}

}  // namespace skein
