#pragma once
// LocalProblem: what a solver sees — minimise f(z) over a box lower <= z <= upper,
// optionally subject to constraints c(z) <= 0 and h(z) = 0.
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
  // Why has_gradient() is false, naming what has no derivatives ("cost term
  // 'cart.goal' offers no derivatives"), for the refusal of a gradient backend; empty
  // when the problem cannot say.
  virtual std::string missing_derivatives() const { return {}; }
  // Second derivatives for Newton-type backends: value, gradient and the (symmetric)
  // Hessian, dimension() x dimension(). Same contract as the gradient hook.
  virtual bool has_hessian() const { return false; }
  virtual double evaluate_with_hessian(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                       Eigen::Ref<Eigen::VectorXd> gradient,
                                       Eigen::Ref<Eigen::MatrixXd> hessian) const;

  // Constraints, in one vector: the first inequality_constraint_count() entries are to
  // be kept <= 0, the equality_constraint_count() after them at 0. A problem has none
  // by default; a backend that cannot take them refuses a problem that has any
  // (SolverCapabilities), and Solver::solve checks every answer against
  // constraint_tolerance() (in the constraints' own units).
  virtual int inequality_constraint_count() const { return 0; }
  virtual int equality_constraint_count() const { return 0; }
  int constraint_count() const {
    return inequality_constraint_count() + equality_constraint_count();
  }
  virtual double constraint_tolerance() const { return 1e-6; }
  // Writes constraint_count() values.
  virtual void evaluate_constraints(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                    Eigen::Ref<Eigen::VectorXd> values) const;
  // Values and the Jacobian, constraint_count() x dimension(). A problem with
  // constraints offers it whenever has_gradient() is true.
  virtual void evaluate_constraint_jacobian(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                            Eigen::Ref<Eigen::VectorXd> values,
                                            Eigen::Ref<Eigen::MatrixXd> jacobian) const;
  // sum_c multipliers[c] * (Hessian of constraint c), dimension() x dimension(), for
  // the Lagrangian of Newton-type backends; offered whenever has_hessian() is true.
  virtual void evaluate_constraint_hessian(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                           const Eigen::Ref<const Eigen::VectorXd>& multipliers,
                                           Eigen::Ref<Eigen::MatrixXd> hessian) const;
  // Which constraint an index is, for messages ("separation from uav3 at q = 2").
  virtual std::string constraint_label(int index) const;

  // A whole population at once, as the population backends (de, pre-dmpc-de, pso, ga,
  // shade) ask for each generation: column k of `decisions` (dimension() x count) is one
  // candidate; its cost goes to costs[k] and, when the problem has constraints, its
  // constraint values to column k of `constraint_values` (constraint_count() x count;
  // a problem without constraints leaves it alone, and it may be 0 x count).
  //
  // The default evaluates each column in turn with evaluate() and
  // evaluate_constraints(), so every problem has it. A problem overrides it to share
  // work between a candidate's cost and its constraints, or across candidates. Either
  // way candidate k's values must not depend on the other columns, on `count` or on k,
  // so that a backend's result depends on its seed alone; skein's own problems give
  // exactly what the scalar calls give (tests/solvers/batch_test.cpp,
  // MpcProblemBatch in tests/framework/terms_test.cpp). Must be const and thread-safe,
  // as evaluate() is.
  virtual void evaluate_batch(const Eigen::Ref<const Eigen::MatrixXd>& decisions,
                              Eigen::Ref<Eigen::VectorXd> costs,
                              Eigen::Ref<Eigen::MatrixXd> constraint_values) const;

  // The worst violation at `decision`: the largest of max(0, c_i) and |h_j| (0 when
  // there are no constraints), and the index it belongs to (-1 when none is violated).
  struct Violation {
    double amount = 0.0;
    int index = -1;
  };
  Violation constraint_violation(const Eigen::Ref<const Eigen::VectorXd>& decision) const;

  // A short description for error messages ("agent 3 at t = 2.5 s", "sphere-15").
  virtual std::string label() const { return "problem"; }

 protected:
  // Asserts the shapes evaluate_batch() is given, for its overrides to share.
  void check_batch_shapes(const Eigen::Ref<const Eigen::MatrixXd>& decisions,
                          const Eigen::Ref<Eigen::VectorXd>& costs,
                          const Eigen::Ref<Eigen::MatrixXd>& constraint_values) const;
};

}  // namespace skein
