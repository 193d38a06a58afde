#pragma once
// MpcProblem: one agent's local MPC problem at one step — its state, dynamics,
// horizon, cost and the neighbours' step-(k-1) predictions — as a LocalProblem over
// its flat control sequence.
#include <memory>
#include <optional>
#include <vector>

#include "skein/framework/cost.hpp"
#include "skein/framework/local_problem.hpp"
#include "skein/framework/prediction.hpp"

namespace skein {

class MpcProblem final : public LocalProblem {
 public:
  MpcProblem(int agent_id, double time_s, std::shared_ptr<const Dynamics> dynamics, Horizon horizon,
             Eigen::VectorXd state, std::shared_ptr<const Cost> cost,
             std::vector<NeighbourPrediction> neighbours,
             std::optional<Eigen::MatrixXd> own_previous_states = std::nullopt);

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
  double evaluate_with_gradient(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                Eigen::Ref<Eigen::VectorXd> gradient) const override;
  bool has_hessian() const override { return has_gradient(); }
  double evaluate_with_hessian(const Eigen::Ref<const Eigen::VectorXd>& decision,
                               Eigen::Ref<Eigen::VectorXd> gradient,
                               Eigen::Ref<Eigen::MatrixXd> hessian) const override;

  // The predicted states of a plan, as broadcast to the neighbours.
  Prediction predict(const Eigen::Ref<const Eigen::VectorXd>& decision) const;

  int agent_id() const { return agent_id_; }
  double time_s() const { return time_s_; }
  const Horizon& horizon() const { return horizon_; }
  const Dynamics& dynamics() const { return *dynamics_; }
  const Eigen::VectorXd& state() const { return state_; }
  const std::vector<NeighbourPrediction>& neighbours() const { return neighbours_; }

 private:
  template <class T>
  T evaluate_dual(const VectorX<T>& decision) const;

  int agent_id_;
  double time_s_;
  std::shared_ptr<const Dynamics> dynamics_;
  Horizon horizon_;
  Eigen::VectorXd state_;
  std::shared_ptr<const Cost> cost_;
  std::vector<NeighbourPrediction> neighbours_;
  std::optional<Eigen::MatrixXd> own_previous_states_;
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
};

}  // namespace skein
