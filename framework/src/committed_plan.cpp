#include "skein/framework/loop/committed_plan.hpp"

#include <algorithm>
#include <utility>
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

CommittedPlan CommittedPlan::build(std::shared_ptr<const Dynamics> dynamics_ptr,
                                   const Eigen::VectorXd& state, int start_tick,
                                   const Eigen::VectorXd& plan, int ticks_per_step,
                                   double base_period_s) {
  SKEIN_ASSERT(ticks_per_step >= 1, "a plan step lasts at least one tick");
  SKEIN_ASSERT(dynamics_ptr != nullptr, "a committed plan has dynamics");
  const Dynamics& dynamics = *dynamics_ptr;
  const int m = dynamics.control_dim();
  SKEIN_ASSERT(plan.size() % m == 0, "a plan holds whole controls");
  const int plan_ticks = static_cast<int>(plan.size() / m) * ticks_per_step;
  std::vector<Eigen::VectorXd> states{state};
  std::vector<Eigen::VectorXd> controls;
  std::optional<HoldingPattern> holding;
  Eigen::VectorXd next(state.size());
  for (int t = 0;; ++t) {
    const Eigen::VectorXd& now = states.back();
    Eigen::VectorXd control;
    if (t < plan_ticks) {
      control = plan.segment((t / ticks_per_step) * m, m);
    } else {
      holding = dynamics.holding_pattern(now, base_period_s);
      if (holding) break;
      if (t - plan_ticks >= max_stop_ticks) {
        throw InputError("the tail after a plan takes more than " +
                         std::to_string(max_stop_ticks) + " ticks to settle; the safety scheme "
                         "verifies plans that settle (at rest or in a loiter) within that");
      }
      auto tail = dynamics.holding_control(now, base_period_s);
      if (!tail) {
        throw InputError("these dynamics have no tail to end a plan in (no holding control: "
                         "neither a stop nor a loiter), which the safety scheme needs");
      }
      control = std::move(*tail);
    }
    dynamics.step(now, control, base_period_s, next);
    controls.push_back(std::move(control));
    states.push_back(next);
  }
  CommittedPlan out;
  out.start_tick_ = start_tick;
  out.base_period_s_ = base_period_s;
  out.holding_ = *holding;
  out.holding_control_ = Eigen::VectorXd::Zero(m);
  if (out.holding_.moving()) out.holding_control_ = *dynamics.holding_control(states.back(), base_period_s);
  if (const auto reach = dynamics.reach_bound()) {
    out.chord_deviation_m_ = reach->chord_deviation_m(base_period_s);
  }
  const auto count = static_cast<Eigen::Index>(states.size());
  out.states_.resize(state.size(), count);
  out.positions_m_.resize(3, count);
  for (Eigen::Index q = 0; q < count; ++q) {
    out.states_.col(q) = states[q];
    out.positions_m_.col(q) = dynamics.position_m(states[q]);
  }
  out.bound_ = bounding_sphere(out.positions_m_);
  if (out.holding_.moving()) {
    // Widen the sphere until it holds the pattern's circle too.
    BoundingSphere& b = out.bound_;
    const double reach_m =
        (out.holding_.centre_m - b.center_m).norm() + out.holding_.radius_m;
    b.radius_m = std::max(b.radius_m, reach_m);
  }
  out.controls_.resize(m, count - 1);
  for (Eigen::Index q = 0; q + 1 < count; ++q) out.controls_.col(q) = controls[q];
  out.dynamics_ = std::move(dynamics_ptr);
  return out;
}

Eigen::VectorXd CommittedPlan::state_at(int tick) const {
  if (tick > settled_tick() && holding_.moving()) {
    return dynamics_->holding_state(states_.col(states_.cols() - 1), tick - settled_tick(),
                                    base_period_s_);
  }
  return states_.col(column(tick));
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
    out.segment(s * m, m) = q < controls_.cols() ? Eigen::VectorXd(controls_.col(q)) : holding_control_;
  }
  return out;
}

}  // namespace skein
