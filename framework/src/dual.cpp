#include "skein/framework/optimization/dual.hpp"

namespace skein {

VectorX<Dual> dual_variables(const Eigen::Ref<const Eigen::VectorXd>& x) {
  const Eigen::Index n = x.size();
  VectorX<Dual> out(n);
  for (Eigen::Index i = 0; i < n; ++i) out[i] = Dual(x[i], Eigen::VectorXd::Unit(n, i));
  return out;
}

VectorX<Dual2> dual2_variables(const Eigen::Ref<const Eigen::VectorXd>& x) {
  const Eigen::Index n = x.size();
  VectorX<Dual2> out(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    VectorX<Dual> derivatives(n);
    for (Eigen::Index j = 0; j < n; ++j) {
      derivatives[j] = Dual(i == j ? 1.0 : 0.0, Eigen::VectorXd::Zero(n));
    }
    out[i] = Dual2(Dual(x[i], Eigen::VectorXd::Unit(n, i)), derivatives);
  }
  return out;
}

void extract_gradient(const Dual& y, Eigen::Index n, Eigen::Ref<Eigen::VectorXd> gradient) {
  // A result that does not depend on the decision has no derivatives at all.
  if (y.derivatives().size() == n) {
    gradient = y.derivatives();
  } else {
    gradient.setZero();
  }
}

void extract_hessian(const Dual2& y, Eigen::Index n, Eigen::Ref<Eigen::VectorXd> gradient,
                     Eigen::Ref<Eigen::MatrixXd> hessian) {
  extract_gradient(y.value(), n, gradient);
  hessian.setZero();
  if (y.derivatives().size() != n) return;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::VectorXd& row = y.derivatives()[i].derivatives();
    if (row.size() == n) hessian.row(i) = row.transpose();
  }
  // Forward over forward gives each mixed partial twice; average out rounding.
  hessian = (0.5 * (hessian + hessian.transpose())).eval();
}

void extract_jacobian(const VectorX<Dual>& ys, Eigen::Index n, Eigen::Ref<Eigen::VectorXd> values,
                      Eigen::Ref<Eigen::MatrixXd> jacobian) {
  Eigen::VectorXd row(n);
  for (Eigen::Index c = 0; c < ys.size(); ++c) {
    values[c] = ys[c].value();
    extract_gradient(ys[c], n, row);
    jacobian.row(c) = row.transpose();
  }
}

void extract_weighted_hessian(const VectorX<Dual2>& ys,
                              const Eigen::Ref<const Eigen::VectorXd>& weights, Eigen::Index n,
                              Eigen::Ref<Eigen::MatrixXd> hessian) {
  if (ys.size() == 0) {
    hessian.setZero();
    return;
  }
  Dual2 weighted = constant_like(ys[0], 0.0);
  for (Eigen::Index c = 0; c < ys.size(); ++c) weighted += weights[c] * ys[c];
  Eigen::VectorXd gradient(n);
  extract_hessian(weighted, n, gradient, hessian);
}

}  // namespace skein
