#pragma once
// CostTerm: one named term of an agent's local cost, evaluated on a candidate plan.
#include <memory>
#include <span>
#include <string>

#include <Eigen/Core>

#include "skein/framework/mpc/dynamics.hpp"
#include "skein/framework/mpc/horizon.hpp"
#include "skein/framework/mpc/lane_block.hpp"
#include "skein/framework/mpc/neighbour_interest.hpp"

namespace skein {

// That an agent heard a neighbour this round, without the prediction: every neighbour
// heard gives one (ControlInput::heard), also those the loop culls from `neighbours`.
struct NeighbourWord {
  int agent_id = -1;
  int mode = 0;        // the sender's Prediction::mode
  double age_s = 0.0;  // as NeighbourPrediction::age_s
};

// What an agent heard from one neighbour, aligned with its own horizon: column q is
// the neighbour's predicted state at k + q as broadcast at step k-1 (x_j(k+q|k-1)).
struct NeighbourPrediction {
  int agent_id = -1;
  Eigen::MatrixXd states;        // n_j x (N + 1)
  Eigen::Matrix3Xd positions_m;  // 3 x (N + 1), world frame, from the neighbour's dynamics
  int mode = 0;                  // the sender's Prediction::mode
  // How old the broadcast is: 0 when it is the sender's newest, more when messages
  // were lost or late and the receiver uses the last it heard (extrapolated).
  double age_s = 0.0;
};

// What a term works out once per local problem instead of at every evaluation (the
// formation's slots along the leader's prediction): what depends on the agent, the time,
// the horizon and what it heard, but not on the plan. A term that prepares derives its
// own type from this one; CostTerm::prepare makes it when the problem is built, and
// every evaluation of that problem finds it in its context.
class PreparedTerm {
 public:
  virtual ~PreparedTerm() = default;
};

// What a local problem knows before any plan: CostTerm::prepare's input.
struct ProblemSetting {
  int agent_id;
  double time_s;  // time of step k
  const Horizon& horizon;
  const Dynamics& dynamics;
  std::span<const NeighbourPrediction> neighbours;
  const Eigen::MatrixXd* own_previous_states = nullptr;
};

// Everything a term may look at. Views only: building one allocates nothing.
struct CostContext {
  using Scalar = double;
  int agent_id;
  double time_s;  // time of step k
  const Horizon& horizon;
  const Dynamics& dynamics;
  const Eigen::Ref<const Eigen::MatrixXd>& states;    // n x (N + 1); column 0 is x(k)
  const Eigen::Ref<const Eigen::MatrixXd>& controls;  // m x N; column q is u(k+q|k)
  std::span<const NeighbourPrediction> neighbours;
  // The agent's own step-(k-1) broadcast aligned the same way (x_i(k+q|k-1)), or null
  // before its first decision. Terms that keep a plan consistent with what the
  // neighbours were told use it.
  const Eigen::MatrixXd* own_previous_states = nullptr;
  // What this term prepared for the problem (CostTerm::prepare), or null: where none
  // was prepared (a context built outside a local problem) the term works it out.
  const PreparedTerm* prepared = nullptr;
};

// The same context on dual numbers (dual.hpp): the plan and its states carry
// derivatives with respect to the decision; what the neighbours said is data.
template <class T>
struct DualCostContext {
  using Scalar = T;
  int agent_id;
  double time_s;
  const Horizon& horizon;
  const Dynamics& dynamics;
  const MatrixX<T>& states;    // n x (N + 1)
  const MatrixX<T>& controls;  // m x N
  std::span<const NeighbourPrediction> neighbours;
  const Eigen::MatrixXd* own_previous_states = nullptr;
  const PreparedTerm* prepared = nullptr;
};

// CostContext in lanes: the same agent, time, horizon and neighbours (the same for
// every lane: they are the problem's), the block's plans and states, and what the term
// prepared. CostTerm::value_lanes reads it.
struct LaneCostContext {
  int agent_id;
  double time_s;
  const Horizon& horizon;
  const Dynamics& dynamics;
  const LaneBlock& block;
  std::span<const NeighbourPrediction> neighbours;
  const Eigen::MatrixXd* own_previous_states = nullptr;
  const PreparedTerm* prepared = nullptr;
};

class CostTerm {
 public:
  virtual ~CostTerm() = default;
  // Dotted, plugin-qualified name ("rendezvous.collision"); scenario files use it.
  virtual std::string name() const = 0;
  virtual std::string description() const = 0;
  // The unweighted value; the Cost multiplies by the term's weight. Must be const and
  // thread-safe: solvers evaluate candidates concurrently.
  virtual double value(const CostContext& context) const = 0;

  // Exact derivatives: the value on dual numbers. Terms written once as a template on
  // the context get all three from DifferentiableTerm (differentiable_term.hpp); the
  // default declines, and gradient backends refuse a cost holding such a term.
  // Which neighbours the term can feel (neighbour_interest.hpp); by default every one.
  // A term that declares less must be exactly unchanged by the neighbours it leaves
  // out: the loop then does not deliver them.
  virtual NeighbourInterest neighbour_interest() const { return NeighbourInterest::everyone(); }
  // The term's work for one local problem, done once when the problem is built (null:
  // none, the default). Its evaluations then see it as `context.prepared`, and must give
  // exactly what they give without it, which is what they work out where it is null.
  virtual std::shared_ptr<const PreparedTerm> prepare(const ProblemSetting& /*setting*/) const {
    return nullptr;
  }
  // The unweighted value of every candidate in a block (one SIMD lane each) into
  // `values` (block.lanes of them); false if the term has no lane version, the default,
  // and then each candidate is evaluated by value(). A lane version must give value()'s
  // bits in every lane on every dispatch target (lane_math.hpp says how).
  virtual bool value_lanes(const LaneCostContext& /*context*/, double* /*values*/) const {
    return false;
  }
  virtual bool differentiable() const { return false; }
  virtual Dual value_dual(const DualCostContext<Dual>& context) const;
  virtual Dual2 value_dual(const DualCostContext<Dual2>& context) const;
};

}  // namespace skein
