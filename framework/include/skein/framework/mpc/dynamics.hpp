#pragma once
// Dynamics: the discrete-time model of one agent, x' = f(x, u, dt).
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "skein/framework/optimization/dual.hpp"

namespace skein {

// What the safety scheme (safety.hpp) needs to know of how fast an agent can change
// course: the fastest its position moves, and the most its velocity can change a second
// (the norm of the velocity's rate, over every state and control within the limits).
struct ReachBound {
  double max_speed_mps = 0.0;
  double max_acceleration_mps2 = 0.0;

  // How far apart two trajectories that leave one state at the same tick can be
  // `elapsed_s` later, whatever their controls: each velocity moves at most
  // max_acceleration_mps2 from the shared one, so the positions part by at most
  // max_acceleration_mps2 * elapsed_s^2 (and by less on a discrete model, whose position
  // follows the velocity of each step's start).
  double divergence_m(double elapsed_s) const {
    return max_acceleration_mps2 * elapsed_s * elapsed_s;
  }
};

class Dynamics {
 public:
  virtual ~Dynamics() = default;

  virtual int state_dim() const = 0;
  virtual int control_dim() const = 0;
  // Column names with units ("x_m", "speed_mps"); used for recorded CSV headers.
  virtual std::vector<std::string> state_names() const = 0;
  virtual std::vector<std::string> control_names() const = 0;

  // Box bounds on one control; solvers see them tiled over the horizon.
  virtual Eigen::VectorXd control_lower() const = 0;
  virtual Eigen::VectorXd control_upper() const = 0;

  // Advance one period. Writes into `next` so that rollouts allocate nothing; `next`
  // never aliases `state`. Implementations enforce their own state limits.
  virtual void step(const Eigen::Ref<const Eigen::VectorXd>& state,
                    const Eigen::Ref<const Eigen::VectorXd>& control, double dt_s,
                    Eigen::Ref<Eigen::VectorXd> next) const = 0;

  // Position in metres in a common world frame (east, north, up); planar models
  // report up = 0. The network's range model and collision metrics use it.
  virtual Eigen::Vector3d position_m(const Eigen::Ref<const Eigen::VectorXd>& state) const = 0;

  // Exact derivatives: the same step on dual numbers (dual.hpp). Models written once
  // as a template on the scalar get all three steps from DifferentiableDynamics
  // (differentiable_dynamics.hpp); others decline, and gradient backends refuse them.
  virtual bool differentiable() const { return false; }
  virtual void step_dual(const VectorX<Dual>& state, const VectorX<Dual>& control, double dt_s,
                         VectorX<Dual>& next) const;
  virtual void step_dual(const VectorX<Dual2>& state, const VectorX<Dual2>& control, double dt_s,
                         VectorX<Dual2>& next) const;

  // The safety scheme's stop (safety.hpp): the control that brings the agent to rest
  // as fast as its limits allow over one step of dt_s from `state`, and whether a state
  // is at rest (stepping it with that control leaves its position where it is). Every
  // committed plan ends in this stop, so that a plan that is never replaced still has
  // a verified future. nullopt: the agent cannot stop (a fixed wing with a stall
  // speed), and `safety: verified` refuses it.
  virtual std::optional<Eigen::VectorXd> stopping_control(
      const Eigen::Ref<const Eigen::VectorXd>& state, double dt_s) const;
  virtual bool at_rest(const Eigen::Ref<const Eigen::VectorXd>& state) const;

  // An upper bound on how far position_m moves from position_m(state) within `steps`
  // steps of dt_s, whatever the controls: the reach of the agent's own plans, which
  // neighbour culling (neighbour_interest.hpp) needs to know which neighbours no plan can
  // come near. nullopt (the default): no bound is known, and the agent is handed every
  // neighbour it hears.
  virtual std::optional<double> travel_bound_m(const Eigen::Ref<const Eigen::VectorXd>& state,
                                               int steps, double dt_s) const;

  // The reach bound (ReachBound above), from the model's limits. nullopt (the default):
  // not known, and `safety: verified` refuses the agent, because it could not bound how
  // far a neighbour's plan may have moved since it was last heard.
  virtual std::optional<ReachBound> reach_bound() const;

  // The control a controller falls back to when it has no plan at all: zero, clamped
  // into the bounds.
  Eigen::VectorXd neutral_control() const;
};

}  // namespace skein
