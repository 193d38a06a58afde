// The Ipopt backend: a TNLP over the box-bounded local problem.
#include "skein/solvers/ipopt_solver.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "skein/framework/optimization/differentiable_function_problem.hpp"
#include "skein/framework/error.hpp"
#include "skein/solvers/starting_point.hpp"

namespace skein::solvers {

namespace {

using Ipopt::Index;
using Ipopt::Number;

// One solve's view of the problem, in Ipopt's terms. Ipopt asks for the value, the
// gradient and the Hessian separately, and each is computed when asked: the plain value
// is cheap next to the dual-number passes, and nothing is cached between them.
// Ipopt's multipliers at a solution: bounds below and above, and the constraints'.
struct Multipliers {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  Eigen::VectorXd constraints;
};

class LocalTnlp final : public Ipopt::TNLP {
 public:
  LocalTnlp(const LocalProblem& problem, Eigen::VectorXd start, bool exact_hessian,
            const Multipliers* start_multipliers)
      : problem_(problem),
        start_(std::move(start)),
        exact_hessian_(exact_hessian),
        start_multipliers_(start_multipliers) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = problem_.dimension();
    m = problem_.constraint_count();
    nnz_jac_g = m * n;                                 // dense, row by row
    nnz_h_lag = exact_hessian_ ? n * (n + 1) / 2 : 0;  // dense lower triangle
    index_style = C_STYLE;
    return true;
  }

  // Inequalities c <= 0 have no lower bound (Ipopt's default nlp_lower_bound_inf
  // counts anything at or below -1e19 as none); equalities h = 0.
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    Eigen::Map<Eigen::VectorXd>(x_l, n) = problem_.lower_bounds();
    Eigen::Map<Eigen::VectorXd>(x_u, n) = problem_.upper_bounds();
    const Index inequalities = problem_.inequality_constraint_count();
    for (Index c = 0; c < m; ++c) {
      g_l[c] = c < inequalities ? -2e19 : 0.0;
      g_u[c] = 0.0;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override {
    if (!init_x) return false;
    Eigen::Map<Eigen::VectorXd>(x, n) = start_;
    // Ipopt asks for multipliers only with warm_start_init_point, set when they exist.
    if (init_z || init_lambda) {
      if (start_multipliers_ == nullptr) return false;
      Eigen::Map<Eigen::VectorXd>(z_L, n) = start_multipliers_->lower;
      Eigen::Map<Eigen::VectorXd>(z_U, n) = start_multipliers_->upper;
      Eigen::Map<Eigen::VectorXd>(lambda, m) = start_multipliers_->constraints;
    }
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    return guarded([&] {
      obj_value = problem_.evaluate(Eigen::Map<const Eigen::VectorXd>(x, n));
      ++evaluations_;
    });
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    return guarded([&] {
      Eigen::Map<Eigen::VectorXd> gradient(grad_f, n);
      problem_.evaluate_with_gradient(Eigen::Map<const Eigen::VectorXd>(x, n), gradient);
    });
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    return guarded([&] {
      Eigen::Map<Eigen::VectorXd> values(g, m);
      problem_.evaluate_constraints(Eigen::Map<const Eigen::VectorXd>(x, n), values);
    });
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {  // the structure: dense, row by row
      Index k = 0;
      for (Index c = 0; c < m; ++c) {
        for (Index j = 0; j < n; ++j, ++k) {
          rows[k] = c;
          cols[k] = j;
        }
      }
      return true;
    }
    return guarded([&] {
      Eigen::VectorXd g(m);
      Eigen::MatrixXd jacobian(m, n);
      problem_.evaluate_constraint_jacobian(Eigen::Map<const Eigen::VectorXd>(x, n), g, jacobian);
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          values, m, n) = jacobian;
    });
  }

  // The Hessian of the Lagrangian, obj_factor * f + sum_c lambda_c * c_c.
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index m, const Number* lambda,
              bool, Index, Index* rows, Index* cols, Number* values) override {
    if (values == nullptr) {  // the structure: the dense lower triangle, row by row
      Index k = 0;
      for (Index i = 0; i < n; ++i) {
        for (Index j = 0; j <= i; ++j, ++k) {
          rows[k] = i;
          cols[k] = j;
        }
      }
      return true;
    }
    return guarded([&] {
      const Eigen::Map<const Eigen::VectorXd> z(x, n);
      Eigen::VectorXd gradient(n);
      Eigen::MatrixXd hessian = Eigen::MatrixXd::Zero(n, n);
      if (obj_factor != 0.0) {
        problem_.evaluate_with_hessian(z, gradient, hessian);
        hessian *= obj_factor;
      }
      if (m > 0) {
        Eigen::MatrixXd constraint_hessian(n, n);
        problem_.evaluate_constraint_hessian(z, Eigen::Map<const Eigen::VectorXd>(lambda, m),
                                             constraint_hessian);
        hessian += constraint_hessian;
      }
      Index k = 0;
      for (Index i = 0; i < n; ++i) {
        for (Index j = 0; j <= i; ++j, ++k) values[k] = hessian(i, j);
      }
    });
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number obj_value, Number, Number, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    log_.push_back(log_.empty() ? obj_value : std::min(log_.back(), obj_value));
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number*, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    solution_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    solution_cost_ = obj_value;
    multipliers_.lower = Eigen::Map<const Eigen::VectorXd>(z_L, n);
    multipliers_.upper = Eigen::Map<const Eigen::VectorXd>(z_U, n);
    multipliers_.constraints = Eigen::Map<const Eigen::VectorXd>(lambda, m);
  }

  const Eigen::VectorXd& solution() const { return solution_; }
  const Multipliers& multipliers() const { return multipliers_; }
  double solution_cost() const { return solution_cost_; }
  const std::vector<double>& log() const { return log_; }
  long long evaluations() const { return evaluations_; }
  const std::exception_ptr& error() const { return error_; }

 private:
  // Nothing may unwind through Ipopt: an exception fails the evaluation, Ipopt gives
  // up, and the solve rethrows it once Ipopt has returned.
  template <class Body>
  bool guarded(Body body) {
    try {
      body();
      return true;
    } catch (...) {
      if (!error_) error_ = std::current_exception();
      return false;
    }
  }

  const LocalProblem& problem_;
  Eigen::VectorXd start_;
  bool exact_hessian_;
  const Multipliers* start_multipliers_;  // null: Ipopt's own initial multipliers
  Eigen::VectorXd solution_;
  Multipliers multipliers_;
  double solution_cost_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> log_;
  long long evaluations_ = 0;
  std::exception_ptr error_;
};

std::string status_name(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "status " + std::to_string(static_cast<int>(status));
}

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

// Applies "name=value; ..." through Ipopt's own option registry: an unknown name, a
// value of the wrong type or outside the option's range is an InputError. Returns the
// names it set.
std::set<std::string> apply_extra_options(Ipopt::IpoptApplication& app, const std::string& extra) {
  const std::string owner = "option 'extra' of solver 'ipopt'";
  std::set<std::string> names;
  std::stringstream list(extra);
  std::string item;
  while (std::getline(list, item, ';')) {
    item = trim(item);
    if (item.empty()) continue;
    const auto equals = item.find('=');
    if (equals == std::string::npos) {
      throw InputError(owner + ": expected name=value, got " + quote_input(item));
    }
    const std::string name = trim(item.substr(0, equals));
    const std::string value = trim(item.substr(equals + 1));
    const Ipopt::SmartPtr<const Ipopt::RegisteredOption> option = app.RegOptions()->GetOption(name);
    if (!Ipopt::IsValid(option))
      throw InputError(owner + ": Ipopt has no option " + quote_input(name));
    bool accepted = false;
    std::size_t used = 0;
    try {
      switch (option->Type()) {
        case Ipopt::OT_Number: {
          const double number = std::stod(value, &used);
          accepted = used == value.size() && app.Options()->SetNumericValue(name, number);
          break;
        }
        case Ipopt::OT_Integer: {
          const int integer = std::stoi(value, &used);
          accepted = used == value.size() && app.Options()->SetIntegerValue(name, integer);
          break;
        }
        default:
          accepted = app.Options()->SetStringValue(name, value);
      }
    } catch (const std::logic_error&) {
      accepted = false;
    }
    if (!accepted) {
      throw InputError(owner + ": " + quote_input(value) + " is not a valid value for Ipopt's '" +
                       name + "' (" + option->ShortDescription() + ")");
    }
    names.insert(name);
  }
  return names;
}

class IpoptSolver final : public Solver {
 public:
  explicit IpoptSolver(IpoptOptions options) : options_(std::move(options)) {
    options_.validate("solver 'ipopt'");
    // Without a console journal Ipopt prints nothing, not even complaints about an
    // option (those come back to skein as errors); skein's stdout is for results only.
    app_ = new Ipopt::IpoptApplication(/*create_console_out=*/options_.print_level > 0);
    app_->Options()->SetIntegerValue("print_level", options_.print_level);
    app_->Options()->SetStringValue("sb", "yes");  // no banner
    app_->Options()->SetNumericValue("tol", options_.tolerance);
    app_->Options()->SetIntegerValue("max_iter", options_.max_iterations);
    app_->Options()->SetStringValue("hessian_approximation",
                                    options_.hessian == "exact" ? "exact" : "limited-memory");
    if (options_.max_time_s > 0.0) {
      app_->Options()->SetNumericValue("max_cpu_time", options_.max_time_s);
    }
    // Start the constraint multipliers at zero. A formation agent has more separation
    // constraints than controls, so Ipopt's least-squares guess can cancel the whole
    // objective gradient with large multipliers of either sign; on paper-sim2 with
    // collision: constraint that guess left the wings at their iteration cap and two
    // of them collided, where starting from zero forms as the penalty form does.
    app_->Options()->SetNumericValue("constr_mult_init_max", 0.0);
    extra_names_ = apply_extra_options(*app_, options_.extra);
    if (app_->Initialize() != Ipopt::Solve_Succeeded) {
      throw InputError("solver 'ipopt': Ipopt rejected its options");
    }
    if (!extra_names_.empty()) check_extra_options_solve();
  }

  std::string name() const override { return "ipopt"; }

  SolverCapabilities capabilities() const override { return ipopt_capabilities(); }

 protected:
  SolveResult do_solve(const LocalProblem& problem, const WarmStart& warm_start,
                       std::uint64_t) override {
    const bool exact = options_.hessian == "exact";
    if (exact && !problem.has_hessian()) {
      throw InputError("solver 'ipopt' with hessian=exact needs second derivatives, and " +
                       problem.label() + " offers none; use hessian=limited-memory");
    }
    if (problem.constraint_count() > 0) {
      // A tenth of the problem's tolerance, so that Ipopt's answers pass skein's check;
      // "acceptable" answers are held to the same bound.
      const double tolerance = 0.1 * problem.constraint_tolerance();
      set_unless_given("constr_viol_tol", tolerance);
      set_unless_given("acceptable_constr_viol_tol", tolerance);
    }
    Eigen::VectorXd start = starting_point(problem, warm_start);
    const bool reuse = prepare_multiplier_warm_start(problem, warm_start);
    Ipopt::SmartPtr<LocalTnlp> tnlp =
        new LocalTnlp(problem, std::move(start), exact, reuse ? &*last_multipliers_ : nullptr);
    const Ipopt::ApplicationReturnStatus status = optimize(tnlp);
    if (tnlp->error()) std::rethrow_exception(tnlp->error());

    SolveResult result = result_of_status(status);
    result.evaluations = tnlp->evaluations();
    result.best_cost_log = tnlp->log();
    result.iterations = std::max(0, static_cast<int>(result.best_cost_log.size()) - 1);
    const bool has_answer =
        tnlp->solution().size() == problem.dimension() && std::isfinite(tnlp->solution_cost());
    if (result.status != SolveStatus::failed && !has_answer) {
      result.status = SolveStatus::failed;
      result.message = "Ipopt returned " + status_name(status) + " without a solution";
    }
    if (result.status == SolveStatus::failed) {
      last_multipliers_.reset();
    } else {
      last_multipliers_ = tnlp->multipliers();
      take_answer(*tnlp, result);
    }
    return result;
  }

 private:
  // Per-solve settings give way to the same option given in `extra`.
  void set_unless_given(const std::string& name, double value) {
    if (extra_names_.count(name) == 0) app_->Options()->SetNumericValue(name, value);
  }

  // Whether to reuse the previous solve's multipliers: if asked for and of this
  // problem's shape (they belong to the previous step's plan, unshifted: the solver
  // does not know which entries are which step). Sets Ipopt's warm-start options.
  bool prepare_multiplier_warm_start(const LocalProblem& problem, const WarmStart& warm_start) {
    const bool reuse = options_.warm_start_multipliers && last_multipliers_ &&
                       warm_start.previous_best &&
                       last_multipliers_->lower.size() == problem.dimension() &&
                       last_multipliers_->constraints.size() == problem.constraint_count();
    if (options_.warm_start_multipliers) {
      // A warm start pays only if Ipopt neither pushes the point and multipliers away
      // from their bounds nor restarts the barrier high; Ipopt's defaults otherwise.
      app_->Options()->SetStringValue("warm_start_init_point", reuse ? "yes" : "no");
      set_unless_given("warm_start_bound_push", reuse ? 1e-9 : 1e-3);
      set_unless_given("warm_start_mult_bound_push", reuse ? 1e-9 : 1e-3);
      set_unless_given("mu_init", reuse ? 1e-6 : 0.1);
    }
    return reuse;
  }

  Ipopt::ApplicationReturnStatus optimize(const Ipopt::SmartPtr<LocalTnlp>& tnlp) {
    // Debian's Ipopt solves its linear systems with sequential MUMPS, which keeps
    // global state: two solves at once, even in separate applications, crash it.
    // Ipopt solves are serialised across the process; agents still evaluate in
    // parallel with every other backend.
    static std::mutex mumps_mutex;
    const std::lock_guard<std::mutex> lock(mumps_mutex);
    return app_->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)));
  }

  static SolveResult result_of_status(Ipopt::ApplicationReturnStatus status) {
    SolveResult result;
    switch (status) {
      case Ipopt::Solve_Succeeded:
      case Ipopt::Solved_To_Acceptable_Level:
        result.status = SolveStatus::converged;
        break;
      case Ipopt::Maximum_Iterations_Exceeded:
        result.status = SolveStatus::iteration_limit;
        break;
      case Ipopt::Maximum_CpuTime_Exceeded:
        result.status = SolveStatus::time_limit;
        break;
      case Ipopt::Search_Direction_Becomes_Too_Small:
      case Ipopt::Feasible_Point_Found:
        result.status = SolveStatus::stalled;
        result.message = "Ipopt: " + status_name(status);
        break;
      default:
        result.status = SolveStatus::failed;
        result.message = "Ipopt: " + status_name(status);
    }
    return result;
  }

  // The answer is Ipopt's final iterate, whose cost an earlier iterate may have
  // undercut (the objective alone need not fall monotonically): the log is clipped at
  // the answer's cost, so that it ends there like every backend's.
  static void take_answer(const LocalTnlp& tnlp, SolveResult& result) {
    result.best = tnlp.solution();
    result.cost = tnlp.solution_cost();
    for (double& entry : result.best_cost_log) entry = std::max(entry, result.cost);
    if (result.best_cost_log.empty()) result.best_cost_log.push_back(result.cost);
    result.iterations_to_best = static_cast<int>(
        std::find(result.best_cost_log.begin(), result.best_cost_log.end(), result.cost) -
        result.best_cost_log.begin());
  }

  IpoptOptions options_;
  std::set<std::string> extra_names_;  // the Ipopt options `extra` set

  // Ipopt's registry accepts some values only a solve can refuse: a linear_solver that
  // is not in this build (Debian's Ipopt has MUMPS only) fails every solve. One solve
  // of min x^2 on [-1, 1] tells before the run, not after it.
  void check_extra_options_solve() {
    const auto square = [](const auto& x) { return x[0] * x[0]; };
    const DifferentiableFunctionProblem probe("the option check x^2",
                                              Eigen::VectorXd::Constant(1, -1.0),
                                              Eigen::VectorXd::Constant(1, 1.0), square);
    WarmStart start;
    start.previous_best = Eigen::VectorXd::Constant(1, 0.5);
    const SolveResult result = do_solve(probe, start, 0);
    last_multipliers_.reset();
    if (result.status == SolveStatus::failed) {
      throw InputError("option 'extra' of solver 'ipopt': Ipopt cannot solve with '" +
                       options_.extra + "' (" + result.message +
                       "); a linear_solver must be one this Ipopt was built with (mumps)");
    }
  }
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  std::optional<Multipliers> last_multipliers_;
};

}  // namespace

bool ipopt_compiled_in() { return true; }

std::unique_ptr<Solver> make_ipopt_solver(IpoptOptions options) {
  return std::make_unique<IpoptSolver>(std::move(options));
}

}  // namespace skein::solvers
