#pragma once
// DifferentiableDynamics: a model written once, as a template on the scalar, gets the
// plain step and both dual-number steps from it, so its derivatives can never drift
// from its values.
//
//   class Cart final : public skein::DifferentiableDynamics<Cart> {
//    public:
//     template <class State, class Control, class Next>
//     void advance(const State& x, const Control& u, double dt_s, Next& next) const;
//     ...
//   };
//
// `advance` sees Eigen vectors of double, Dual or Dual2 (State::Scalar); branches on
// limits use value_of() and constants use constant_like() (dual.hpp).
#include "skein/framework/mpc/dynamics.hpp"

namespace skein {

template <class Model>
class DifferentiableDynamics : public Dynamics {
 public:
  bool differentiable() const final { return true; }

  void step(const Eigen::Ref<const Eigen::VectorXd>& state,
            const Eigen::Ref<const Eigen::VectorXd>& control, double dt_s,
            Eigen::Ref<Eigen::VectorXd> next) const final {
    model().advance(state, control, dt_s, next);
  }
  void step_dual(const VectorX<Dual>& state, const VectorX<Dual>& control, double dt_s,
                 VectorX<Dual>& next) const final {
    model().advance(state, control, dt_s, next);
  }
  void step_dual(const VectorX<Dual2>& state, const VectorX<Dual2>& control, double dt_s,
                 VectorX<Dual2>& next) const final {
    model().advance(state, control, dt_s, next);
  }

 private:
  const Model& model() const { return static_cast<const Model&>(*this); }
};

}  // namespace skein
