#pragma once
// Test functions with known minima, for checking a solver and for timing one: written
// once for any scalar (double, or the dual numbers of dual.hpp for exact derivatives),
// so that the tests and the benchmarks minimise the very same function.
#include <Eigen/Core>

#include "skein/framework/optimization/dual.hpp"

namespace skein {

// Rosenbrock's function, sum over i of 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2: a curved
// valley whose minimum is 0 at (1, ..., 1).
struct RosenbrockFunction {
  template <class Vector>
  typename Vector::Scalar operator()(const Vector& x) const {
    using T = typename Vector::Scalar;
    T sum = constant_like(x[0], 0.0);
    for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
      const T a = x[i + 1] - x[i] * x[i];
      const T b = 1.0 - x[i];
      sum += 100.0 * a * a + b * b;
    }
    return sum;
  }
};

}  // namespace skein
