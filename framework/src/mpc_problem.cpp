#include "skein/framework/mpc_problem.hpp"

#include <string>

#include "skein/framework/error.hpp"

namespace skein {

MpcProblem::MpcProblem(int agent_id, double time_s, std::shared_ptr<const Dynamics> dynamics,
                       Horizon horizon, Eigen::VectorXd state, std::shared_ptr<const Cost> cost,
                       std::vector<NeighbourPrediction> neighbours,
                       std::optional<Eigen::MatrixXd> own_previous_states)
    : agent_id_(agent_id),
      time_s_(time_s),
      dynamics_(std::move(dynamics)),
      horizon_(horizon),
      state_(std::move(state)),
      cost_(std::move(cost)),
      neighbours_(std::move(neighbours)),
      own_previous_states_(std::move(own_previous_states)) {
  SKEIN_ASSERT(dynamics_ && cost_, "MpcProblem needs dynamics and a cost");
  SKEIN_ASSERT(state_.size() == dynamics_->state_dim(), "state has the wrong dimension");
  horizon_.validate();
  const int m = dynamics_->control_dim();
  lower_ = dynamics_->control_lower().replicate(horizon_.steps, 1);
  upper_ = dynamics_->control_upper().replicate(horizon_.steps, 1);
  SKEIN_ASSERT(lower_.size() == m * horizon_.steps, "control bounds have the wrong dimension");
  SKEIN_ASSERT(!own_previous_states_ || (own_previous_states_->rows() == state_.size() &&
                                         own_previous_states_->cols() == horizon_.steps + 1),
               "own previous prediction must be n x (N + 1)");
}

double MpcProblem::evaluate(const Eigen::Ref<const Eigen::VectorXd>& decision) const {
  const int m = dynamics_->control_dim();
  thread_local Eigen::MatrixXd states;
  states.resize(dynamics_->state_dim(), horizon_.steps + 1);  // no-op once sized
  const Eigen::Map<const Eigen::MatrixXd> controls_view(decision.data(), m, horizon_.steps);
  const Eigen::Ref<const Eigen::MatrixXd> controls(controls_view);
  rollout_into(*dynamics_, state_, controls, horizon_.dt_s, states);
  const Eigen::Ref<const Eigen::MatrixXd> states_view(states);
  const CostContext context{
      agent_id_,   time_s_,  horizon_,    *dynamics_,
      states_view, controls, neighbours_, own_previous_states_ ? &*own_previous_states_ : nullptr};
  return cost_->evaluate(context);
}

bool MpcProblem::has_gradient() const {
  return dynamics_->differentiable() && cost_->differentiable();
}

template <class T>
T MpcProblem::evaluate_dual(const VectorX<T>& decision) const {
  const int n = dynamics_->state_dim();
  const int m = dynamics_->control_dim();
  const MatrixX<T> controls = Eigen::Map<const MatrixX<T>>(decision.data(), m, horizon_.steps);
  MatrixX<T> states(n, horizon_.steps + 1);
  for (int i = 0; i < n; ++i) states(i, 0) = constant_like(decision[0], state_[i]);
  VectorX<T> state(n);
  VectorX<T> control(m);
  VectorX<T> next(n);
  for (int q = 0; q < horizon_.steps; ++q) {
    state = states.col(q);
    control = controls.col(q);
    dynamics_->step_dual(state, control, horizon_.dt_s, next);
    states.col(q + 1) = next;
  }
  const DualCostContext<T> context{
      agent_id_, time_s_,  horizon_,    *dynamics_,
      states,    controls, neighbours_, own_previous_states_ ? &*own_previous_states_ : nullptr};
  return cost_->evaluate_dual(context);
}

double MpcProblem::evaluate_with_gradient(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                          Eigen::Ref<Eigen::VectorXd> gradient) const {
  if (!has_gradient()) return LocalProblem::evaluate_with_gradient(decision, gradient);
  const Dual value = evaluate_dual(dual_variables(decision));
  extract_gradient(value, decision.size(), gradient);
  return value.value();
}

double MpcProblem::evaluate_with_hessian(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                         Eigen::Ref<Eigen::VectorXd> gradient,
                                         Eigen::Ref<Eigen::MatrixXd> hessian) const {
  if (!has_hessian()) return LocalProblem::evaluate_with_hessian(decision, gradient, hessian);
  const Dual2 value = evaluate_dual(dual2_variables(decision));
  extract_hessian(value, decision.size(), gradient, hessian);
  return value_of(value);
}

Prediction MpcProblem::predict(const Eigen::Ref<const Eigen::VectorXd>& decision) const {
  return rollout(*dynamics_, state_, ControlSequence::from_flat(decision, dynamics_->control_dim()),
                 horizon_.dt_s, time_s_);
}

std::string MpcProblem::label() const {
  return "agent " + std::to_string(agent_id_) + " at t = " + std::to_string(time_s_) + " s";
}

}  // namespace skein
