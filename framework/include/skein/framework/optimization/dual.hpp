#pragma once
// Dual numbers for exact derivatives, from Eigen's AutoDiff module (forward mode).
//
//   Dual   carries a value and its gradient with respect to the decision vector;
//   Dual2  carries a Dual and the gradient of that Dual: value, gradient and Hessian.
//
// Dynamics and cost terms that offer derivatives write their arithmetic once, as a
// template on the scalar, and are instantiated for double, Dual and Dual2
// (differentiable_dynamics.hpp, differentiable_term.hpp). Gradient backends then get
// exact first and second derivatives, never finite differences.
#include <algorithm>
#include <cmath>
#include <type_traits>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

namespace skein {

using Dual = Eigen::AutoDiffScalar<Eigen::VectorXd>;
using Dual2 = Eigen::AutoDiffScalar<Eigen::Matrix<Dual, Eigen::Dynamic, 1>>;

}  // namespace skein

// Eigen lets vectors of Dual mix with double, but for the nested Dual2 only with Dual;
// the scalar operators with double exist, so vectors may mix too.
namespace Eigen {
template <typename BinaryOp>
struct ScalarBinaryOpTraits<skein::Dual2, double, BinaryOp> {
  using ReturnType = skein::Dual2;
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<double, skein::Dual2, BinaryOp> {
  using ReturnType = skein::Dual2;
};
}  // namespace Eigen

namespace skein {

template <class T>
using VectorX = Eigen::Matrix<T, Eigen::Dynamic, 1>;
template <class T>
using MatrixX = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;

// The plain value of a scalar at any level, for branches (limits, wrap-around,
// activation thresholds): a branch picks a piece, the piece is differentiated.
inline double value_of(double x) { return x; }
inline double value_of(const Dual& x) { return x.value(); }
inline double value_of(const Dual2& x) { return x.value().value(); }

// A constant with derivatives of the same size as `like`, all zero. Eigen resizes
// empty derivative vectors on the fly, but not reliably for nested duals, so skein
// never makes an empty one.
inline double constant_like(double, double value) { return value; }
inline Dual constant_like(const Dual& like, double value) {
  return Dual(value, Eigen::VectorXd::Zero(like.derivatives().size()));
}
inline Dual2 constant_like(const Dual2& like, double value) {
  const Eigen::Index n = like.derivatives().size();
  VectorX<Dual> derivatives(n);
  for (Eigen::Index i = 0; i < n; ++i) derivatives[i] = constant_like(like.value(), 0.0);
  return Dual2(constant_like(like.value(), value), derivatives);
}

// A constant on the scalar of a term's context (CostContext or DualCostContext), with
// derivatives of the decision's size, all zero. Start a sum in a template term with
//
//   typename Context::Scalar sum = skein::zero(c);
//
// The natural `typename Context::Scalar sum = 0.0;` cannot compile for Dual2: Eigen's
// nested AutoDiffScalar converts only from its inner Dual, and C++ allows one
// user-defined conversion, not double -> Dual -> Dual2. (For Dual it compiles but starts
// with no derivatives at all, which Eigen patches up on the first addition only.)
template <class Context>
typename Context::Scalar constant(const Context& context, double value) {
  if constexpr (std::is_same_v<typename Context::Scalar, double>) {
    return value;
  } else {
    // The controls are the decision variables, so every entry carries a full-size
    // derivative; column 0 of the states is x(k) and may carry none.
    return constant_like(context.controls(0, 0), value);
  }
}
template <class Context>
typename Context::Scalar zero(const Context& context) {
  return constant(context, 0.0);
}

// x limited to [lower, upper]; outside, a constant (zero derivative). The double case
// is std::clamp exactly.
// (Overloads, not a template: Eigen's AutoDiff arithmetic yields expression types,
// which convert to Dual or Dual2 here.)
inline double clamp_to(double x, double lower, double upper) { return std::clamp(x, lower, upper); }
inline Dual clamp_to(const Dual& x, double lower, double upper) {
  if (x.value() < lower) return constant_like(x, lower);
  if (x.value() > upper) return constant_like(x, upper);
  return x;
}
inline Dual2 clamp_to(const Dual2& x, double lower, double upper) {
  if (value_of(x) < lower) return constant_like(x, lower);
  if (value_of(x) > upper) return constant_like(x, upper);
  return x;
}

// ||a - b||^2 and ||a - b|| for a vector expression `a` of any scalar and a plain point
// `b` of the same size (Eigen does not mix scalar types in one expression). The double
// case is Eigen's own, so plain evaluations are unchanged by the dual path.
template <class A, class B>
typename A::Scalar squared_distance(const A& a, const B& b) {
  using T = typename A::Scalar;
  if constexpr (std::is_same_v<T, double>) {
    return (a - b).squaredNorm();
  } else {
    T sum = (a[0] - b[0]) * (a[0] - b[0]);
    for (Eigen::Index i = 1; i < a.size(); ++i) {
      const T d = a[i] - b[i];
      sum += d * d;
    }
    return sum;
  }
}
// On dual numbers the chain rule through sqrt divides by the distance, so at (or within
// rounding of) zero it gives inf * 0 = NaN derivatives, which a gradient backend cannot
// survive (Ipopt's linear solver crashes on them). Below `coincident_distance_m` the
// distance is not differentiable in any useful sense; skein then takes the derivative
// along the first axis, signed as the first component's offset (+ at exactly 0): a
// subgradient (the derivative of |x| at 0 is any unit vector), finite, with a zero
// second derivative. It leaves a gradient backend a direction out of the collision
// penalty's peak; two agents at exactly one point may both take the same one.
inline constexpr double coincident_distance_m = 1e-9;

template <class A, class B>
typename A::Scalar distance(const A& a, const B& b) {
  using T = typename A::Scalar;
  if constexpr (std::is_same_v<T, double>) {
    return (a - b).norm();
  } else {
    using std::sqrt;
    const T squared = squared_distance(a, b);
    if (value_of(squared) > coincident_distance_m * coincident_distance_m) return sqrt(squared);
    T along_first_axis = a[0] - b[0];
    if (value_of(along_first_axis) < 0.0) along_first_axis = -along_first_axis;
    along_first_axis +=
        constant_like(along_first_axis, std::sqrt(value_of(squared)) - value_of(along_first_axis));
    return along_first_axis;
  }
}
// ||v|| for a vector of any scalar, with the same finite derivative at zero.
template <class V>
typename V::Scalar norm_of(const V& v) {
  using T = typename V::Scalar;
  if constexpr (std::is_same_v<T, double>) {
    return v.norm();
  } else {
    return distance(v, Eigen::Matrix<double, V::RowsAtCompileTime, 1>::Zero(v.size()));
  }
}

// The decision vector as independent variables: entry i has unit derivative i.
VectorX<Dual> dual_variables(const Eigen::Ref<const Eigen::VectorXd>& x);
VectorX<Dual2> dual2_variables(const Eigen::Ref<const Eigen::VectorXd>& x);

// Value, gradient (size n) and Hessian (n x n, symmetric) out of a result.
void extract_gradient(const Dual& y, Eigen::Index n, Eigen::Ref<Eigen::VectorXd> gradient);
void extract_hessian(const Dual2& y, Eigen::Index n, Eigen::Ref<Eigen::VectorXd> gradient,
                     Eigen::Ref<Eigen::MatrixXd> hessian);
// For a vector result (constraints): values and the Jacobian, ys.size() x n.
void extract_jacobian(const VectorX<Dual>& ys, Eigen::Index n, Eigen::Ref<Eigen::VectorXd> values,
                      Eigen::Ref<Eigen::MatrixXd> jacobian);
// sum_c weights[c] * (Hessian of ys[c]), n x n; zero for an empty ys.
void extract_weighted_hessian(const VectorX<Dual2>& ys,
                              const Eigen::Ref<const Eigen::VectorXd>& weights, Eigen::Index n,
                              Eigen::Ref<Eigen::MatrixXd> hessian);

}  // namespace skein
