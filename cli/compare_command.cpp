// skein compare SCENARIO [--solvers a,b{option: value},...] [--runs R] [--out DIR]
//               [--set k=v] [--seed S]
// skein compare-problems SCENARIO --solvers a,b,... [--reference S] [--every K] [--out DIR]
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>

#include "command_line.hpp"
#include "commands.hpp"
#include "plotting.hpp"
#include "progress.hpp"
#include "registries.hpp"
#include "skein/experiment/comparison.hpp"
#include "skein/experiment/problem_comparison.hpp"
#include "skein/experiment/recorder.hpp"
#include "skein/experiment/report.hpp"
#include "skein/framework/error.hpp"
#include "skein/scenario/solver_choice.hpp"

namespace skein::cli {

namespace {

struct CompareArguments {
  std::vector<std::string> given_empty;
  std::vector<std::string> plugins;
  ComparisonSpec spec;
  std::string solvers;
  std::string seed;
  std::string out;
  OutputFlags output;
};

std::uint64_t parse_seed(const std::string& text) {
  std::uint64_t seed = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), seed);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    throw InputError("--seed " + quote_input(text) + ": expected an integer in [0, " +
                     std::to_string(std::numeric_limits<std::uint64_t>::max()) + "]");
  }
  return seed;
}

// A comparison is written whole; a run in it whose solves mostly failed makes it exit 1,
// naming the runs, so that a script does not take a table of fallbacks for a result.
int report_failed_runs(const std::vector<ComparisonRow>& rows) {
  int status = exit_ok;
  for (const ComparisonRow& row : rows) {
    SolveFailures failures;
    failures.solves = row.solves;
    failures.failed = row.failed;
    if (!failures.too_many()) continue;
    std::cerr << "skein: failed: " << row.solver << " seed " << row.seed << ": "
              << failures.describe() << " (more than "
              << static_cast<int>(100 * max_failed_solve_share) << " %)\n";
    status = exit_failure;
  }
  return status;
}

int compare(CompareArguments& a) {
  reject_empty_flags(a.given_empty);
  if (!a.seed.empty()) a.spec.base_seed = parse_seed(a.seed);
  const Scenario scenario = load_scenario(a.spec.scenario_file, a.spec.overrides);
  // --solvers, else the scenario's compare.solvers.
  if (!a.solvers.empty()) {
    a.spec.solvers = split_solver_choices(a.solvers, "--solvers");
  } else if (!scenario.compare_solvers.empty()) {
    a.spec.solvers = scenario.compare_solvers;
  } else {
    throw InputError("skein compare needs --solvers, or a compare.solvers list in " +
                     a.spec.scenario_file.string());
  }
  const std::string out = a.out.empty() ? "runs/compare-" + scenario.name : a.out;
  a.spec.command_line =
      "skein compare " + shell_word(a.spec.scenario_file.string()) + plugin_flags(a.plugins) +
      (a.solvers.empty() ? "" : " --solvers " + shell_word(a.solvers)) + " --runs " +
      std::to_string(a.spec.runs) + (a.seed.empty() ? "" : " --seed " + a.seed);
  if (a.spec.curve_step != ComparisonSpec{}.curve_step) {
    a.spec.command_line += " --curve-step " + std::to_string(a.spec.curve_step);
  }
  for (const auto& set : a.spec.overrides) a.spec.command_line += " --set " + shell_word(set);
  a.spec.command_line += " --out " + shell_word(out);
  a.spec.run_command = [&a](const std::string& solver, std::uint64_t seed,
                            const std::vector<std::string>& overrides) {
    return run_command_line({a.spec.scenario_file, a.plugins, solver, overrides, seed, {}});
  };
  if (a.output.show_progress()) {
    a.spec.observe_run = [](const std::string& label) -> std::unique_ptr<LoopObserver> {
      return std::make_unique<ProgressDisplay>(label, true);
    };
  }
  std::optional<PlotTool> plotter;
  if (a.output.plot) plotter = find_plot_tool();  // before the runs: fail in a second, not an hour
  const Registries registries = command_registries(a.plugins, &scenario);
  const Comparison comparison = run_comparison(a.spec, registries.problems, registries.solvers, out);
  if (plotter) {
    // The comparison and every run in it, so that each linked report has its figures.
    std::vector<std::filesystem::path> directories = compare_runs(out);
    directories.insert(directories.begin(), out);
    plot_directories(*plotter, directories);
  }
  for (const std::string& note : comparison.notes) std::cerr << "skein: note: " << note << "\n";
  std::cout << comparison_markdown(comparison, a.spec.command_line) << "\noutputs: " << out
            << "/ (report.html, compare.md, compare.csv, compare_curve.csv, "
            << (plotter ? "figures/, " : "") << "runs/)\n";
  return report_failed_runs(comparison.rows);
}

struct CompareProblemsArguments {
  std::vector<std::string> given_empty;
  std::vector<std::string> plugins;
  ProblemComparisonSpec spec;
  std::string solvers;
  std::string out;
  bool quiet = false;
};

int compare_problems(CompareProblemsArguments& a) {
  reject_empty_flags(a.given_empty);
  a.spec.solvers = split_solver_choices(a.solvers, "--solvers");
  const Scenario scenario = load_scenario(a.spec.scenario_file, a.spec.overrides);
  const std::string out = a.out.empty() ? "runs/problems-" + scenario.name : a.out;
  a.spec.command_line =
      "skein compare-problems " + shell_word(a.spec.scenario_file.string()) +
      plugin_flags(a.plugins) + " --solvers " +
      shell_word(a.solvers) +
      (a.spec.reference.empty() ? "" : " --reference " + shell_word(a.spec.reference)) +
      " --every " + std::to_string(a.spec.every);
  for (const auto& set : a.spec.overrides) a.spec.command_line += " --set " + shell_word(set);
  a.spec.command_line += " --out " + shell_word(out);
  a.spec.reference_command =
      run_command_line({a.spec.scenario_file, a.plugins, a.spec.reference, a.spec.overrides, {}, {}});
  OutputFlags output;  // compare-problems has no --plot or --progress, only --quiet
  output.quiet = a.quiet;
  a.spec.progress = output.show_progress();
  const Registries registries = command_registries(a.plugins, &scenario);
  const ProblemComparison comparison =
      run_problem_comparison(a.spec, registries.problems, registries.solvers, out);
  std::cout << problem_comparison_markdown(comparison, a.spec.command_line) << "\noutputs: " << out
            << "/ (problems.md, problems.csv, reference/)\n";
  return exit_ok;
}

}  // namespace

Action add_compare_problems_command(CLI::App& app) {
  auto arguments = std::make_shared<CompareProblemsArguments>();
  CLI::App* command = app.add_subcommand(
      "compare-problems",
      "Solve the same local problems with several solvers while one steers the run; write "
      "problems.md and problems.csv");
  command->add_option("scenario", arguments->spec.scenario_file, "Scenario YAML file")->required();
  add_plugin_option(*command, arguments->plugins);
  command
      ->add_option("--solvers", arguments->solvers,
                   "Comma-separated solvers, each NAME (its defaults) or "
                   "'NAME{option: value, ...}'")
      ->required();
  command->add_option("--reference", arguments->spec.reference,
                      "Solver that steers the run (default: the scenario's, with its options)");
  command
      ->add_option("--every", arguments->spec.every,
                   "Compare at every K-th controller step (default 1)")
      ->check(CLI::Range(1, std::numeric_limits<int>::max()));
  command->add_option("--set", arguments->spec.overrides, "Override a scenario key (repeatable)");
  command->add_option("--out", arguments->out, "Output directory (default runs/problems-<name>)");
  command->add_option("--threads", arguments->spec.threads, "Agents solved in parallel")
      ->check(CLI::Range(0, std::numeric_limits<int>::max()));
  command->add_flag("--quiet", arguments->quiet, "No progress line on stderr");
  return [arguments, command] {
    arguments->given_empty = empty_flags(
        *command, {{"--reference", arguments->spec.reference}, {"--out", arguments->out}});
    return compare_problems(*arguments);
  };
}

Action add_compare_command(CLI::App& app) {
  auto arguments = std::make_shared<CompareArguments>();
  CLI::App* command = app.add_subcommand(
      "compare", "Run a scenario with several solvers and seeds; write compare.md and compare.csv");
  command->add_option("scenario", arguments->spec.scenario_file, "Scenario YAML file")->required();
  add_plugin_option(*command, arguments->plugins);
  command->add_option("--solvers", arguments->solvers,
                      "Comma-separated solvers, each NAME (the scenario's options if it names "
                      "NAME) or 'NAME{option: value, ...}' (default: the scenario's "
                      "compare.solvers)");
  command->add_option("--runs", arguments->spec.runs, "Seeds per solver (default 1)")
      ->check(CLI::Range(1, std::numeric_limits<int>::max()));
  command->add_option("--seed", arguments->seed, "First seed (default: the scenario's)");
  command->add_option("--set", arguments->spec.overrides, "Override a scenario key (repeatable)");
  command
      ->add_option("--curve-step", arguments->spec.curve_step,
                   "Each agent's local solve (counted from 0) whose convergence curves are "
                   "averaged (default 10: the controller step under DMPC alone)")
      ->check(CLI::Range(0, std::numeric_limits<int>::max()));
  command->add_option("--out", arguments->out, "Compare directory (default runs/compare-<name>)");
  command->add_option("--threads", arguments->spec.threads, "Agents solved in parallel")
      ->check(CLI::Range(0, std::numeric_limits<int>::max()));
  add_output_flags(*command, arguments->output);
  return [arguments, command] {
    arguments->given_empty = empty_flags(*command, {{"--solvers", arguments->solvers},
                                                    {"--seed", arguments->seed},
                                                    {"--out", arguments->out}});
    return compare(*arguments);
  };
}

}  // namespace skein::cli
