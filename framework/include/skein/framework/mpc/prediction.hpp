#pragma once
// Prediction: the states an agent expects over its horizon, as it broadcasts them.
#include <type_traits>

#include <Eigen/Core>

#include "skein/framework/mpc/control_sequence.hpp"
#include "skein/framework/mpc/dynamics.hpp"

namespace skein {

struct Prediction {
  double start_time_s = 0.0;  // time of column 0
  double dt_s = 0.0;          // time between columns
  Eigen::MatrixXd states;     // n x (count); column q is the state at start + q * dt
  ControlSequence controls;   // the count - 1 controls that produced them
  // What the sender is doing, for neighbours that act on it (a mission's phase, so that
  // a decision one vehicle took spreads to the others); plugin-defined, 0 by default.
  int mode = 0;

  int count() const { return static_cast<int>(states.cols()); }

  // The `count` states starting at time `time_s` (which must fall on a column), every
  // `stride`-th column; throws Error if the prediction does not cover them.
  Eigen::MatrixXd window(double time_s, int count, int stride = 1) const;
};

// A prediction's fields, once for both directions of the wire codecs
// (skein/framework/wire.hpp): sent to another process, or carried by a moving
// controller's state.
template <class Io, class P>
requires std::is_same_v<std::remove_const_t<P>, Prediction>
void transfer(Io& io, P& prediction) {
  io(prediction.start_time_s);
  io(prediction.dt_s);
  io(prediction.mode);
  io(prediction.states);
  if constexpr (std::is_const_v<P>) {
    io(prediction.controls.values());
  } else {
    Eigen::MatrixXd controls;
    io(controls);
    prediction.controls = ControlSequence(std::move(controls));
  }
}

// Roll `controls` out from `initial_state`: controls.steps() + 1 states.
Prediction rollout(const Dynamics& dynamics, const Eigen::Ref<const Eigen::VectorXd>& initial_state,
                   const ControlSequence& controls, double dt_s, double start_time_s);

// The allocation-free form for hot paths: `states` must be n x (N + 1); `controls` is
// m x N (a view of a solver's decision vector).
void rollout_into(const Dynamics& dynamics, const Eigen::Ref<const Eigen::VectorXd>& initial_state,
                  const Eigen::Ref<const Eigen::MatrixXd>& controls, double dt_s,
                  Eigen::Ref<Eigen::MatrixXd> states);

// Extend a prediction by one step, holding its last control: what a step-(k-1)
// prediction needs to cover step k+N-1 at step k (SPEC section 3, a reading).
Prediction extend_held(const Dynamics& dynamics, const Prediction& prediction);

}  // namespace skein
