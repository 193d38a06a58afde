#include "skein/framework/loop/committed_plan.hpp"

#include <algorithm>
#include <vector>

#include "skein/framework/error.hpp"

namespace skein {

BoundingSphere bounding_sphere(const Eigen::Matrix3Xd& positions_m) {
  if (positions_m.cols() == 0) return {};
  const Eigen::Vector3d low = positions_m.rowwise().minCoeff();
  const Eigen::Vector3d high = positions_m.rowwise().maxCoeff();
  BoundingSphere out{0.5 * (low + high), 0.0};
  out.radius_m = (positions_m.colwise() - out.center_m).colwise().norm().maxCoeff();
  return out;
}

CommittedPlan CommittedPlan::build(const Dynamics& dynamics, const Eigen::VectorXd& state,
                                   int start_tick, const Eigen::VectorXd& plan, int ticks_per_step,
                                   double base_period_s) {
  SKEIN_ASSERT(ticks_per_step >= 1, "a plan step lasts at least one tick");
  const int m = dynamics.control_dim();
  SKEIN_ASSERT(plan.size() % m == 0, "a plan holds whole controls");
  const int plan_ticks = static_cast<int>(plan.size() / m) * ticks_per_step;
  std::vector<Eigen::VectorXd> states{state};
  std::vector<Eigen::VectorXd> controls;
  Eigen::VectorXd next(state.size());
  for (int t = 0;; ++t) {
    const Eigen::VectorXd& now = states.back();
    Eigen::VectorXd control;
    if (t < plan_ticks) {
      control = plan.segment((t / ticks_per_step) * m, m);
    } else {
      if (dynamics.at_rest(now)) break;
      if (t - plan_ticks >= max_stop_ticks) {
        throw InputError("the stop after a plan takes more than " +
                         std::to_string(max_stop_ticks) + " ticks; the safety scheme verifies "
                         "plans that end at rest within that");
      }
      auto stop = dynamics.stopping_control(now, base_period_s);
      if (!stop) {
        throw InputError("these dynamics cannot stop (no stopping control), which the "
                         "safety scheme needs");
      }
      control = std::move(*stop);
    }
    dynamics.step(now, control, base_period_s, next);
    controls.push_back(std::move(control));
    states.push_back(next);
  }
  CommittedPlan out;
  out.start_tick_ = start_tick;
  const auto count = static_cast<Eigen::Index>(states.size());
  out.states_.resize(state.size(), count);
  out.positions_m_.resize(3, count);
  for (Eigen::Index q = 0; q < count; ++q) {
    out.states_.col(q) = states[q];
    out.positions_m_.col(q) = dynamics.position_m(states[q]);
  }
  out.bound_ = bounding_sphere(out.positions_m_);
  out.controls_.resize(m, count - 1);
  for (Eigen::Index q = 0; q + 1 < count; ++q) out.controls_.col(q) = controls[q];
  return out;
}

int CommittedPlan::column(int tick) const {
  SKEIN_ASSERT(tick >= start_tick_ && !empty(), "a committed plan starts at its start tick");
  return std::min(tick - start_tick_, static_cast<int>(states_.cols()) - 1);
}

std::optional<Eigen::VectorXd> CommittedPlan::control_at(int tick) const {
  const int q = column(tick);
  if (q >= controls_.cols()) return std::nullopt;
  return Eigen::VectorXd(controls_.col(q));
}

Eigen::VectorXd CommittedPlan::plan_from(int tick, int steps, int ticks_per_step) const {
  const Eigen::Index m = controls_.rows();
  Eigen::VectorXd out = Eigen::VectorXd::Zero(m * steps);
  for (int s = 0; s < steps; ++s) {
    const int q = std::max(0, tick - start_tick_) + s * ticks_per_step;
    if (q < controls_.cols()) out.segment(s * m, m) = controls_.col(q);
  }
  return out;
}

}  // namespace skein
