#pragma once
// LocalProblem: what a solver sees — minimise f(z) over a box lower <= z <= upper.
//
// For an MPC agent z is its flat control sequence (see control_sequence.hpp), but
// solvers know nothing of that: test functions and user problems implement the same
// interface (function_problem.hpp).
#include <string>

#include <Eigen/Core>

namespace skein {

class LocalProblem {
 public:
  virtual ~LocalProblem() = default;

  virtual int dimension() const = 0;
  virtual const Eigen::VectorXd& lower_bounds() const = 0;
  virtual const Eigen::VectorXd& upper_bounds() const = 0;

  // The objective. Must be const and thread-safe; z has dimension() entries.
  virtual double evaluate(const Eigen::Ref<const Eigen::VectorXd>& decision) const = 0;

  // Gradient hook for derivative-based backends. A problem that offers exact
  // derivatives overrides both; the default declines, and a solver that needs a
  // gradient refuses such a problem by name rather than falling back silently.
  virtual bool has_gradient() const { return false; }
  virtual double evaluate_with_gradient(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                        Eigen::Ref<Eigen::VectorXd> gradient) const;
  // Second derivatives for Newton-type backends: value, gradient and the (symmetric)
  // Hessian, dimension() x dimension(). Same contract as the gradient hook.
  virtual bool has_hessian() const { return false; }
  virtual double evaluate_with_hessian(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                       Eigen::Ref<Eigen::VectorXd> gradient,
                                       Eigen::Ref<Eigen::MatrixXd> hessian) const;

  // A short description for error messages ("agent 3 at t = 2.5 s", "sphere-15").
  virtual std::string label() const { return "problem"; }
};

}  // namespace skein
