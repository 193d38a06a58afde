#pragma once
// The rendezvous cost terms: the core's reusable terms (framework/*_term.hpp) with the
// plugin's names and the double integrator's components. Positions are (x, y), state
// components 0 and 1; velocities components 2 and 3; q runs over the horizon.
//   rendezvous.terminal        ||p(k+N) - g||^2                          (TerminalTerm)
//   rendezvous.terminal_speed  ||v(k+N)||^2, arrive at rest              (TerminalTerm)
//   rendezvous.tracking        sum_{q=1..N} ||p(k+q) - g||^2             (TrackingTerm)
//   rendezvous.effort          sum_{q=0..N-1} ||u(k+q)||^2               (EffortTerm)
//   rendezvous.consistency     sum_{q=1..N} ||p(k+q|k) - p(k+q|k-1)||^2  (ConsistencyTerm)
//   rendezvous.collision       sum_{q=1..N} sum_j max(0, r_a - d_ij(q))^2, d_ij(q) the
//                              closest approach to neighbour j's step-(k-1) prediction
//                              during (q-1, q], r_a the activation distance (SeparationTerm)
#include <Eigen/Core>

#include "skein/framework/mpc/terms/consistency_term.hpp"
#include "skein/framework/mpc/terms/effort_term.hpp"
#include "skein/framework/mpc/terms/separation_term.hpp"
#include "skein/framework/mpc/terms/terminal_term.hpp"
#include "skein/framework/mpc/terms/tracking_term.hpp"

namespace skein::rendezvous {

inline const PositionSelector& planar_position() {
  static const PositionSelector selector{0, 1};
  return selector;
}
inline const PositionSelector& planar_velocity() {
  static const PositionSelector selector{2, 3};
  return selector;
}

class TerminalTerm final : public skein::TerminalTerm {
 public:
  explicit TerminalTerm(const Eigen::Vector2d& goal_m)
      : skein::TerminalTerm("rendezvous.terminal", planar_position(), Reference::fixed(goal_m)) {}
  std::string description() const override { return "squared distance to the goal at k+N"; }
};

class TerminalSpeedTerm final : public skein::TerminalTerm {
 public:
  TerminalSpeedTerm()
      : skein::TerminalTerm("rendezvous.terminal_speed", planar_velocity(),
                            Reference::fixed(Eigen::Vector2d::Zero())) {}
  std::string description() const override { return "squared speed at k+N"; }
};

class TrackingTerm final : public skein::TrackingTerm {
 public:
  explicit TrackingTerm(const Eigen::Vector2d& goal_m)
      : skein::TrackingTerm("rendezvous.tracking", planar_position(), Reference::fixed(goal_m)) {}
  std::string description() const override {
    return "sum over the horizon of the squared distance to the goal";
  }
};

class EffortTerm final : public skein::EffortTerm {
 public:
  EffortTerm() : skein::EffortTerm("rendezvous.effort") {}
  std::string description() const override { return "sum of squared accelerations"; }
};

class ConsistencyTerm final : public skein::ConsistencyTerm {
 public:
  ConsistencyTerm() : skein::ConsistencyTerm("rendezvous.consistency", planar_position()) {}
};

class CollisionTerm final : public skein::SeparationTerm {
 public:
  explicit CollisionTerm(double activation_distance_m)
      : skein::SeparationTerm("rendezvous.collision", planar_position(),
                              {.activation_distance_m = activation_distance_m}) {}
  std::string description() const override {
    return "squared intrusion into the activation distance of neighbours' predictions";
  }
};

}  // namespace skein::rendezvous
