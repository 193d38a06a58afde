#pragma once
// Dynamics: the discrete-time model of one agent, x' = f(x, u, dt).
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "skein/framework/mpc/holding_pattern.hpp"
#include "skein/framework/mpc/lane_block.hpp"
#include "skein/framework/optimization/dual.hpp"

namespace skein {

// What the safety scheme (safety.hpp) needs to know of how fast an agent can change
// course: the fastest its position moves, and the most its velocity can change a second
// (the norm of the velocity's rate, over every state and control within the limits).
struct ReachBound {
  double max_speed_mps = 0.0;
  double max_acceleration_mps2 = 0.0;
  // Whether a step moves the position along the straight chord between its ends (an
  // Euler step, as the fixed wing's); otherwise the path between ticks is the model's
  // own (a double integrator's parabola) and chord_deviation_m bounds it.
  bool steps_on_chords = false;

  // How far apart two trajectories that leave one state at the same tick can be
  // `elapsed_s` later, whatever their controls: each velocity moves at most
  // max_acceleration_mps2 from the shared one, so the positions part by at most
  // max_acceleration_mps2 * elapsed_s^2 (and by less on a discrete model, whose position
  // follows the velocity of each step's start).
  double divergence_m(double elapsed_s) const {
    return max_acceleration_mps2 * elapsed_s * elapsed_s;
  }
  // How far the position may stray from the straight chord between two ticks dt_s
  // apart: 0 on chords; else max_acceleration_mps2 * dt_s^2 / 8, since the offset e from
  // the chord is 0 at both ends and |e''| <= max_acceleration_mps2, so that
  // |e(t)| <= max_acceleration_mps2 t (dt_s - t) / 2.
  double chord_deviation_m(double dt_s) const {
    return steps_on_chords ? 0.0 : max_acceleration_mps2 * dt_s * dt_s / 8.0;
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

  // A whole block of candidates at once (lane_block.hpp): from `start` in every lane,
  // block.steps steps of dt_s on block.controls into block.states. false (the default):
  // the model has no lane version, and each candidate is rolled out by step(). A lane
  // version must give step()'s bits in every lane on every dispatch target.
  virtual bool roll_out_lanes(const Eigen::Ref<const Eigen::VectorXd>& /*start*/,
                              double /*dt_s*/, const LaneBlock& /*block*/) const {
    return false;
  }

  // The safety scheme's tail (safety.hpp): every committed plan ends in it, so that a plan
  // that is never replaced still has a verified future. `holding_control` is the control
  // flown from `state` for one step of dt_s towards the model's holding pattern: the stop
  // at full braking for a vehicle that can stop, a loiter for a fixed wing with a stall
  // speed. `holding_pattern` is the pattern a state is in, where it is in one: rest, or
  // a level circle that the holding control keeps flying (holding_pattern.hpp). nullopt
  // (the defaults): no tail is known, and `safety: verified` refuses the agent.
  virtual std::optional<Eigen::VectorXd> holding_control(
      const Eigen::Ref<const Eigen::VectorXd>& state, double dt_s) const;
  virtual std::optional<HoldingPattern> holding_pattern(
      const Eigen::Ref<const Eigen::VectorXd>& state, double dt_s) const;
  // The state `ticks` steps of dt_s after `state`, which is in a moving holding pattern,
  // flying the holding control: by default stepped one by one; a model may give it in
  // closed form. Neighbours' predictions read it from plans that have long been holding.
  virtual Eigen::VectorXd holding_state(const Eigen::Ref<const Eigen::VectorXd>& state,
                                        long ticks, double dt_s) const;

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
