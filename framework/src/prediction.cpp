#include "skein/framework/mpc/prediction.hpp"

#include <cmath>
#include <string>

#include "skein/framework/error.hpp"

namespace skein {

Eigen::MatrixXd Prediction::window(double time_s, int window_count, int stride) const {
  SKEIN_ASSERT(stride >= 1 && window_count >= 1, "a window needs a count and a stride >= 1");
  const double offset_steps = (time_s - start_time_s) / dt_s;
  const long offset = std::lround(offset_steps);
  if (std::abs(offset_steps - static_cast<double>(offset)) > 1e-6 || offset < 0 ||
      offset + static_cast<long>(window_count - 1) * stride >= count()) {
    throw Error("prediction made for t = " + number_text(start_time_s) + " s with " +
                std::to_string(count()) + " states every " + number_text(dt_s) +
                " s does not cover " + std::to_string(window_count) + " states every " +
                number_text(stride * dt_s) + " s from t = " + number_text(time_s) + " s");
  }
  return states(Eigen::all, Eigen::seqN(offset, window_count, stride));
}

void rollout_into(const Dynamics& dynamics, const Eigen::Ref<const Eigen::VectorXd>& initial_state,
                  const Eigen::Ref<const Eigen::MatrixXd>& controls, double dt_s,
                  Eigen::Ref<Eigen::MatrixXd> states) {
  SKEIN_ASSERT(states.cols() == controls.cols() + 1, "rollout needs N + 1 state columns");
  states.col(0) = initial_state;
  for (Eigen::Index q = 0; q < controls.cols(); ++q) {
    dynamics.step(states.col(q), controls.col(q), dt_s, states.col(q + 1));
  }
}

Prediction rollout(const Dynamics& dynamics, const Eigen::Ref<const Eigen::VectorXd>& initial_state,
                   const ControlSequence& controls, double dt_s, double start_time_s) {
  Prediction prediction;
  prediction.start_time_s = start_time_s;
  prediction.dt_s = dt_s;
  prediction.controls = controls;
  prediction.states.resize(dynamics.state_dim(), controls.steps() + 1);
  rollout_into(dynamics, initial_state, controls.values(), dt_s, prediction.states);
  return prediction;
}

Prediction extend_held(const Dynamics& dynamics, const Prediction& prediction) {
  SKEIN_ASSERT(prediction.controls.steps() >= 1, "cannot extend a prediction with no controls");
  const int n = prediction.controls.steps();
  Eigen::MatrixXd controls(prediction.controls.control_dim(), n + 1);
  controls.leftCols(n) = prediction.controls.values();
  controls.col(n) = prediction.controls.values().col(n - 1);
  return rollout(dynamics, prediction.states.col(0), ControlSequence(std::move(controls)),
                 prediction.dt_s, prediction.start_time_s);
}

}  // namespace skein
