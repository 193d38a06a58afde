#pragma once
// Solver: one optimisation backend behind one interface.
//
// Solver::solve() checks its input (dimensions, bounds, finiteness, warm start,
// capabilities) before calling the backend's do_solve(), times the call, and checks
// the backend's answer; backends implement do_solve() only.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "skein/framework/optimization/local_problem.hpp"

namespace skein {

enum class SolveStatus {
  converged,         // reached the stated target (e.g. target_cost)
  stalled,           // no relative improvement above tolerance for the stall window
  iteration_limit,   // stopped at the iteration cap
  evaluation_limit,  // stopped at the evaluation budget
  time_limit,        // stopped at the wall-time limit
  infeasible,        // the answer violates the constraints beyond their tolerance
  failed,            // no usable answer; `message` says why
};
std::string_view to_string(SolveStatus status);

// The whole story of one solve.
struct SolveResult {
  SolveStatus status = SolveStatus::failed;
  Eigen::VectorXd best;               // best decision found (empty when failed)
  double cost = 0.0;                  // objective at `best`
  int iterations = 0;                 // generations / iterations performed
  int iterations_to_best = 0;         // iteration at which `cost` was first reached
  long long evaluations = 0;          // objective evaluations spent
  double wall_time_s = 0.0;           // measured by Solver::solve
  std::vector<double> best_cost_log;  // best cost after each iteration (index 0: start)
  // Worst constraint violation at `best` (0 for a problem without constraints), in the
  // constraints' units; above the problem's constraint_tolerance() the status is
  // `infeasible` and the answer is not used.
  double constraint_violation = 0.0;
  std::string message;
  // A population-based backend's final population, one individual per column (empty
  // otherwise); the next step's WarmStart::previous_population is made from it.
  Eigen::MatrixXd final_population;

  bool usable() const {
    return status != SolveStatus::failed && status != SolveStatus::infeasible && best.size() > 0;
  }
};

// What a solver may reuse from the agent's previous step, already shifted to this step
// (each sequence drops its first control and holds its last). Every solver receives
// the whole WarmStart; it declares in its capabilities which parts it uses, and ignores
// the others by design (`de` uses none: the paper's baseline starts afresh).
struct WarmStart {
  std::optional<Eigen::VectorXd> previous_best;  // g_best * A of eq. 3-11
  Eigen::MatrixXd previous_population;           // one individual per column, or empty
};

struct SolverCapabilities {
  bool needs_gradient = false;
  bool handles_constraints = false;           // inequality constraints c(z) <= 0
  bool handles_equality_constraints = false;  // h(z) = 0
  bool stochastic = false;
  bool uses_previous_best = false;
  bool uses_previous_population = false;
};

class Solver {
 public:
  virtual ~Solver() = default;

  virtual std::string name() const = 0;
  virtual SolverCapabilities capabilities() const = 0;

  // `seed` feeds every random draw of a stochastic backend: the same problem, warm
  // start and seed give the same result. Throws InputError for invalid input (a
  // problem with constraints this backend cannot take among it); failures inside the
  // backend come back as status `failed`, answers outside the constraints as
  // `infeasible`.
  SolveResult solve(const LocalProblem& problem, const WarmStart& warm_start = {},
                    std::uint64_t seed = 0);

 protected:
  virtual SolveResult do_solve(const LocalProblem& problem, const WarmStart& warm_start,
                               std::uint64_t seed) = 0;
};

}  // namespace skein
