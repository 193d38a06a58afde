#include "skein/framework/mpc/dynamics.hpp"

#include "skein/framework/error.hpp"

namespace skein {

void Dynamics::step_dual(const VectorX<Dual>&, const VectorX<Dual>&, double, VectorX<Dual>&) const {
  throw Error("these dynamics offer no derivatives (differentiable() is false)");
}

void Dynamics::step_dual(const VectorX<Dual2>&, const VectorX<Dual2>&, double,
                         VectorX<Dual2>&) const {
  throw Error("these dynamics offer no derivatives (differentiable() is false)");
}

std::optional<Eigen::VectorXd> Dynamics::holding_control(const Eigen::Ref<const Eigen::VectorXd>&,
                                                         double) const {
  return std::nullopt;
}

std::optional<HoldingPattern> Dynamics::holding_pattern(const Eigen::Ref<const Eigen::VectorXd>&,
                                                        double) const {
  return std::nullopt;
}

Eigen::VectorXd Dynamics::holding_state(const Eigen::Ref<const Eigen::VectorXd>& state, long ticks,
                                        double dt_s) const {
  Eigen::VectorXd now = state;
  Eigen::VectorXd next(state.size());
  for (long t = 0; t < ticks; ++t) {
    const auto control = holding_control(now, dt_s);
    SKEIN_ASSERT(control.has_value(), "a model in a holding pattern has a holding control");
    step(now, *control, dt_s, next);
    now.swap(next);
  }
  return now;
}

std::optional<double> Dynamics::travel_bound_m(const Eigen::Ref<const Eigen::VectorXd>&, int,
                                               double) const {
  return std::nullopt;
}

std::optional<ReachBound> Dynamics::reach_bound() const { return std::nullopt; }

}  // namespace skein
