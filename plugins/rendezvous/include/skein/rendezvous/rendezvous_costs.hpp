#pragma once
// The rendezvous cost terms. Positions are (x, y); q runs over the horizon.
//   rendezvous.terminal        ||p(k+N) - g||^2
//   rendezvous.terminal_speed  ||v(k+N)||^2                         (arrive at rest)
//   rendezvous.tracking        sum_{q=1..N} ||p(k+q) - g||^2
//   rendezvous.effort          sum_{q=0..N-1} ||u(k+q)||^2
//   rendezvous.consistency     sum_{q=1..N} ||p(k+q|k) - p(k+q|k-1)||^2: stay close to
//                              the plan the neighbours were told at k-1, so that their
//                              assumptions hold (a compatibility term as in Dunbar &
//                              Murray's DMPC); zero before the first decision
//   rendezvous.collision       sum_{q=1..N} sum_j max(0, r_a - d_ij(q))^2, with d_ij(q)
//                              the closest approach to neighbour j's step-(k-1)
//                              prediction during the interval (q-1, q], both moving
//                              linearly in between, and r_a the activation distance.
//                              Sampled distances alone let fast agents pass through
//                              each other between samples.
#include <Eigen/Core>

#include "skein/framework/cost_term.hpp"

namespace skein::rendezvous {

class TerminalTerm final : public CostTerm {
 public:
  explicit TerminalTerm(Eigen::Vector2d goal_m) : goal_m_(goal_m) {}
  std::string name() const override { return "rendezvous.terminal"; }
  std::string description() const override { return "squared distance to the goal at k+N"; }
  double value(const CostContext& context) const override;

 private:
  Eigen::Vector2d goal_m_;
};

class TerminalSpeedTerm final : public CostTerm {
 public:
  std::string name() const override { return "rendezvous.terminal_speed"; }
  std::string description() const override { return "squared speed at k+N"; }
  double value(const CostContext& context) const override;
};

class TrackingTerm final : public CostTerm {
 public:
  explicit TrackingTerm(Eigen::Vector2d goal_m) : goal_m_(goal_m) {}
  std::string name() const override { return "rendezvous.tracking"; }
  std::string description() const override {
    return "sum over the horizon of the squared distance to the goal";
  }
  double value(const CostContext& context) const override;

 private:
  Eigen::Vector2d goal_m_;
};

class EffortTerm final : public CostTerm {
 public:
  std::string name() const override { return "rendezvous.effort"; }
  std::string description() const override { return "sum of squared accelerations"; }
  double value(const CostContext& context) const override;
};

class ConsistencyTerm final : public CostTerm {
 public:
  std::string name() const override { return "rendezvous.consistency"; }
  std::string description() const override {
    return "squared deviation from the agent's own step-(k-1) prediction";
  }
  double value(const CostContext& context) const override;
};

// Smallest |offset| while the offset between two agents moves linearly from
// offset_start to offset_end.
double closest_approach_m(const Eigen::Vector2d& offset_start, const Eigen::Vector2d& offset_end);

class CollisionTerm final : public CostTerm {
 public:
  explicit CollisionTerm(double activation_distance_m)
      : activation_distance_m_(activation_distance_m) {}
  std::string name() const override { return "rendezvous.collision"; }
  std::string description() const override {
    return "squared intrusion into the activation distance of neighbours' predictions";
  }
  double value(const CostContext& context) const override;

 private:
  double activation_distance_m_;
};

}  // namespace skein::rendezvous
