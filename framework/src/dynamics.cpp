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

std::optional<Eigen::VectorXd> Dynamics::stopping_control(const Eigen::Ref<const Eigen::VectorXd>&,
                                                          double) const {
  return std::nullopt;
}

bool Dynamics::at_rest(const Eigen::Ref<const Eigen::VectorXd>&) const { return false; }

std::optional<double> Dynamics::travel_bound_m(const Eigen::Ref<const Eigen::VectorXd>&, int,
                                               double) const {
  return std::nullopt;
}

std::optional<ReachBound> Dynamics::reach_bound() const { return std::nullopt; }

}  // namespace skein
