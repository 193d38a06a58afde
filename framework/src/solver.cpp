#include "skein/framework/optimization/solver.hpp"

#include <chrono>
#include <cmath>
#include <exception>

#include "skein/framework/error.hpp"

namespace skein {

std::string_view to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::converged:
      return "converged";
    case SolveStatus::stalled:
      return "stalled";
    case SolveStatus::iteration_limit:
      return "iteration_limit";
    case SolveStatus::evaluation_limit:
      return "evaluation_limit";
    case SolveStatus::time_limit:
      return "time_limit";
    case SolveStatus::infeasible:
      return "infeasible";
    case SolveStatus::failed:
      return "failed";
  }
  return "unknown";
}

namespace {

void check_input(const Solver& solver, const LocalProblem& problem, const WarmStart& warm) {
  const std::string where = "solver '" + solver.name() + "' on " + problem.label() + ": ";
  const int n = problem.dimension();
  if (n < 1) throw InputError(where + "problem dimension must be >= 1");
  const auto& lower = problem.lower_bounds();
  const auto& upper = problem.upper_bounds();
  if (lower.size() != n || upper.size() != n) {
    throw InputError(where + "bounds have " + std::to_string(lower.size()) + " and " +
                     std::to_string(upper.size()) + " entries, expected " + std::to_string(n));
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || lower[i] > upper[i]) {
      throw InputError(where + "bound " + std::to_string(i) + " is [" + number_text(lower[i]) +
                       ", " + number_text(upper[i]) +
                       "]; every bound must be finite with lower <= upper");
    }
  }
  if (warm.previous_best) {
    if (warm.previous_best->size() != n) {
      throw InputError(where + "warm start has " + std::to_string(warm.previous_best->size()) +
                       " entries, expected " + std::to_string(n));
    }
    if (!warm.previous_best->allFinite()) throw InputError(where + "warm start is not finite");
  }
  if (warm.previous_population.size() > 0 &&
      (warm.previous_population.rows() != n || !warm.previous_population.allFinite())) {
    throw InputError(where + "warm-start population must have " + std::to_string(n) +
                     " finite rows (got " + std::to_string(warm.previous_population.rows()) + ")");
  }
  const SolverCapabilities capabilities = solver.capabilities();
  if (capabilities.needs_gradient && !problem.has_gradient()) {
    const std::string missing = problem.missing_derivatives();
    throw InputError(where + "this solver needs gradients and the problem offers none" +
                     (missing.empty() ? std::string() : ": " + missing));
  }
  if (problem.inequality_constraint_count() > 0 && !capabilities.handles_constraints) {
    throw InputError(where + "the problem has " +
                     std::to_string(problem.inequality_constraint_count()) +
                     " inequality constraints and this solver cannot take constraints");
  }
  if (problem.equality_constraint_count() > 0 && !capabilities.handles_equality_constraints) {
    throw InputError(where + "the problem has " +
                     std::to_string(problem.equality_constraint_count()) +
                     " equality constraints and this solver cannot take them");
  }
}

}  // namespace

SolveResult Solver::solve(const LocalProblem& problem, const WarmStart& warm_start,
                          std::uint64_t seed) {
  check_input(*this, problem, warm_start);
  const auto start = std::chrono::steady_clock::now();
  SolveResult result;
  try {
    result = do_solve(problem, warm_start, seed);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& error) {
    result = SolveResult{};
    result.status = SolveStatus::failed;
    result.message = error.what();
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (result.status != SolveStatus::failed) {
    // An infinite cost is no answer either: it cannot be compared with the previous
    // plan's, and recording it as usable would let an overflowing problem look solved.
    if (result.best.size() != problem.dimension() || !result.best.allFinite()) {
      result.status = SolveStatus::failed;
      result.message =
          "backend returned no finite answer of dimension " + std::to_string(problem.dimension());
    } else if (!std::isfinite(result.cost)) {
      result.status = SolveStatus::failed;
      result.message = "the cost at the answer is not finite (" + number_text(result.cost) +
                       "): the problem's scale overflows double precision";
    }
  }
  if (result.status != SolveStatus::failed && problem.constraint_count() > 0) {
    const LocalProblem::Violation violation = problem.constraint_violation(result.best);
    result.constraint_violation = violation.amount;
    if (violation.amount > problem.constraint_tolerance()) {
      result.status = SolveStatus::infeasible;
      result.message = problem.constraint_label(violation.index) + " violated by " +
                       number_text(violation.amount) + " (tolerance " +
                       number_text(problem.constraint_tolerance()) + ")" +
                       (result.message.empty() ? "" : "; " + result.message);
    }
  }
  return result;
}

}  // namespace skein
