#include "skein/framework/mpc/control_sequence.hpp"

#include "skein/framework/mpc/dynamics.hpp"
#include "skein/framework/error.hpp"

namespace skein {

Eigen::VectorXd Dynamics::neutral_control() const {
  return Eigen::VectorXd::Zero(control_dim()).cwiseMax(control_lower()).cwiseMin(control_upper());
}

ControlSequence::ControlSequence(int control_dim, int steps)
    : values_(Eigen::MatrixXd::Zero(control_dim, steps)) {}

ControlSequence::ControlSequence(Eigen::MatrixXd values) : values_(std::move(values)) {}

ControlSequence ControlSequence::from_flat(const Eigen::Ref<const Eigen::VectorXd>& flat,
                                           int control_dim) {
  SKEIN_ASSERT(control_dim > 0 && flat.size() % control_dim == 0,
               "flat control vector length must be a multiple of the control dimension");
  const auto steps = flat.size() / control_dim;
  return ControlSequence(Eigen::Map<const Eigen::MatrixXd>(flat.data(), control_dim, steps));
}

Eigen::VectorXd ControlSequence::flat() const {
  return Eigen::Map<const Eigen::VectorXd>(values_.data(), values_.size());
}

ControlSequence ControlSequence::shifted() const {
  Eigen::MatrixXd next(values_.rows(), values_.cols());
  if (values_.cols() == 0) return ControlSequence(next);
  const auto n = values_.cols();
  next.leftCols(n - 1) = values_.rightCols(n - 1);
  next.col(n - 1) = values_.col(n - 1);
  return ControlSequence(std::move(next));
}

Eigen::VectorXd shift_held(const Eigen::Ref<const Eigen::VectorXd>& flat, int control_dim) {
  return ControlSequence::from_flat(flat, control_dim).shifted().flat();
}

}  // namespace skein
