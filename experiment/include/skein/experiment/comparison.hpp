#pragma once
// Comparison: one scenario run with several solvers over several seeds, summarised per
// solver: iterations, convergence curves, step and solve times, the plugin's metrics.
//
// The compare directory holds
//   compare.csv        one row per (solver, seed): solves, failures, iterations,
//                      iterations-to-best, step and run times, every plugin metric
//   compare_curve.csv  mean best cost per generation at one controller step (Fig. 9a)
//   compare.md         the means per solver, beside the figures published for the
//                      problem (ProblemPlugin::published_figures) where it has any
//   runs/<solver>-seed<S>/   each run's own run directory (comparison_run_name)
// written atomically like a run directory.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "skein/framework/loop/dmpc_loop.hpp"
#include "skein/scenario/plugin.hpp"
#include "skein/experiment/published_figures.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/framework/optimization/solver_registry.hpp"

namespace skein {

struct ComparisonSpec {
  std::filesystem::path scenario_file;
  std::vector<std::string> overrides;  // --set, applied after the solver and seed
  // Each a solver choice (solver_choice.hpp): "de", or "de{crossover_rate: 0.9}". A
  // `solver.options.X` override goes only to the backends that have option X.
  std::vector<std::string> solvers;
  int runs = 1;                            // seeds base_seed, base_seed + 1, ...
  std::optional<std::uint64_t> base_seed;  // default: the scenario's seed
  int threads = 0;
  int curve_step = 10;       // each agent's local solve (from 0) whose curves are averaged
  std::string command_line;  // recorded in compare.md
  // The command that reproduces one (solver, seed) run with the overrides it ran with,
  // recorded in its summary.json; none if unset.
  std::function<std::string(const std::string& solver, std::uint64_t seed,
                            const std::vector<std::string>& overrides)>
      run_command;
  // Progress of each run, if set: called with a label ("de seed 1 (1/6)") before each
  // run, it returns the observer that run reports its ticks to.
  std::function<std::unique_ptr<LoopObserver>(const std::string& label)> observe_run;
};

// One (solver, seed) run, summarised.
struct ComparisonRow {
  std::string solver;
  std::uint64_t seed = 0;
  int agents = 0;
  long long solves = 0;
  long long failed = 0;
  long long fell_back = 0;
  double mean_iterations = 0.0;
  double mean_iterations_to_best = 0.0;
  double step_time_median_s = 0.0;  // whole-system decision step
  double step_time_p95_s = 0.0;
  double solve_time_median_s = 0.0;  // one agent's local solve
  double run_wall_time_s = 0.0;
  double min_separation_m = 0.0;
  std::vector<Metric> metrics;  // the plugin's
};

struct Comparison {
  std::string scenario_name;
  int agents = 0;
  int curve_step = 0;
  std::vector<ComparisonRow> rows;
  // solver -> mean best cost after each generation at curve_step, over agents and runs
  // (a log that stopped early holds its last value).
  std::map<std::string, std::vector<double>> curves;
  std::vector<HeadlineMetric> headline;  // the plugin's columns
  PublishedFigures published;            // what was published for this problem
  std::vector<std::string> notes;        // e.g. a --set skipped for a solver without it
};

// The directory of one entry's run under runs/: "nlopt:slsqp", seed 1 ->
// "nlopt-slsqp-seed1"; "de{crossover_rate: 0.9, population: 40}", seed 1 ->
// "de.crossover_rate-0.9.population-40-seed1".
std::string comparison_run_name(const std::string& entry, std::uint64_t seed);

// Runs the comparison and writes the compare directory `out` atomically. Every solver
// name is checked before anything runs. Throws InputError for bad input.
Comparison run_comparison(const ComparisonSpec& spec, const PluginRegistry& plugins,
                          const SolverRegistry& solvers, const std::filesystem::path& out);

// compare.md from a comparison.
std::string comparison_markdown(const Comparison& comparison, const std::string& command_line);

}  // namespace skein
