#pragma once
// ProblemComparison: several solvers on the very same local problems. A closed-loop
// comparison (comparison.hpp) lets every solver steer its own run, so the problems
// drift apart and their costs cannot be set side by side. Here one reference solver
// steers the run and, at every sampled controller step, every listed solver solves the
// agent's problem from the same warm start with the same seed; none of their answers
// is applied.
//
// The directory holds
//   problems.csv   one row per (step, agent, solver): status, cost, excess over the
//                  best answer any solver found, violation, time, evaluations
//   problems.md    per solver: how often it reached the best, the excess, solve time
//   reference/     the reference run's own run directory
// written atomically like a run directory.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "skein/scenario/plugin.hpp"
#include "skein/framework/optimization/solver.hpp"
#include "skein/framework/optimization/solver_registry.hpp"

namespace skein {

struct ProblemComparisonSpec {
  std::filesystem::path scenario_file;
  std::vector<std::string> overrides;  // --set, applied after the reference solver
  std::string reference;               // steers the run; default: the scenario's solver
  std::vector<std::string> solvers;    // each with its default options
  int every = 1;                       // sample every `every`-th controller step
  int threads = 0;
  std::string command_line;       // recorded in problems.md
  std::string reference_command;  // reproduces the reference run: its summary.json
  bool progress = false;     // a line on stderr as the run starts
};

// One solver's answer to one sampled problem.
struct ProblemSolve {
  int step = 0;
  int agent = 0;
  std::string solver;
  SolveStatus status = SolveStatus::failed;
  double cost = 0.0;
  // (cost - best) / max(|best|, 1), best over every solver's usable answer to this
  // problem; NaN when this answer is not usable.
  double excess = 0.0;
  double constraint_violation = 0.0;
  double wall_time_s = 0.0;
  long long evaluations = 0;
};

// One solver over every sampled problem.
struct ProblemSummary {
  std::string solver;
  int problems = 0;
  int usable = 0;
  int reached_best = 0;  // excess <= 1e-6
  double median_excess = 0.0;
  double p95_excess = 0.0;
  double max_excess = 0.0;
  double median_solve_time_s = 0.0;
  double mean_evaluations = 0.0;
};

struct ProblemComparison {
  std::string scenario_name;
  std::string reference;
  int agents = 0;
  int problems = 0;
  std::vector<ProblemSolve> solves;
  std::vector<ProblemSummary> summaries;  // in the order the solvers were listed
};

// Every solver name and the scenario are checked (each solver as if it steered the
// run, so one that cannot take the problem's constraints is refused) before anything
// runs. Throws InputError for bad input.
ProblemComparison run_problem_comparison(const ProblemComparisonSpec& spec,
                                         const PluginRegistry& plugins,
                                         const SolverRegistry& solvers,
                                         const std::filesystem::path& out);

std::string problem_comparison_markdown(const ProblemComparison& comparison,
                                        const std::string& command_line);

}  // namespace skein
