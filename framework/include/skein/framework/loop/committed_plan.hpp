#pragma once
// CommittedPlan: what an agent will fly from a tick on if it never replans again, tick
// by tick: its plan's controls, each held for its step, then its dynamics' tail
// (Dynamics::holding_control) until it settles in its holding pattern (at rest, or a
// fixed wing's loiter circle), and that pattern for ever.
//
// The safety scheme (safety.hpp) verifies committed plans against each other and the
// DMPC loop flies them with the same arithmetic (Dynamics::step at the base period from
// the same state), so that the positions verified are the positions flown; in a moving
// holding pattern the positions are the pattern's closed form, which the flown steps
// meet to rounding (about 1e-12 m a tick). Because the plan ends in a pattern that can
// be held for ever, it has a verified future however long it is never replaced.
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "skein/framework/mpc/dynamics.hpp"
#include "skein/framework/mpc/holding_pattern.hpp"

namespace skein {

// The most ticks a tail may take to settle; a longer one (hours of braking at the base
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
  // out from `state` at `start_tick` with the base period, then the tail. An empty plan
  // is the tail alone. Throws InputError if the dynamics have no tail, or do not settle
  // within max_stop_ticks.
  static CommittedPlan build(std::shared_ptr<const Dynamics> dynamics, const Eigen::VectorXd& state,
                             int start_tick, const Eigen::VectorXd& plan, int ticks_per_step,
                             double base_period_s);

  bool empty() const { return states_.cols() == 0; }
  int start_tick() const { return start_tick_; }
  // The first tick in the holding pattern, from which nothing changes but the pattern's
  // own turning.
  int settled_tick() const { return start_tick_ + static_cast<int>(states_.cols()) - 1; }
  // The holding pattern as it is at `tick` >= settled_tick().
  HoldingPattern holding_at(int tick) const { return holding_.advanced(tick - settled_tick()); }
  // The planned position at `tick` >= start_tick(); past settled_tick(), the pattern's.
  Eigen::Vector3d position_at(int tick) const {
    if (tick > settled_tick() && holding_.moving()) return holding_.position_m(tick - settled_tick());
    return positions_m_.col(column(tick));
  }
  // How far the path between two ticks may stray from the chord joining them
  // (ReachBound::chord_deviation_m; 0 for a model that steps on chords).
  double chord_deviation_m() const { return chord_deviation_m_; }
  // A sphere that holds every planned position, the pattern included: a pair whose
  // spheres are far apart needs no tick-by-tick check.
  const BoundingSphere& bound() const { return bound_; }
  // The planned state at `tick`; past settled_tick(), the pattern's (at rest, the rest
  // state: a model may still level its attitude at rest, which moves nothing).
  Eigen::VectorXd state_at(int tick) const;
  // The control to fly from `tick` (start_tick() <= tick < settled_tick()); nullopt once
  // settled, where the loop applies the holding control to the actual state.
  std::optional<Eigen::VectorXd> control_at(int tick) const;
  // The plan as a controller sees it from `tick`: `steps` controls, the one flown at
  // the start of each step of `ticks_per_step` ticks (the tail's where the plan ended,
  // the holding control once settled: zero at rest), flat; for warm starts after the
  // plan was kept.
  Eigen::VectorXd plan_from(int tick, int steps, int ticks_per_step) const;

 private:
  int column(int tick) const;

  int start_tick_ = 0;
  std::shared_ptr<const Dynamics> dynamics_;  // for states deep in a moving pattern
  double base_period_s_ = 0.0;
  Eigen::MatrixXd states_;       // n x (ticks to settle + 1), column 0 at start_tick_
  Eigen::MatrixXd controls_;     // m x (ticks to settle): control flown from each tick
  Eigen::Matrix3Xd positions_m_;  // of every state
  HoldingPattern holding_;        // from settled_tick()
  Eigen::VectorXd holding_control_;  // once settled (zero at rest)
  double chord_deviation_m_ = 0.0;
  BoundingSphere bound_;
};

}  // namespace skein
