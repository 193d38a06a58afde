#pragma once
// MpcProblem: one agent's local MPC problem at one step — its state, dynamics,
// horizon, cost, constraints and the neighbours' step-(k-1) predictions — as a
// LocalProblem over its flat control sequence.
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "skein/framework/mpc/cost.hpp"
#include "skein/framework/optimization/local_problem.hpp"
#include "skein/framework/mpc/plan_constraint.hpp"
#include "skein/framework/mpc/prediction.hpp"

namespace skein {

class MpcProblem final : public LocalProblem {
 public:
  MpcProblem(int agent_id, double time_s, std::shared_ptr<const Dynamics> dynamics, Horizon horizon,
             Eigen::VectorXd state, std::shared_ptr<const Cost> cost,
             std::vector<NeighbourPrediction> neighbours,
             std::optional<Eigen::MatrixXd> own_previous_states = std::nullopt,
             std::vector<std::shared_ptr<const PlanConstraint>> constraints = {});

  int dimension() const override { return static_cast<int>(lower_.size()); }
  const Eigen::VectorXd& lower_bounds() const override { return lower_; }
  const Eigen::VectorXd& upper_bounds() const override { return upper_; }
  // Rolls the plan out and evaluates the cost; reuses a per-thread state buffer so
  // that an evaluation allocates nothing once warmed up.
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& decision) const override;
  std::string label() const override;

  // Exact derivatives when the dynamics and every active cost term offer them: the
  // plan is rolled out on dual numbers (dual.hpp), never finite differences.
  bool has_gradient() const override;
  // The dynamics, active cost terms and constraint families without derivatives, by
  // name.
  std::string missing_derivatives() const override;
  double evaluate_with_gradient(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                Eigen::Ref<Eigen::VectorXd> gradient) const override;
  bool has_hessian() const override { return has_gradient(); }
  double evaluate_with_hessian(const Eigen::Ref<const Eigen::VectorXd>& decision,
                               Eigen::Ref<Eigen::VectorXd> gradient,
                               Eigen::Ref<Eigen::MatrixXd> hessian) const override;

  // The constraint families' values stacked in order, all inequalities; derivatives
  // when every family and the dynamics offer them.
  int inequality_constraint_count() const override { return constraint_total_; }
  double constraint_tolerance() const override;
  void evaluate_constraints(const Eigen::Ref<const Eigen::VectorXd>& decision,
                            Eigen::Ref<Eigen::VectorXd> values) const override;
  void evaluate_constraint_jacobian(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                    Eigen::Ref<Eigen::VectorXd> values,
                                    Eigen::Ref<Eigen::MatrixXd> jacobian) const override;
  void evaluate_constraint_hessian(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                   const Eigen::Ref<const Eigen::VectorXd>& multipliers,
                                   Eigen::Ref<Eigen::MatrixXd> hessian) const override;
  std::string constraint_label(int index) const override;
  // Each candidate rolled out once for its cost and its constraints (the scalar path
  // rolls the plan out for each), with the same values.
  void evaluate_batch(const Eigen::Ref<const Eigen::MatrixXd>& decisions,
                      Eigen::Ref<Eigen::VectorXd> costs,
                      Eigen::Ref<Eigen::MatrixXd> constraint_values) const override;

  // The predicted states of a plan, as broadcast to the neighbours.
  Prediction predict(const Eigen::Ref<const Eigen::VectorXd>& decision) const;

  int agent_id() const { return agent_id_; }
  double time_s() const { return time_s_; }
  const Horizon& horizon() const { return horizon_; }
  const Dynamics& dynamics() const { return *dynamics_; }
  const Eigen::VectorXd& state() const { return state_; }
  const std::vector<NeighbourPrediction>& neighbours() const { return neighbours_; }

 private:
  // Rolls a plan out (on doubles or dual numbers) and hands `body` the context.
  template <class Body>
  auto with_context(const Eigen::Ref<const Eigen::VectorXd>& decision, Body body) const;
  template <class T, class Body>
  auto with_dual_context(const VectorX<T>& decision, Body body) const;
  template <class T>
  VectorX<T> constraints_dual(const VectorX<T>& decision) const;
  // evaluate_batch in SIMD lanes (lane_block.hpp), block by block; false if the dynamics
  // have no lane version, and the batch is then evaluated column by column.
  bool evaluate_lanes(const Eigen::Ref<const Eigen::MatrixXd>& decisions,
                      Eigen::Ref<Eigen::VectorXd> costs, Eigen::Ref<Eigen::MatrixXd> values) const;
  // Every constraint family's values at a rolled-out plan, stacked in order.
  void constraint_values(const CostContext& context, Eigen::Ref<Eigen::VectorXd> values) const;
  // The family a stacked constraint index belongs to, and its index within it.
  std::pair<int, int> constraint_family(int index) const;

  int agent_id_;
  double time_s_;
  std::shared_ptr<const Dynamics> dynamics_;
  Horizon horizon_;
  Eigen::VectorXd state_;
  std::shared_ptr<const Cost> cost_;
  Cost::Prepared prepared_;  // the cost terms' work for this problem (CostTerm::prepare)
  std::vector<NeighbourPrediction> neighbours_;
  std::optional<Eigen::MatrixXd> own_previous_states_;
  std::vector<std::shared_ptr<const PlanConstraint>> constraints_;
  std::vector<int> constraint_counts_;  // per family, for this horizon and these neighbours
  int constraint_total_ = 0;
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
};

}  // namespace skein
