#pragma once
// The unicycle formation's cost terms, each written once as a template on the context
// (skein::DifferentiableTerm): the same code gives the value for the evolutionary
// solvers and exact gradients and Hessians for the gradient ones. p(k+q) is a robot's
// planned (x, y); q runs over the horizon, t_k is the time of the decision.
//
//   unicycle.slot        sum_{q=1..N} |p(k+q) - slot(t_k + q dt)|^2, the slot moving
//                        with the reference point (formation_config.hpp)
//   unicycle.separation  sum_j sum_{q=1..N} max(0, r_a - d_j(q))^2, d_j(q) the closest
//                        approach to neighbour j's step-(k-1) prediction during the
//                        interval (q-1, q], both moving linearly in between (sampled
//                        distances alone let robots pass through each other between
//                        samples); r_a the activation distance
//   unicycle.effort      sum_{q=0..N-1} |u(k+q)|^2 (speed and turn rate)
#include <Eigen/Core>
#include <skein/framework/differentiable_term.hpp>

namespace unicycle {

class SlotTerm final : public skein::DifferentiableTerm<SlotTerm> {
 public:
  SlotTerm(Eigen::Vector2d slot_at_zero_m, Eigen::Vector2d velocity_mps)
      : slot_at_zero_m_(slot_at_zero_m), velocity_mps_(velocity_mps) {}
  std::string name() const override { return "unicycle.slot"; }
  std::string description() const override {
    return "sum over the horizon of the squared distance to the own slot around the moving "
           "reference";
  }
  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    // Not `= 0.0`: a dual number's zero needs its derivative vector's size.
    typename Context::Scalar sum = skein::constant_like(c.controls(0, 0), 0.0);
    for (Eigen::Index q = 1; q < c.states.cols(); ++q) {
      const double time_s = c.time_s + static_cast<double>(q) * c.horizon.dt_s;
      const Eigen::Vector2d slot_m = slot_at_zero_m_ + velocity_mps_ * time_s;
      sum += skein::squared_distance(c.states.col(q).template head<2>(), slot_m);
    }
    return sum;
  }

 private:
  Eigen::Vector2d slot_at_zero_m_;
  Eigen::Vector2d velocity_mps_;
};

// Smallest |offset| while the offset between two robots moves linearly from `start` to
// `end`; on any scalar.
template <class T>
T closest_approach_m(const Eigen::Matrix<T, 2, 1>& start, const Eigen::Matrix<T, 2, 1>& end) {
  const Eigen::Matrix<T, 2, 1> change = end - start;
  const T length_squared = change.squaredNorm();
  // An offset that barely changes is as close at the start as anywhere; dividing by its
  // squared length would overflow the dual numbers' derivatives.
  if (!(skein::value_of(length_squared) >
        skein::coincident_distance_m * skein::coincident_distance_m)) {
    return skein::norm_of(start);
  }
  const T along = skein::clamp_to(T(-start.dot(change) / length_squared), 0.0, 1.0);
  return skein::norm_of(Eigen::Matrix<T, 2, 1>(start + along * change));
}

class SeparationTerm final : public skein::DifferentiableTerm<SeparationTerm> {
 public:
  explicit SeparationTerm(double activation_distance_m)
      : activation_distance_m_(activation_distance_m) {}
  std::string name() const override { return "unicycle.separation"; }
  std::string description() const override {
    return "squared intrusion into the activation distance of the neighbours' predictions, "
           "closest approach within each interval";
  }
  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    using T = typename Context::Scalar;
    using Offset = Eigen::Matrix<T, 2, 1>;
    T sum = skein::constant_like(c.controls(0, 0), 0.0);
    for (const auto& neighbour : c.neighbours) {
      const Eigen::Matrix3Xd& other = neighbour.positions_m;
      for (Eigen::Index q = 1; q < c.states.cols(); ++q) {
        const Offset before(c.states(0, q - 1) - other(0, q - 1),
                            c.states(1, q - 1) - other(1, q - 1));
        const Offset after(c.states(0, q) - other(0, q), c.states(1, q) - other(1, q));
        const T distance = closest_approach_m<T>(before, after);
        if (skein::value_of(distance) < activation_distance_m_) {
          const T intrusion = activation_distance_m_ - distance;
          sum += intrusion * intrusion;
        }
      }
    }
    return sum;
  }

 private:
  double activation_distance_m_;
};

class EffortTerm final : public skein::DifferentiableTerm<EffortTerm> {
 public:
  std::string name() const override { return "unicycle.effort"; }
  std::string description() const override {
    return "sum of squared speeds and turn rates over the plan";
  }
  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    return c.controls.squaredNorm();
  }
};

}  // namespace unicycle
