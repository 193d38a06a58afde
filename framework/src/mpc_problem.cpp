#include "skein/framework/mpc/mpc_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "skein/framework/error.hpp"
#include "skein/framework/lanes/lane_math.hpp"

namespace skein {

MpcProblem::MpcProblem(int agent_id, double time_s, std::shared_ptr<const Dynamics> dynamics,
                       Horizon horizon, Eigen::VectorXd state, std::shared_ptr<const Cost> cost,
                       std::vector<NeighbourPrediction> neighbours,
                       std::optional<Eigen::MatrixXd> own_previous_states,
                       std::vector<std::shared_ptr<const PlanConstraint>> constraints)
    : agent_id_(agent_id),
      time_s_(time_s),
      dynamics_(std::move(dynamics)),
      horizon_(horizon),
      state_(std::move(state)),
      cost_(std::move(cost)),
      neighbours_(std::move(neighbours)),
      own_previous_states_(std::move(own_previous_states)),
      constraints_(std::move(constraints)) {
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
  // The terms' work that does not depend on the plan, once for every evaluation.
  prepared_ =
      cost_->prepare(ProblemSetting{agent_id_, time_s_, horizon_, *dynamics_, neighbours_,
                                    own_previous_states_ ? &*own_previous_states_ : nullptr});
  for (const auto& family : constraints_) {
    SKEIN_ASSERT(family != nullptr, "MpcProblem got a null constraint");
    constraint_counts_.push_back(family->count(horizon_, neighbours_));
    constraint_total_ += constraint_counts_.back();
  }
}

template <class Body>
auto MpcProblem::with_context(const Eigen::Ref<const Eigen::VectorXd>& decision, Body body) const {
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
  return body(context);
}

template <class T, class Body>
auto MpcProblem::with_dual_context(const VectorX<T>& decision, Body body) const {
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
  return body(context);
}

double MpcProblem::evaluate(const Eigen::Ref<const Eigen::VectorXd>& decision) const {
  return with_context(
      decision, [&](const CostContext& context) { return cost_->evaluate(context, &prepared_); });
}

bool MpcProblem::has_gradient() const {
  if (!dynamics_->differentiable() || !cost_->differentiable()) return false;
  for (const auto& family : constraints_) {
    if (!family->differentiable()) return false;
  }
  return true;
}

std::string MpcProblem::missing_derivatives() const {
  std::vector<std::string> missing;
  if (!dynamics_->differentiable()) {
    std::string states;
    for (const auto& name : dynamics_->state_names()) states += (states.empty() ? "" : ", ") + name;
    missing.push_back("the dynamics (state " + states +
                      ") offer no derivatives: derive them from skein::DifferentiableDynamics "
                      "(differentiable_dynamics.hpp)");
  }
  for (const auto& entry : cost_->entries()) {
    if (entry.enabled && entry.weight != 0.0 && !entry.term->differentiable()) {
      missing.push_back("cost term " + quote_input(entry.term->name()) +
                        " offers no derivatives: derive it from skein::DifferentiableTerm "
                        "(differentiable_term.hpp), or switch it off");
    }
  }
  for (const auto& family : constraints_) {
    if (!family->differentiable()) {
      missing.push_back("constraint " + quote_input(family->name()) +
                        " offers no derivatives: derive it from skein::DifferentiableConstraint "
                        "(differentiable_constraint.hpp)");
    }
  }
  std::string out;
  for (const auto& item : missing) out += (out.empty() ? "" : "; ") + item;
  return out;
}

template <class T>
VectorX<T> MpcProblem::constraints_dual(const VectorX<T>& decision) const {
  return with_dual_context(decision, [&](const DualCostContext<T>& context) {
    VectorX<T> values(constraint_total_);
    VectorX<T> family_values;
    int offset = 0;
    for (std::size_t f = 0; f < constraints_.size(); ++f) {
      family_values.resize(constraint_counts_[f]);
      constraints_[f]->values_dual(context, family_values);
      values.segment(offset, constraint_counts_[f]) = family_values;
      offset += constraint_counts_[f];
    }
    return values;
  });
}

double MpcProblem::evaluate_with_gradient(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                          Eigen::Ref<Eigen::VectorXd> gradient) const {
  if (!has_gradient()) return LocalProblem::evaluate_with_gradient(decision, gradient);
  const Dual value =
      with_dual_context(dual_variables(decision), [&](const DualCostContext<Dual>& context) {
        return cost_->evaluate_dual(context, &prepared_);
      });
  extract_gradient(value, decision.size(), gradient);
  return value.value();
}

double MpcProblem::evaluate_with_hessian(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                         Eigen::Ref<Eigen::VectorXd> gradient,
                                         Eigen::Ref<Eigen::MatrixXd> hessian) const {
  if (!has_hessian()) return LocalProblem::evaluate_with_hessian(decision, gradient, hessian);
  const Dual2 value =
      with_dual_context(dual2_variables(decision), [&](const DualCostContext<Dual2>& context) {
        return cost_->evaluate_dual(context, &prepared_);
      });
  extract_hessian(value, decision.size(), gradient, hessian);
  return value_of(value);
}

// The tightest tolerance among the families that set constraints on this problem.
double MpcProblem::constraint_tolerance() const {
  double tightest = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < constraints_.size(); ++f) {
    if (constraint_counts_[f] > 0) tightest = std::min(tightest, constraints_[f]->tolerance());
  }
  return std::isfinite(tightest) ? tightest : LocalProblem::constraint_tolerance();
}

void MpcProblem::constraint_values(const CostContext& context,
                                   Eigen::Ref<Eigen::VectorXd> values) const {
  int offset = 0;
  for (std::size_t f = 0; f < constraints_.size(); ++f) {
    constraints_[f]->values(context, values.segment(offset, constraint_counts_[f]));
    offset += constraint_counts_[f];
  }
}

void MpcProblem::evaluate_constraints(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                      Eigen::Ref<Eigen::VectorXd> values) const {
  SKEIN_ASSERT(values.size() == constraint_total_, "constraint vector has the wrong size");
  if (constraint_total_ == 0) return;
  with_context(decision, [&](const CostContext& context) { constraint_values(context, values); });
}

void MpcProblem::evaluate_batch(const Eigen::Ref<const Eigen::MatrixXd>& decisions,
                                Eigen::Ref<Eigen::VectorXd> costs,
                                Eigen::Ref<Eigen::MatrixXd> values) const {
  check_batch_shapes(decisions, costs, values);
  if (evaluate_lanes(decisions, costs, values)) return;
  for (Eigen::Index k = 0; k < decisions.cols(); ++k) {
    costs[k] = with_context(decisions.col(k), [&](const CostContext& context) {
      if (constraint_total_ > 0) constraint_values(context, values.col(k));
      return cost_->evaluate(context, &prepared_);
    });
  }
}

bool MpcProblem::evaluate_lanes(const Eigen::Ref<const Eigen::MatrixXd>& decisions,
                                Eigen::Ref<Eigen::VectorXd> costs,
                                Eigen::Ref<Eigen::MatrixXd> values) const {
  const int lanes = skein::lanes::lane_count();
  // Highway's portable baseline emulates its vectors, slower than the scalar path
  // (1.5-4x on the formation wings): where the machine has no AVX2, the scalar path it
  // is, with the same bits.
  if (lanes < 4) return false;
  const int n = dynamics_->state_dim();
  const int m = dynamics_->control_dim();
  const int steps = horizon_.steps;
  const Eigen::Index dim = decisions.rows();
  thread_local std::vector<double> controls;
  thread_local std::vector<double> states;
  thread_local std::vector<double> totals;
  thread_local std::vector<double> family_values;
  thread_local std::vector<Eigen::MatrixXd> lane_states;  // one lane's states each
  controls.resize(static_cast<std::size_t>(dim * lanes));
  states.resize(static_cast<std::size_t>(n * (steps + 1) * lanes));
  totals.resize(static_cast<std::size_t>(lanes));
  lane_states.resize(static_cast<std::size_t>(lanes));
  for (auto& states_of_lane : lane_states) states_of_lane.resize(n, steps + 1);
  const LaneBlock block{lanes, n, m, steps, controls.data(), states.data()};
  const LaneCostContext context{agent_id_,
                                time_s_,
                                horizon_,
                                *dynamics_,
                                block,
                                neighbours_,
                                own_previous_states_ ? &*own_previous_states_ : nullptr};
  for (Eigen::Index first = 0; first < decisions.cols(); first += lanes) {
    const Eigen::Index used = std::min<Eigen::Index>(lanes, decisions.cols() - first);
    // A short last block repeats its last candidate in the spare lanes.
    const auto column = [&](int l) { return first + std::min<Eigen::Index>(l, used - 1); };
    for (int l = 0; l < lanes; ++l) {
      const auto decision = decisions.col(column(l));
      for (Eigen::Index e = 0; e < dim; ++e) controls[e * lanes + l] = decision[e];
    }
    if (!dynamics_->roll_out_lanes(state_, horizon_.dt_s, block)) return false;
    // A term or constraint without a lane version sees one lane's plan as a CostContext;
    // the block's states are copied out of the lanes once, for the first that asks.
    bool copied = false;
    const auto with_lane = [&](int l, const auto& body) {
      if (!copied) {
        for (int k = 0; k < used; ++k) {
          for (int q = 0; q <= steps; ++q) {
            for (int r = 0; r < n; ++r) lane_states[k](r, q) = block.state(r, q)[k];
          }
        }
        copied = true;
      }
      const Eigen::Map<const Eigen::MatrixXd> plan(decisions.col(column(l)).data(), m, steps);
      const Eigen::Ref<const Eigen::MatrixXd> plan_view(plan);
      const Eigen::Ref<const Eigen::MatrixXd> states_view(lane_states[l]);
      const CostContext lane_context{
          agent_id_,   time_s_,
          horizon_,    *dynamics_,
          states_view, plan_view,
          neighbours_, own_previous_states_ ? &*own_previous_states_ : nullptr};
      return body(lane_context);
    };
    cost_->evaluate_lanes(
        context, &prepared_, static_cast<int>(used),
        [&](std::size_t entry, int l) {
          return with_lane(l, [&](const CostContext& lane_context) {
            return cost_->entry_value(entry, lane_context, &prepared_);
          });
        },
        totals.data());
    for (Eigen::Index l = 0; l < used; ++l) costs[first + l] = totals[l];
    int offset = 0;
    for (std::size_t f = 0; f < constraints_.size(); ++f) {
      const int count = constraint_counts_[f];
      if (count == 0) continue;
      family_values.resize(static_cast<std::size_t>(count * lanes));
      if (constraints_[f]->values_lanes(context, family_values.data())) {
        for (Eigen::Index l = 0; l < used; ++l) {
          for (int c = 0; c < count; ++c) {
            values(offset + c, first + l) = family_values[c * lanes + l];
          }
        }
      } else {
        for (Eigen::Index l = 0; l < used; ++l) {
          with_lane(static_cast<int>(l), [&](const CostContext& lane_context) {
            constraints_[f]->values(lane_context, values.col(first + l).segment(offset, count));
            return 0.0;
          });
        }
      }
      offset += count;
    }
  }
  return true;
}

void MpcProblem::evaluate_constraint_jacobian(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                              Eigen::Ref<Eigen::VectorXd> values,
                                              Eigen::Ref<Eigen::MatrixXd> jacobian) const {
  if (!has_gradient()) {
    LocalProblem::evaluate_constraint_jacobian(decision, values, jacobian);
    return;
  }
  extract_jacobian(constraints_dual(dual_variables(decision)), decision.size(), values, jacobian);
}

void MpcProblem::evaluate_constraint_hessian(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                             const Eigen::Ref<const Eigen::VectorXd>& multipliers,
                                             Eigen::Ref<Eigen::MatrixXd> hessian) const {
  if (!has_hessian()) {
    LocalProblem::evaluate_constraint_hessian(decision, multipliers, hessian);
    return;
  }
  extract_weighted_hessian(constraints_dual(dual2_variables(decision)), multipliers,
                           decision.size(), hessian);
}

std::pair<int, int> MpcProblem::constraint_family(int index) const {
  for (std::size_t f = 0; f < constraints_.size(); ++f) {
    if (index < constraint_counts_[f]) return {static_cast<int>(f), index};
    index -= constraint_counts_[f];
  }
  return {-1, index};
}

std::string MpcProblem::constraint_label(int index) const {
  const auto [family, within] = constraint_family(index);
  if (family < 0) return LocalProblem::constraint_label(index);
  return constraints_[family]->label(within, horizon_, neighbours_) + " of " + label();
}

Prediction MpcProblem::predict(const Eigen::Ref<const Eigen::VectorXd>& decision) const {
  return rollout(*dynamics_, state_, ControlSequence::from_flat(decision, dynamics_->control_dim()),
                 horizon_.dt_s, time_s_);
}

std::string MpcProblem::label() const {
  return "agent " + std::to_string(agent_id_) + " at t = " + number_text(time_s_) + " s";
}

}  // namespace skein
