#pragma once
// CommittedPlan: what an agent will fly from a tick on if it never replans again, tick
// by tick: its plan's controls, each held for its step, then its dynamics' stop until
// it is at rest (Dynamics::stopping_control), and at rest from there on.
//
// The safety scheme (safety.hpp) verifies committed plans against each other and the
// DMPC loop flies them with the same arithmetic (Dynamics::step at the base period from
// the same state), so that the positions verified are the positions flown. Because the
// plan ends at rest, it has a verified future however long it is never replaced.
#include <optional>
#include <string>

#include <Eigen/Core>

#include "skein/framework/mpc/dynamics.hpp"

namespace skein {

// The most ticks a stop may take; a stop longer than this (hours of braking at the base
// period) is refused rather than held in memory.
inline constexpr int max_stop_ticks = 100'000;

// A sphere that holds a set of positions: the centre of their bounding box, and the
// largest distance from it (none: the origin, radius 0).
struct BoundingSphere {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};
BoundingSphere bounding_sphere(const Eigen::Matrix3Xd& positions_m);

class CommittedPlan {
 public:
  CommittedPlan() = default;

  // Rolls `plan` (steps of `ticks_per_step` ticks, control_dim() values per step, flat)
  // out from `state` at `start_tick` with the base period, then the stop. An empty plan
  // is the stop alone. Throws InputError if the dynamics cannot stop, or do not come to
  // rest within max_stop_ticks.
  static CommittedPlan build(const Dynamics& dynamics, const Eigen::VectorXd& state, int start_tick,
                             const Eigen::VectorXd& plan, int ticks_per_step, double base_period_s);

  bool empty() const { return states_.cols() == 0; }
  int start_tick() const { return start_tick_; }
  // The first tick at which the agent is at rest.
  int rest_tick() const { return start_tick_ + static_cast<int>(states_.cols()) - 1; }
  // The planned position at `tick` >= start_tick(); past rest_tick(), where it rests.
  Eigen::Vector3d position_at(int tick) const {
    return positions_m_.col(column(tick));
  }
  // A sphere that holds every planned position, rest included: a pair whose spheres
  // are far apart needs no tick-by-tick check.
  const BoundingSphere& bound() const { return bound_; }
  // The planned state at `tick`; past rest_tick(), the rest state (a model may still
  // level its attitude at rest, which moves nothing).
  Eigen::VectorXd state_at(int tick) const { return states_.col(column(tick)); }
  // The control to fly from `tick` (start_tick() <= tick < rest_tick()); nullopt at
  // rest, where the loop applies the stop to the actual state.
  std::optional<Eigen::VectorXd> control_at(int tick) const;
  // The plan as a controller sees it from `tick`: `steps` controls, the one flown at
  // the start of each step of `ticks_per_step` ticks (the stop's where the plan ended,
  // zero at rest), flat; for warm starts after the plan was kept.
  Eigen::VectorXd plan_from(int tick, int steps, int ticks_per_step) const;

 private:
  int column(int tick) const;

  int start_tick_ = 0;
  Eigen::MatrixXd states_;       // n x (ticks to rest + 1), column 0 at start_tick_
  Eigen::MatrixXd controls_;     // m x (ticks to rest): control flown from each tick
  Eigen::Matrix3Xd positions_m_;  // of every state
  BoundingSphere bound_;
};

}  // namespace skein
