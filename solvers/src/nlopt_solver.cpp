// The NLopt backends, through NLopt's C API: its return codes map onto SolveStatus
// without exceptions crossing NLopt's C frames.
#include "skein/solvers/nlopt_solver.hpp"

#include <algorithm>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include <nlopt.h>

#include "skein/framework/error.hpp"
#include "skein/solvers/starting_point.hpp"

namespace skein::solvers {

namespace {

// What the objective callback keeps between evaluations.
struct Evaluation {
  const LocalProblem* problem = nullptr;
  nlopt_opt optimizer = nullptr;
  long long max_evaluations = 0;  // 0: unlimited
  bool budget_spent = false;
  long long evaluations = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best;
  std::vector<double> log;
  int evaluation_of_best = 0;
  // With constraints the answer is the best point within the problem's tolerance.
  bool constrained = false;
  double constraint_tolerance = 0.0;
  double best_feasible_cost = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_feasible;
  int evaluation_of_best_feasible = 0;
  std::exception_ptr error;
};

// One of NLopt's constraint callbacks: rows [first, first + count) of the problem's
// constraint vector (its inequalities or its equalities).
struct ConstraintBlock {
  Evaluation* evaluation = nullptr;
  int first = 0;
};

double objective(unsigned n, const double* x, double* gradient, void* data) {
  auto& e = *static_cast<Evaluation*>(data);
  try {
    const Eigen::Map<const Eigen::VectorXd> z(x, n);
    double cost = 0.0;
    if (gradient != nullptr) {
      Eigen::Map<Eigen::VectorXd> g(gradient, n);
      cost = e.problem->evaluate_with_gradient(z, g);
    } else {
      cost = e.problem->evaluate(z);
    }
    if (cost < e.best_cost) {
      e.best_cost = cost;
      e.best = z;
      e.evaluation_of_best = static_cast<int>(e.evaluations);
    }
    if (e.constrained && cost < e.best_feasible_cost &&
        e.problem->constraint_violation(z).amount <= e.constraint_tolerance) {
      e.best_feasible_cost = cost;
      e.best_feasible = z;
      e.evaluation_of_best_feasible = static_cast<int>(e.evaluations);
    }
    ++e.evaluations;
    e.log.push_back(e.best_cost);
    // NLopt's own maxeval lets some algorithms (CRS2) overrun by a few; skein's budget
    // is a hard one.
    if (e.max_evaluations > 0 && e.evaluations >= e.max_evaluations) {
      e.budget_spent = true;
      nlopt_force_stop(e.optimizer);
    }
    return cost;
  } catch (...) {
    // Nothing may unwind through NLopt; stop it and rethrow once it has returned.
    e.error = std::current_exception();
    nlopt_force_stop(e.optimizer);
    return std::numeric_limits<double>::infinity();
  }
}

void constraints(unsigned count, double* result, unsigned n, const double* x, double* gradient,
                 void* data) {
  const auto& block = *static_cast<ConstraintBlock*>(data);
  auto& e = *block.evaluation;
  try {
    const Eigen::Map<const Eigen::VectorXd> z(x, n);
    const int total = e.problem->constraint_count();
    Eigen::VectorXd values(total);
    if (gradient != nullptr) {
      Eigen::MatrixXd jacobian(total, n);
      e.problem->evaluate_constraint_jacobian(z, values, jacobian);
      // NLopt's layout: gradient[i * n + j] = d c_i / d z_j.
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          gradient, count, n) = jacobian.middleRows(block.first, count);
    } else {
      e.problem->evaluate_constraints(z, values);
    }
    Eigen::Map<Eigen::VectorXd>(result, count) = values.segment(block.first, count);
  } catch (...) {
    if (!e.error) e.error = std::current_exception();
    nlopt_force_stop(e.optimizer);
    Eigen::Map<Eigen::VectorXd>(result, count).setConstant(std::numeric_limits<double>::infinity());
  }
}

// Owns an nlopt_opt.
struct Optimizer {
  nlopt_opt handle;
  ~Optimizer() { nlopt_destroy(handle); }
};

class NloptSolver final : public Solver {
 public:
  NloptSolver(NloptAlgorithm algorithm, NloptOptions options)
      : algorithm_(std::move(algorithm)), options_(options) {
    options_.validate("solver '" + name() + "'");
    code_ = nlopt_algorithm_from_string(algorithm_.nlopt_name.c_str());
    if (static_cast<int>(code_) < 0) {
      int major = 0, minor = 0, bugfix = 0;
      nlopt_version(&major, &minor, &bugfix);
      throw Error("NLopt " + std::to_string(major) + "." + std::to_string(minor) + "." +
                  std::to_string(bugfix) + " has no algorithm " + algorithm_.nlopt_name);
    }
  }

  std::string name() const override { return "nlopt:" + algorithm_.name; }

  SolverCapabilities capabilities() const override { return nlopt_capabilities(algorithm_); }

 protected:
  SolveResult do_solve(const LocalProblem& problem, const WarmStart& warm_start,
                       std::uint64_t seed) override {
    const int n = problem.dimension();
    Optimizer optimizer{nlopt_create(code_, static_cast<unsigned>(n))};
    if (optimizer.handle == nullptr) throw Error("NLopt could not create " + algorithm_.nlopt_name);

    Evaluation evaluation;
    evaluation.problem = &problem;
    evaluation.optimizer = optimizer.handle;
    evaluation.max_evaluations = options_.max_evaluations;
    set_objective_and_limits(optimizer.handle, problem, evaluation);
    // Constraints (Solver::solve has checked this algorithm takes them). NLopt's
    // tolerance is a tenth of the problem's, so its answers pass skein's check.
    const int inequalities = problem.inequality_constraint_count();
    const int equalities = problem.equality_constraint_count();
    evaluation.constrained = inequalities + equalities > 0;
    evaluation.constraint_tolerance = problem.constraint_tolerance();
    // Read by NLopt until the solve ends.
    ConstraintBlock inequality_block{&evaluation, 0};
    ConstraintBlock equality_block{&evaluation, inequalities};
    add_constraints(optimizer.handle, inequality_block, inequalities, equality_block, equalities);
    // NLopt's generator is per thread; seeding it here makes each solve reproducible.
    nlopt_srand(static_cast<unsigned long>(seed));

    // An algorithm that never evaluates its start (DIRECT-L) declares no warm start and
    // gets none, so that what it is handed cannot matter.
    Eigen::VectorXd x =
        starting_point(problem, algorithm_.uses_start_point ? warm_start : WarmStart{});
    double cost = 0.0;
    const nlopt_result code = nlopt_optimize(optimizer.handle, x.data(), &cost);
    if (evaluation.error) std::rethrow_exception(evaluation.error);
    return result_of(evaluation, code, x, cost, optimizer.handle);
  }

 private:
  void set_objective_and_limits(nlopt_opt handle, const LocalProblem& problem,
                                Evaluation& evaluation) const {
    nlopt_set_min_objective(handle, objective, &evaluation);
    nlopt_set_lower_bounds(handle, problem.lower_bounds().data());
    nlopt_set_upper_bounds(handle, problem.upper_bounds().data());
    nlopt_set_ftol_rel(handle, options_.ftol_rel);
    nlopt_set_ftol_abs(handle, options_.ftol_abs);
    nlopt_set_xtol_rel(handle, options_.xtol_rel);
    nlopt_set_maxeval(handle, static_cast<int>(options_.max_evaluations));
    nlopt_set_maxtime(handle, options_.max_time_s);
    if (options_.population > 0) {
      nlopt_set_population(handle, static_cast<unsigned>(options_.population));
    }
  }

  void add_constraints(nlopt_opt handle, ConstraintBlock& inequality_block, int inequalities,
                       ConstraintBlock& equality_block, int equalities) const {
    const std::vector<double> tolerances(static_cast<std::size_t>(inequalities + equalities),
                                         0.1 * inequality_block.evaluation->constraint_tolerance);
    if (inequalities > 0) {
      check_setup(nlopt_add_inequality_mconstraint(handle, inequalities, constraints,
                                                   &inequality_block, tolerances.data()),
                  "inequality constraints");
    }
    if (equalities > 0) {
      check_setup(nlopt_add_equality_mconstraint(handle, equalities, constraints, &equality_block,
                                                 tolerances.data()),
                  "equality constraints");
    }
  }

  SolveResult result_of(Evaluation& evaluation, nlopt_result code, const Eigen::VectorXd& x,
                        double cost, nlopt_opt handle) const {
    SolveResult result;
    result.evaluations = evaluation.evaluations;
    result.iterations = static_cast<int>(std::max<long long>(0, evaluation.evaluations - 1));
    result.iterations_to_best = evaluation.evaluation_of_best;
    result.best_cost_log = std::move(evaluation.log);
    if (evaluation.evaluations == 0) {
      result.status = SolveStatus::failed;
      result.message = "NLopt returned " + std::string(nlopt_result_to_string(code)) +
                       " without evaluating the objective";
      return result;
    }
    if (evaluation.constrained) {
      // The best point within tolerance; if none was, NLopt's own answer, which
      // Solver::solve then reports as infeasible.
      if (evaluation.best_feasible.size() > 0) {
        result.best = std::move(evaluation.best_feasible);
        result.cost = evaluation.best_feasible_cost;
        result.iterations_to_best = evaluation.evaluation_of_best_feasible;
      } else {
        result.best = x;
        result.cost = cost;
      }
      // Infeasible points may have cost less: the log is clipped at the answer's cost,
      // so that it ends there like every backend's.
      for (double& entry : result.best_cost_log) entry = std::max(entry, result.cost);
    } else {
      result.best = std::move(evaluation.best);
      result.cost = evaluation.best_cost;
    }
    set_status(result,
               code == NLOPT_FORCED_STOP && evaluation.budget_spent ? NLOPT_MAXEVAL_REACHED : code,
               handle);
    return result;
  }

  void set_status(SolveResult& result, nlopt_result code, nlopt_opt handle) const {
    switch (code) {
      case NLOPT_SUCCESS:
      case NLOPT_STOPVAL_REACHED:
      case NLOPT_FTOL_REACHED:
      case NLOPT_XTOL_REACHED:
        result.status = SolveStatus::converged;
        break;
      case NLOPT_MAXEVAL_REACHED:
        result.status = SolveStatus::evaluation_limit;
        break;
      case NLOPT_MAXTIME_REACHED:
        result.status = SolveStatus::time_limit;
        break;
      case NLOPT_ROUNDOFF_LIMITED:
        // Progress stopped by rounding: the best point is still a usable answer.
        result.status = SolveStatus::stalled;
        result.message = "NLopt: roundoff limited";
        break;
      default: {
        result.status = SolveStatus::failed;
        const char* detail = nlopt_get_errmsg(handle);
        result.message = "NLopt " + algorithm_.nlopt_name +
                         " failed: " + nlopt_result_to_string(code) +
                         (detail != nullptr ? std::string(" (") + detail + ")" : "");
        result.best.resize(0);
      }
    }
  }

  void check_setup(nlopt_result code, const std::string& what) const {
    if (code < 0) {
      throw Error("NLopt " + algorithm_.nlopt_name + " refused the " + what + ": " +
                  nlopt_result_to_string(code));
    }
  }

  NloptAlgorithm algorithm_;
  NloptOptions options_;
  nlopt_algorithm code_;
};

}  // namespace

bool nlopt_compiled_in() { return true; }

std::unique_ptr<Solver> make_nlopt_solver(const NloptAlgorithm& algorithm, NloptOptions options) {
  return std::make_unique<NloptSolver>(algorithm, options);
}

}  // namespace skein::solvers
