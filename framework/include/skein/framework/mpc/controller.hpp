#pragma once
// Controller: what decides an agent's control. It runs at its own period; the DMPC
// loop holds its control in between. MPC is one controller; guidance laws (assembly,
// cruise) are others, so an agent can switch phases without the loop knowing.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "skein/framework/mpc/cost_term.hpp"
#include "skein/framework/mpc/prediction.hpp"
#include "skein/framework/optimization/solver.hpp"

namespace skein {

namespace wire {
class Writer;
class Reader;
}  // namespace wire

struct ControlInput {
  int agent_id = -1;
  int step = 0;                                 // this controller's step index k
  double time_s = 0.0;                          // time of step k
  Eigen::VectorXd state;                        // x(k)
  // Every neighbour heard this round, in id order (who, its mode word, how old)...
  std::vector<NeighbourWord> heard;
  // ...and the predictions of those that can matter (neighbour_interest()), in id order,
  // aligned with prediction_horizon().
  std::vector<NeighbourPrediction> neighbours;
  std::uint64_t seed = 0;                       // derive_seed(scenario seed, agent, k)
  // The fault model injects a solver failure at this step (fault_model.hpp): the
  // controller treats its solve as failed without running it.
  bool solver_fails = false;
};

struct ControlDecision {
  Eigen::VectorXd control;           // applied, and held until the next decision
  Prediction broadcast;              // what the neighbours will see at step k+1
  std::optional<SolveResult> solve;  // present when an optimiser ran
  bool fell_back = false;            // true when the optimiser failed and the plan is the
                                     // shifted previous one
  // The plan this decision proposes (prediction_horizon().steps controls of its dt,
  // flat), when the optimiser gave a usable answer; the safety scheme (safety.hpp)
  // adopts or refuses it.
  std::optional<Eigen::VectorXd> proposal;
  // What changed for the agent at this decision ("orbit_reached", a phase change), in
  // the run directory's events.csv.
  std::vector<std::string> events;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  virtual double period_s() const = 0;
  // The neighbour predictions this controller wants delivered: N + 1 states every
  // dt_s from the current time. nullopt: it listens to no one.
  virtual std::optional<Horizon> prediction_horizon() const = 0;
  // What the neighbours see before this controller's first decision.
  virtual Prediction initial_broadcast(const Eigen::VectorXd& state, double time_s) const = 0;
  // Which neighbours' predictions decide() will read this round (neighbour_interest.hpp):
  // asked with `input.heard` filled and `input.neighbours` still empty, and the loop
  // then delivers only those predictions. By default every neighbour heard.
  virtual NeighbourInterest neighbour_interest(const ControlInput& /*input*/) const {
    return NeighbourInterest::everyone();
  }
  virtual ControlDecision decide(const ControlInput& input) = 0;

  // Whether decide() proposes plans the safety scheme can verify (an MPC controller);
  // `safety: verified` refuses agents whose controllers do not.
  virtual bool proposes_plans() const { return false; }
  // The safety scheme refused this decision's proposal: the agent goes on flying the
  // plan it had committed to, `kept_plan` as decide() would have proposed it (from
  // `state` at `time_s`). A controller warm-starts its next decision from it.
  virtual void proposal_refused(const Eigen::VectorXd& /*state*/,
                                const Eigen::VectorXd& /*kept_plan*/, double /*time_s*/) {}

  // Moving the agent to another process of a shared run (transport.hpp). Every process
  // builds every agent's controller from the same scenario, but only the owner's copy
  // decides, so only it holds what the controller carries from one decision to the next
  // (a warm start, a phase, whom it follows). When the run's partition moves the agent,
  // the owner writes that state and the new owner reads it into its own copy, and the
  // run goes on exactly as in one process (skein/framework/wire.hpp is the format).
  //
  // `migrates()` true promises that save_state() writes everything decide() and
  // neighbour_interest() read besides their input, and restore_state() reads it back;
  // a controller that keeps nothing returns true and writes nothing. By default a
  // controller does not migrate: its agent stays on the process it started on.
  virtual bool migrates() const { return false; }
  virtual void save_state(wire::Writer& /*out*/) const {}
  virtual void restore_state(wire::Reader& /*in*/) {}
};

}  // namespace skein
