// skein run SCENARIO [--plugin LIB] [--solver NAME] [--set key=value ...] [--seed S]
//           [--out DIR] [--plot]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "commands.hpp"
#include "plotting.hpp"
#include "processes.hpp"
#include "progress.hpp"
#include "registries.hpp"
#include "skein/experiment/headline.hpp"
#include "skein/experiment/recorder.hpp"
#include "skein/experiment/result_text.hpp"
#include "skein/framework/error.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "skein/scenario/solver_choice.hpp"

namespace skein::cli {

namespace {

struct RunArguments {
  std::string scenario;
  std::vector<std::string> plugins;
  std::string solver;
  std::vector<std::string> given_empty;  // flags given as '': an error, not the default
  std::vector<std::string> sets;
  std::string seed;
  std::string out;
  int threads = 0;
  OutputFlags output;
  std::string command_line;
};

std::string seconds(double value) {
  std::ostringstream text;
  if (value < 1e-3) {
    text << std::fixed << std::setprecision(1) << value * 1e6 << " us";
  } else if (value < 1.0) {
    text << std::fixed << std::setprecision(2) << value * 1e3 << " ms";
  } else {
    text << std::fixed << std::setprecision(2) << value << " s";
  }
  return text.str();
}

std::string byte_text(long long bytes) {
  std::ostringstream text;
  if (bytes < 10'000) {
    text << bytes << " B";
  } else if (bytes < 10'000'000) {
    text << std::fixed << std::setprecision(1) << static_cast<double>(bytes) / 1e3 << " kB";
  } else {
    text << std::fixed << std::setprecision(1) << static_cast<double>(bytes) / 1e6 << " MB";
  }
  return text.str();
}

// Counted in characters, not bytes: the degree sign is two bytes of UTF-8.
std::size_t characters(const std::string& text) {
  std::size_t count = 0;
  for (const char c : text) count += (static_cast<unsigned char>(c) & 0xC0) != 0x80 ? 1 : 0;
  return count;
}

std::string padded(const std::string& text, std::size_t width) {
  const std::size_t length = characters(text);
  return text + std::string(width > length ? width - length : 0, ' ');
}

// The terminal lists at most this many metrics and warnings; a large fleet has one of
// each per vehicle (100 000 path lengths), and summary.json and report.html keep them all.
constexpr std::size_t kMetricLines = 200;
constexpr std::size_t kWarningLines = 20;

// The headline in words, then the metrics rounded for reading (exact in summary.json).
void print_results(const RunOutcome& outcome) {
  std::size_t label_width = 0;
  std::size_t value_width = 0;
  std::vector<std::string> values;
  for (const HeadlineResult& result : outcome.headline) {
    values.push_back(headline_value_text(result));
    label_width = std::max(label_width, characters(result.label));
    // A value in words ("never in the run's 85 s") sets no column for the numbers.
    const std::size_t value_length = characters(values.back());
    if (value_length <= 10) value_width = std::max(value_width, value_length);
  }
  if (!outcome.headline.empty()) std::cout << "results\n";
  for (std::size_t i = 0; i < outcome.headline.size(); ++i) {
    const HeadlineResult& result = outcome.headline[i];
    std::cout << "  " << padded(result.label, label_width) << "  ";
    if (result.note.empty()) {
      std::cout << values[i] << "\n";
    } else {
      std::cout << padded(values[i], value_width) << "  (" << result.note << ")\n";
    }
  }
  if (outcome.metrics.empty()) return;
  const std::size_t shown = std::min(outcome.metrics.size(), kMetricLines);
  std::size_t name_width = 0;
  for (std::size_t m = 0; m < shown; ++m) {
    name_width = std::max(name_width, outcome.metrics[m].name.size());
  }
  std::cout << "all metrics (rounded; exact in summary.json)\n";
  for (std::size_t m = 0; m < shown; ++m) {
    const auto& metric = outcome.metrics[m];
    std::cout << "  " << padded(metric.name, name_width) << "  " << metric_value_text(metric.value)
              << "\n";
  }
  if (shown < outcome.metrics.size()) {
    std::cout << "  ... and " << outcome.metrics.size() - shown
              << " more (summary.json and report.html list every metric)\n";
  }
}

// The loop's own work beside the decision step it serves, and how many senders each
// decision held: what grows with the neighbours, not with the fleet.
void print_loop_work(const RunRecord& record, const Spread& per_step) {
  const Spread own = spread_of(record.loop_wall_times_s);
  const Spread neighbours = neighbours_heard_spread(record);
  std::cout << "loop        own work per decision step median " << seconds(own.median);
  if (per_step.median > 0.0) {
    std::ostringstream share;
    share << std::fixed << std::setprecision(1) << 100.0 * own.median / per_step.median;
    std::cout << " (" << share.str() << " % of the step)";
  }
  std::cout << "; neighbours heard per decision median " << neighbours.median << ", max "
            << neighbours.max << "\n";
}

// Each process's share of a shared run, least to most over the processes (a run may
// have hundreds): the agents it owned at the end, and a decision step's bytes sent
// (without the records gathered at the end) and halo predictions received.
void print_process_shares(const RunRecord& record) {
  if (record.process_shares.empty()) return;
  const auto steps = static_cast<double>(std::max<std::size_t>(1, record.step_wall_times_s.size()));
  std::vector<double> agents;
  std::vector<double> sent;
  std::vector<double> halo;
  for (const auto& share : record.process_shares) {
    agents.push_back(share.agents_at_end);
    sent.push_back(static_cast<double>(share.bytes_sent - share.record_bytes_sent) / steps);
    halo.push_back(static_cast<double>(share.halo_predictions) / steps);
  }
  const auto range = [](std::vector<double> values, auto text) {
    const auto [least, most] = std::minmax_element(values.begin(), values.end());
    const std::string low = text(*least);
    const std::string high = text(*most);
    return low == high ? low : low + " to " + high;
  };
  const auto whole = [](double v) { return std::to_string(std::llround(v)); };
  const auto bytes = [](double v) { return byte_text(std::llround(v)); };
  std::cout << "a process   " << range(agents, whole) << " agents at the end; sends "
            << range(sent, bytes) << " and receives " << range(halo, whole)
            << " predictions (its halo) per decision step\n";
}

// The summary: results only, on stdout. `shared`: the run was shared between processes;
// `plotted`: out/figures/ was drawn.
void print_summary(const RunOutcome& outcome, bool shared, const std::string& out, bool plotted) {
  const RunRecord& record = outcome.record;
  std::vector<double> solve_times;
  int fallbacks = 0;
  int refused = 0;
  for (const auto& d : record.decisions) {
    if (d.solve) solve_times.push_back(d.solve->wall_time_s);
    fallbacks += d.fell_back ? 1 : 0;
    refused += d.refused ? 1 : 0;
  }
  const Spread per_agent = spread_of(solve_times);
  const Spread per_step = spread_of(record.step_wall_times_s);
  std::cout << "scenario    " << outcome.scenario_name << " (plugin " << outcome.plugin << ")\n"
            << "solver      " << outcome.solver << ", seed " << outcome.seed << "\n"
            << "agents      " << record.agent_count() << ", " << outcome.duration_s
            << " s simulated in " << record.tick_count() - 1 << " ticks of "
            << outcome.base_period_s << " s, horizon " << outcome.horizon.steps << " x "
            << outcome.horizon.dt_s << " s\n"
            << "wall time   " << seconds(record.wall_time_s);
  if (solve_times.empty()) {
    std::cout << "; no optimiser ran\n";
  } else {
    std::cout << "; per agent solve median " << seconds(per_agent.median) << ", p95 "
              << seconds(per_agent.p95) << "; per decision step median " << seconds(per_step.median)
              << "\n";
  }
  std::cout << "solves      " << solve_times.size() << ", fell back " << fallbacks << "\n";
  if (!solve_times.empty()) print_loop_work(record, per_step);
  if (shared) {
    const auto steps = static_cast<long long>(record.step_wall_times_s.size());
    long long records = 0;  // the records (decisions and tracks) gathered on process 0 at the end
    for (const auto& share : record.process_shares) records += share.record_bytes_sent;
    std::cout << "processes   " << outcome.transport << "; " << byte_text(record.bytes_exchanged)
              << " exchanged";
    if (steps > 0) {
      std::cout << ", " << byte_text((record.bytes_exchanged - records) / steps)
                << " per decision step";
    }
    std::cout << ", " << byte_text(records) << " of records at the end; " << record.agents_moved
              << " agent moves between processes\n";
    print_process_shares(record);
  }
  const std::size_t warnings_shown = std::min(outcome.warnings.size(), kWarningLines);
  for (std::size_t w = 0; w < warnings_shown; ++w) {
    std::cout << "warning     " << outcome.warnings[w] << "\n";
  }
  if (warnings_shown < outcome.warnings.size()) {
    std::cout << "warning     ... and " << outcome.warnings.size() - warnings_shown
              << " more (summary.json lists every warning)\n";
  }
  if (outcome.faults != "no faults") {
    std::cout << "faults      " << outcome.faults << "; " << record.messages_lost << " of "
              << record.messages_lost + record.messages_delivered << " broadcasts not heard\n";
  }
  if (outcome.safety != "none") {
    std::cout << "safety      " << outcome.safety << "; " << refused
              << " proposals refused (the committed plan flew on)\n";
  }
  print_results(outcome);
  std::cout << "outputs     " << out
            << "/ (report.html, trajectories.csv, controls.csv, solver_stats.csv, events.csv, "
            << "step_times.csv, summary.json, scenario.yaml"
            << (outcome.step_metrics.columns.empty() ? "" : ", metrics.csv")
            << (plotted ? ", figures/" : "") << ")\n";
}

int run(const RunArguments& a) {
  // --solver NAME keeps the scenario's options when it names NAME already, and else
  // replaces its solver, options included (they belong to the other backend);
  // --solver 'NAME{k: v}' then sets k. --set applies after, in order.
  std::vector<std::string> overrides;
  reject_empty_flags(a.given_empty);
  if (!a.solver.empty()) {
    for (std::string& set : solver_choice_overrides(parse_solver_choice(a.solver, "--solver"))) {
      overrides.push_back(std::move(set));
    }
  }
  if (!a.seed.empty()) overrides.push_back("seed=" + a.seed);
  overrides.insert(overrides.end(), a.sets.begin(), a.sets.end());
  const Scenario scenario = load_scenario(a.scenario, overrides);

  const std::string out = a.out.empty() ? "runs/" + scenario.name : a.out;
  // Shared between MPI ranks, rank 0 alone writes, plots and speaks; every rank runs.
  const Processes& ranks = processes();
  if (ranks.speaks()) check_run_directory_target(out);
  // Plotting is checked before the run, so that a missing matplotlib fails in a second.
  std::optional<PlotTool> plotter;
  if (a.output.plot && ranks.speaks()) plotter = find_plot_tool();
  const Registries registries = command_registries(a.plugins, &scenario);
  ScenarioRun run(scenario, registries.problems, registries.solvers, a.threads, {},
                  ranks.transport);
  RunOutcome outcome;
  {
    ProgressDisplay progress(scenario.name, a.output.show_progress() && ranks.speaks());
    outcome = run.run(&progress);
    // Only process 0 holds the whole record (RunRecord::holds_whole_run).
    if (ranks.speaks())
      outcome.headline = run_headline(run.instance(), outcome.record, outcome.metrics);
  }
  if (!ranks.speaks()) return exit_ok;
  const auto seed = a.seed.empty() ? std::nullopt : std::optional<std::uint64_t>(scenario.seed);
  write_run_directory(out, outcome,
                      run_command_line({a.scenario, a.plugins, a.solver, a.sets, seed, out}));
  if (plotter) plot_directories(*plotter, {out});

  print_summary(outcome, ranks.shared(), out, plotter.has_value());
  const SolveFailures failures = solve_failures(outcome.record);
  if (failures.too_many()) {
    std::cerr << "skein: failed: " << failures.describe() << "; more than "
              << static_cast<int>(100 * max_failed_solve_share)
              << " % of the solves failed, so the run directory " << out
              << "/ describes the fallback, not the solver\n";
    return exit_failure;
  }
  return exit_ok;
}

}  // namespace

Action add_run_command(CLI::App& app) {
  auto arguments = std::make_shared<RunArguments>();
  CLI::App* command = app.add_subcommand("run", "Run a scenario and write its run directory");
  command->add_option("scenario", arguments->scenario, "Scenario YAML file")->required();
  add_plugin_option(*command, arguments->plugins);
  command->add_option("--solver", arguments->solver,
                      "Solver backend by name: NAME keeps the scenario's options if it names "
                      "NAME already; 'NAME{option: value, ...}' sets options over that");
  command
      ->add_option("--set", arguments->sets,
                   "Override a scenario key: --set horizon.steps=10 (repeatable)")
      ->allow_extra_args(false);
  command->add_option("--seed", arguments->seed, "Scenario seed (replaces the file's)");
  command->add_option("--out", arguments->out, "Run directory (default runs/<scenario name>)");
  command
      ->add_option("--threads", arguments->threads,
                   "Agents solved in parallel (default: all cores); results do not depend on it")
      ->check(CLI::Range(0, std::numeric_limits<int>::max()));
  add_output_flags(*command, arguments->output);
  return [arguments, command] {
    arguments->given_empty = empty_flags(
        *command,
        {{"--solver", arguments->solver}, {"--seed", arguments->seed}, {"--out", arguments->out}});
    return run(*arguments);
  };
}

}  // namespace skein::cli
