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

#include "skein/framework/differentiable_term.hpp"

namespace skein::rendezvous {

class TerminalTerm final : public DifferentiableTerm<TerminalTerm> {
 public:
  explicit TerminalTerm(Eigen::Vector2d goal_m) : goal_m_(goal_m) {}
  std::string name() const override { return "rendezvous.terminal"; }
  std::string description() const override { return "squared distance to the goal at k+N"; }
  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    return squared_distance(c.states.col(c.states.cols() - 1).template head<2>(), goal_m_);
  }

 private:
  Eigen::Vector2d goal_m_;
};

class TerminalSpeedTerm final : public DifferentiableTerm<TerminalSpeedTerm> {
 public:
  std::string name() const override { return "rendezvous.terminal_speed"; }
  std::string description() const override { return "squared speed at k+N"; }
  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    return c.states.col(c.states.cols() - 1).template tail<2>().squaredNorm();
  }
};

class TrackingTerm final : public DifferentiableTerm<TrackingTerm> {
 public:
  explicit TrackingTerm(Eigen::Vector2d goal_m) : goal_m_(goal_m) {}
  std::string name() const override { return "rendezvous.tracking"; }
  std::string description() const override {
    return "sum over the horizon of the squared distance to the goal";
  }
  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    typename Context::Scalar sum = constant_like(c.controls(0, 0), 0.0);
    for (Eigen::Index q = 1; q < c.states.cols(); ++q) {
      sum += squared_distance(c.states.col(q).template head<2>(), goal_m_);
    }
    return sum;
  }

 private:
  Eigen::Vector2d goal_m_;
};

class EffortTerm final : public DifferentiableTerm<EffortTerm> {
 public:
  std::string name() const override { return "rendezvous.effort"; }
  std::string description() const override { return "sum of squared accelerations"; }
  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    return c.controls.squaredNorm();
  }
};

class ConsistencyTerm final : public DifferentiableTerm<ConsistencyTerm> {
 public:
  std::string name() const override { return "rendezvous.consistency"; }
  std::string description() const override {
    return "squared deviation from the agent's own step-(k-1) prediction";
  }
  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    typename Context::Scalar sum = constant_like(c.controls(0, 0), 0.0);
    if (c.own_previous_states == nullptr) return sum;
    const Eigen::MatrixXd& previous = *c.own_previous_states;
    for (Eigen::Index q = 1; q < c.states.cols(); ++q) {
      sum += squared_distance(c.states.col(q).template head<2>(), previous.col(q).head<2>());
    }
    return sum;
  }
};

// Smallest |offset| while the offset between two agents moves linearly from
// offset_start to offset_end; on any scalar.
template <class T>
T closest_approach_m(const Eigen::Matrix<T, 2, 1>& offset_start,
                     const Eigen::Matrix<T, 2, 1>& offset_end) {
  const Eigen::Matrix<T, 2, 1> change = offset_end - offset_start;
  const T length_squared = change.squaredNorm();
  // Dividing by a squared length near zero would square it again on dual numbers and
  // overflow; an offset that barely changes is as close at the start as anywhere.
  if (!(value_of(length_squared) > coincident_distance_m * coincident_distance_m)) {
    return norm_of(offset_start);
  }
  const T unclamped = -offset_start.dot(change) / length_squared;
  const T tau = clamp_to(unclamped, 0.0, 1.0);
  return norm_of(Eigen::Matrix<T, 2, 1>(offset_start + tau * change));
}
inline double closest_approach_m(const Eigen::Vector2d& offset_start,
                                 const Eigen::Vector2d& offset_end) {
  return closest_approach_m<double>(offset_start, offset_end);
}

class CollisionTerm final : public DifferentiableTerm<CollisionTerm> {
 public:
  explicit CollisionTerm(double activation_distance_m)
      : activation_distance_m_(activation_distance_m) {}
  std::string name() const override { return "rendezvous.collision"; }
  std::string description() const override {
    return "squared intrusion into the activation distance of neighbours' predictions";
  }
  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    using T = typename Context::Scalar;
    using Offset = Eigen::Matrix<T, 2, 1>;
    T sum = constant_like(c.controls(0, 0), 0.0);
    for (const auto& neighbour : c.neighbours) {
      const auto& other = neighbour.positions_m;
      for (Eigen::Index q = 1; q < c.states.cols(); ++q) {
        const Offset before(c.states(0, q - 1) - other(0, q - 1),
                            c.states(1, q - 1) - other(1, q - 1));
        const Offset after(c.states(0, q) - other(0, q), c.states(1, q) - other(1, q));
        const T d = closest_approach_m<T>(before, after);
        if (value_of(d) < activation_distance_m_) {
          const T intrusion = activation_distance_m_ - d;
          sum += intrusion * intrusion;
        }
      }
    }
    return sum;
  }

 private:
  double activation_distance_m_;
};

}  // namespace skein::rendezvous
