#include "skein/experiment/comparison.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string_view>

#include "skein/experiment/headline.hpp"
#include "skein/experiment/output_directory.hpp"
#include "skein/experiment/published_figures.hpp"
#include "skein/experiment/recorder.hpp"
#include "skein/experiment/report.hpp"
#include "skein/framework/error.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "skein/scenario/solver_choice.hpp"
#include "text_format.hpp"

namespace skein {

namespace fs = std::filesystem;

std::string comparison_run_name(const std::string& entry, std::uint64_t seed) {
  std::string name;
  for (const char c : entry) {
    if (c == ' ' || c == '}') continue;
    if (c == ':') {
      name += '-';  // "nlopt:slsqp" -> "nlopt-slsqp"; "crossover_rate: 0.9" -> "crossover_rate-0.9"
    } else if (c == '{' || c == ',') {
      name += '.';
    } else {
      const bool plain =
          std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
      name += plain ? c : '_';
    }
  }
  return name + "-seed" + std::to_string(seed);
}

namespace {

ComparisonRow summarise(const std::string& solver, std::uint64_t seed, const RunOutcome& outcome) {
  ComparisonRow row;
  row.solver = solver;
  row.seed = seed;
  row.agents = outcome.record.agent_count();
  std::vector<double> solve_times;
  double iterations = 0.0;
  double to_best = 0.0;
  for (const auto& d : outcome.record.decisions) {
    row.fell_back += d.fell_back ? 1 : 0;
    if (!d.solve) continue;
    ++row.solves;
    row.failed += d.solve->usable() ? 0 : 1;
    iterations += d.solve->iterations;
    to_best += d.solve->iterations_to_best;
    solve_times.push_back(d.solve->wall_time_s);
  }
  if (row.solves > 0) {
    row.mean_iterations = iterations / static_cast<double>(row.solves);
    row.mean_iterations_to_best = to_best / static_cast<double>(row.solves);
  }
  const Spread steps = spread_of(outcome.record.step_wall_times_s);
  row.step_time_median_s = steps.median;
  row.step_time_p95_s = steps.p95;
  row.solve_time_median_s = spread_of(solve_times).median;
  row.run_wall_time_s = outcome.record.wall_time_s;
  // The plugin's own separation metric when it has one (a mission counts only airborne
  // pairs), else the closest of any pair.
  const auto own = std::find_if(outcome.metrics.begin(), outcome.metrics.end(),
                                [](const Metric& m) { return m.name == "min_separation_m"; });
  row.min_separation_m =
      own != outcome.metrics.end() ? own->value : min_separation(outcome.record).min_distance_m;
  row.metrics = outcome.metrics;
  return row;
}

// One agent's solve number curve_step as its observer saw it, for the convergence curve.
struct CurveLog {
  int solves = 0;  // solves seen so far
  std::vector<double> log;
};

// The mean of logs of different lengths, each holding its last value past its end.
std::vector<double> mean_curve(const std::vector<std::vector<double>>& logs) {
  std::size_t length = 0;
  for (const auto& log : logs) length = std::max(length, log.size());
  std::vector<double> curve(length, 0.0);
  for (const auto& log : logs) {
    for (std::size_t g = 0; g < length; ++g) curve[g] += log[std::min(g, log.size() - 1)];
  }
  for (double& value : curve) value /= static_cast<double>(logs.size());
  return curve;
}

// A plugin metric of one run; NaN where the run has none or leaves it undefined.
double metric_of(const ComparisonRow& row, const std::string& name) {
  for (const auto& m : row.metrics) {
    if (m.name == name) return m.value;
  }
  return std::nan("");
}

// The plugin's metric names in the order the runs first report them, all of them or
// only those of the whole run (per-agent metrics are dotted: "path_length_m.uav3"). The
// plugin's own min_separation_m is the closest-pair column already and is left out.
std::vector<std::string> plugin_metric_names(const Comparison& c, bool whole_run_only) {
  std::vector<std::string> names;
  for (const auto& row : c.rows) {
    for (const auto& m : row.metrics) {
      if (m.name == "min_separation_m") continue;
      if (whole_run_only && m.name.find('.') != std::string::npos) continue;
      if (std::find(names.begin(), names.end(), m.name) == names.end()) names.push_back(m.name);
    }
  }
  return names;
}

void write_csv(const fs::path& file, const Comparison& c) {
  std::ofstream out(file);
  // The plugin's metrics follow the fixed columns.
  const std::vector<std::string> metric_names = plugin_metric_names(c, false);
  out << "solver,seed,agents,solves,failed,fell_back,mean_iterations,mean_iterations_to_best,"
         "step_time_median_s,step_time_p95_s,solve_time_median_s,run_wall_time_s,min_separation_m";
  for (const auto& name : metric_names) out << ',' << name;
  out << '\n';
  for (const auto& r : c.rows) {
    out << text::csv_field(r.solver) << ',' << r.seed << ',' << r.agents << ',' << r.solves << ','
        << r.failed << ',' << r.fell_back << ',' << text::csv_number(r.mean_iterations) << ','
        << text::csv_number(r.mean_iterations_to_best) << ','
        << text::csv_number(r.step_time_median_s) << ',' << text::csv_number(r.step_time_p95_s)
        << ',' << text::csv_number(r.solve_time_median_s) << ','
        << text::csv_number(r.run_wall_time_s) << ',' << text::csv_number(r.min_separation_m);
    for (const auto& name : metric_names) out << ',' << text::csv_number(metric_of(r, name));
    out << '\n';
  }
  if (!out) throw Error("failed writing " + file.string());
}

void write_curves(const fs::path& file, const Comparison& c) {
  std::ofstream out(file);
  out << "solver,step,generation,mean_best_cost\n";
  for (const auto& [solver, curve] : c.curves) {
    for (std::size_t g = 0; g < curve.size(); ++g) {
      out << text::csv_field(solver) << ',' << c.curve_step << ',' << g << ','
          << text::csv_number(curve[g]) << '\n';
    }
  }
  if (!out) throw Error("failed writing " + file.string());
}

void check_comparison_spec(const ComparisonSpec& spec, const SolverRegistry& solvers) {
  if (spec.solvers.empty()) throw InputError("--solvers needs at least one solver name");
  if (spec.runs < 1)
    throw InputError("--runs must be >= 1 (got " + std::to_string(spec.runs) + ")");
  if (spec.curve_step < 0) throw InputError("--curve-step must be >= 0");
  for (std::size_t i = 0; i < spec.solvers.size(); ++i) {
    const std::string& entry = spec.solvers[i];
    const SolverChoice choice = parse_solver_choice(entry, "--solvers");
    static_cast<void>(solvers.info(choice.name));  // unknown: error
    // Its options, checked now rather than an hour into the comparison.
    if (choice.with_options) static_cast<void>(solvers.make(choice.name, choice.options));
    // Each entry's runs live under runs/<entry>-seed<S>: an entry given twice would
    // write two runs into one directory.
    for (std::size_t j = 0; j < i; ++j) {
      if (spec.solvers[j] == entry) {
        throw InputError("--solvers lists " + quote_input(entry) + " twice; give each solver once");
      }
      if (comparison_run_name(spec.solvers[j], 0) == comparison_run_name(entry, 0)) {
        throw InputError("--solvers lists " + quote_input(spec.solvers[j]) + " and " +
                         quote_input(entry) + ", the same solver written twice; give each once");
      }
    }
  }
}

std::uint64_t first_seed_of(const ComparisonSpec& spec, const Scenario& base) {
  const std::uint64_t first_seed = spec.base_seed.value_or(base.seed);
  if (first_seed >
      std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(spec.runs - 1)) {
    throw InputError("--runs " + std::to_string(spec.runs) + " from seed " +
                     std::to_string(first_seed) + " would pass the largest seed (" +
                     std::to_string(std::numeric_limits<std::uint64_t>::max()) +
                     "); choose a smaller first seed");
  }
  return first_seed;
}

// Each agent's solve number curve_step (from 0): its controller step under DMPC alone,
// and still a DMPC step when a mission runs guidance in between. Taken in the record's
// (time, agent) order, as the curve's mean sums them.
void collect_curve_logs(const RunRecord& record, int curve_step,
                        std::map<int, CurveLog>& curve_logs,
                        std::vector<std::vector<double>>& logs) {
  std::vector<int> solves(static_cast<std::size_t>(record.agent_count()), 0);
  for (const auto& d : record.decisions) {
    if (!d.solve) continue;
    if (solves[static_cast<std::size_t>(d.agent_id)]++ != curve_step) continue;
    const auto caught = curve_logs.find(d.agent_id);
    if (caught != curve_logs.end() && !caught->second.log.empty()) {
      logs.push_back(std::move(caught->second.log));
    }
  }
}

// The runs of one comparison, each written into the staging directory as it ends.
class ComparisonRuns {
 public:
  ComparisonRuns(const ComparisonSpec& spec, const PluginRegistry& plugins,
                 const SolverRegistry& solvers, std::uint64_t first_seed, Comparison& comparison)
      : spec_(spec),
        plugins_(plugins),
        solvers_(solvers),
        first_seed_(first_seed),
        comparison_(comparison),
        total_(static_cast<int>(spec.solvers.size()) * spec.runs) {}

  // Every seed of one solver, and its mean convergence curve.
  void run_solver(const std::string& solver, const fs::path& staging) {
    std::vector<std::vector<double>> logs;  // at curve_step, every agent and run
    for (int r = 0; r < spec_.runs; ++r) {
      run_seed(solver, first_seed_ + static_cast<std::uint64_t>(r), staging, logs);
    }
    if (!logs.empty()) comparison_.curves[solver] = mean_curve(logs);
  }

 private:
  void run_seed(const std::string& solver, std::uint64_t seed, const fs::path& staging,
                std::vector<std::vector<double>>& logs) {
    const std::vector<std::string> sets = sets_for(solver);
    std::vector<std::string> overrides =
        solver_choice_overrides(parse_solver_choice(solver, "--solvers"));
    overrides.push_back("seed=" + std::to_string(seed));
    overrides.insert(overrides.end(), sets.begin(), sets.end());
    const Scenario scenario = load_scenario(spec_.scenario_file, overrides);
    // The record drops each solve's log (recorded_solve); each agent's solve number
    // curve_step is caught whole as it is solved. One slot per agent, made before the
    // run: the agents' observers run in parallel and each writes only its own.
    std::map<int, CurveLog> curve_logs;
    const auto catch_curve_log = [&](int agent_id) -> MpcController::ProblemObserver {
      CurveLog* slot = &curve_logs[agent_id];
      return [slot, step = spec_.curve_step](const MpcProblem&, const WarmStart&, std::uint64_t,
                                             int, const SolveResult& answer) {
        if (slot->solves++ == step) slot->log = answer.best_cost_log;
      };
    };
    ScenarioRun run(scenario, plugins_, solvers_, spec_.threads, catch_curve_log);
    const std::string label = "compare: " + solver + " seed " + std::to_string(seed) + " (" +
                              std::to_string(++done_) + "/" + std::to_string(total_) + ")";
    const auto observer = spec_.observe_run ? spec_.observe_run(label) : nullptr;
    RunOutcome outcome = run.run(observer.get());
    outcome.headline = run_headline(run.instance(), outcome.record, outcome.metrics);
    const std::string run_name = comparison_run_name(solver, seed);
    fs::create_directories(staging / "runs" / run_name);
    write_run_files(staging / "runs" / run_name, outcome,
                    spec_.run_command ? spec_.run_command(solver, seed, sets) : std::string());
    comparison_.rows.push_back(summarise(solver, seed, outcome));
    comparison_.agents = outcome.record.agent_count();
    collect_curve_logs(outcome.record, spec_.curve_step, curve_logs, logs);
  }

  // The --set assignments for one entry's runs: a `solver.options.X` assignment goes
  // only to a backend that has option X, and each one skipped is noted once.
  std::vector<std::string> sets_for(const std::string& entry) {
    const SolverInfo& info = solvers_.info(parse_solver_choice(entry, "--solvers").name);
    std::vector<std::string> sets;
    for (const std::string& set : spec_.overrides) {
      constexpr std::string_view prefix = "solver.options.";
      if (set.compare(0, prefix.size(), prefix) == 0) {
        const std::string option =
            set.substr(prefix.size(), set.find_first_of(".=", prefix.size()) - prefix.size());
        const bool has = std::any_of(info.options.begin(), info.options.end(),
                                     [&](const OptionInfo& o) { return o.name == option; });
        if (!has) {
          const std::string note =
              "--set " + set + " skipped for " + entry + ", which has no option '" + option + "'";
          if (std::find(comparison_.notes.begin(), comparison_.notes.end(), note) ==
              comparison_.notes.end()) {
            comparison_.notes.push_back(note);
          }
          continue;
        }
      }
      sets.push_back(set);
    }
    return sets;
  }

  const ComparisonSpec& spec_;
  const PluginRegistry& plugins_;
  const SolverRegistry& solvers_;
  const std::uint64_t first_seed_;
  Comparison& comparison_;
  const int total_;
  int done_ = 0;
};

}  // namespace

Comparison run_comparison(const ComparisonSpec& spec, const PluginRegistry& plugins,
                          const SolverRegistry& solvers, const fs::path& out) {
  check_comparison_spec(spec, solvers);
  check_output_directory(out, "compare.csv");
  const Scenario base = load_scenario(spec.scenario_file, spec.overrides);
  const std::uint64_t first_seed = first_seed_of(spec, base);

  Comparison comparison;
  comparison.scenario_name = base.name;
  comparison.curve_step = spec.curve_step;
  const ProblemPlugin& plugin = plugins.get(base.plugin);
  // The plugin's own columns and published figures, where it offers them.
  const auto* figures = dynamic_cast<const PublishedFiguresSource*>(&plugin);
  if (figures) comparison.headline = figures->headline_metrics();
  ComparisonRuns runs(spec, plugins, solvers, first_seed, comparison);
  write_directory_atomically(out, "compare.csv", [&](const fs::path& staging) {
    for (const auto& solver : spec.solvers) runs.run_solver(solver, staging);
    if (figures) comparison.published = figures->published_figures(comparison.agents);
    write_csv(staging / "compare.csv", comparison);
    write_curves(staging / "compare_curve.csv", comparison);
    {
      std::ofstream md(staging / "compare.md");
      md << comparison_markdown(comparison, spec.command_line);
      if (!md) throw Error("failed writing compare.md");
    }
    write_report(staging);
  });
  return comparison;
}

namespace {

std::string fixed(double value, int digits) { return text::fixed(value, digits); }

// Mean over a solver's rows of a row field or a plugin metric; NaN where undefined (a
// run whose metric is undefined, e.g. never formed, makes the mean undefined too).
template <class Get>
double mean_over(const std::vector<const ComparisonRow*>& rows, Get get) {
  double sum = 0.0;
  for (const auto* row : rows) sum += get(*row);
  return rows.empty() ? std::nan("") : sum / static_cast<double>(rows.size());
}

// A plugin metric that some runs leave undefined (e.g. a formation never formed): the
// mean over the runs that define it, and how many do.
// Four significant digits: for metrics whose scale the comparison does not know.
std::string significant(double value) {
  std::ostringstream out;
  out << std::setprecision(4) << value;
  return out.str();
}

template <class Format>
std::string mean_where_defined(const std::vector<const ComparisonRow*>& rows,
                               const std::string& name, Format format) {
  double sum = 0.0;
  std::size_t defined = 0;
  for (const auto* row : rows) {
    const double value = metric_of(*row, name);
    if (std::isnan(value)) continue;
    sum += value;
    ++defined;
  }
  if (defined == 0) return "never";
  const std::string mean = format(sum / static_cast<double>(defined));
  if (defined == rows.size()) return mean;
  return mean + " (" + std::to_string(defined) + " of " + std::to_string(rows.size()) + ")";
}

// A comparison's rows by solver, the solvers in the order they first appear.
struct RowsBySolver {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const ComparisonRow*>> rows;
};

RowsBySolver rows_by_solver(const Comparison& c) {
  RowsBySolver by;
  for (const auto& row : c.rows) {
    if (by.rows[row.solver].empty()) by.order.push_back(row.solver);
    by.rows[row.solver].push_back(&row);
  }
  return by;
}

void write_results_table(std::ostream& md, const Comparison& c, RowsBySolver& by) {
  md << "| solver | iterations to best | iterations run |";
  for (const auto& headline : c.headline) md << " " << headline.heading << " |";
  md << " closest pair, any run (m) | decision step median / p95 (ms) | one solve, median (ms) | "
        "run (s) "
        "| failed / fell back |\n|---|---|---|";
  for (std::size_t i = 0; i < c.headline.size(); ++i) md << "---|";
  md << "---|---|---|---|---|\n";
  for (const auto& solver : by.order) {
    const auto& rows = by.rows[solver];
    md << "| " << solver << " | "
       << fixed(mean_over(rows, [](auto& r) { return r.mean_iterations_to_best; }), 1) << " | "
       << fixed(mean_over(rows, [](auto& r) { return r.mean_iterations; }), 1) << " |";
    for (const auto& headline : c.headline) {
      md << " " << mean_where_defined(rows, headline.metric, [&](double v) {
        return fixed(v, headline.digits);
      }) << " |";
    }
    double closest = std::numeric_limits<double>::infinity();
    for (const auto* row : rows) closest = std::min(closest, row->min_separation_m);
    md << " " << fixed(closest, 2) << " | "
       << fixed(1e3 * mean_over(rows, [](auto& r) { return r.step_time_median_s; }), 1) << " / "
       << fixed(1e3 * mean_over(rows, [](auto& r) { return r.step_time_p95_s; }), 1) << " | "
       << fixed(1e3 * mean_over(rows, [](auto& r) { return r.solve_time_median_s; }), 2) << " | "
       << fixed(mean_over(rows, [](auto& r) { return r.run_wall_time_s; }), 2) << " | "
       << fixed(mean_over(rows, [](auto& r) { return static_cast<double>(r.failed); }), 0) << " / "
       << fixed(mean_over(rows, [](auto& r) { return static_cast<double>(r.fell_back); }), 0)
       << " |\n";
  }
}

// Every whole-run metric the problem reports, a row each, the solvers side by side.
void write_metrics_table(std::ostream& md, const Comparison& c, RowsBySolver& by) {
  const std::vector<std::string> names = plugin_metric_names(c, true);
  if (names.empty()) return;
  md << "\n## The problem's metrics\n\nMeans over the runs of each metric the problem "
        "reports for the whole run (`compare.csv` has each run's, and each run's summary.json "
        "the per-agent ones too).\n\n| metric |";
  for (const auto& solver : by.order) md << " " << solver << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < by.order.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& name : names) {
    md << "| `" << name << "` |";
    for (const auto& solver : by.order) {
      md << " " << mean_where_defined(by.rows[solver], name, significant) << " |";
    }
    md << "\n";
  }
}

// The published iteration claims that this comparison ran both sides of.
void write_iteration_claims(std::ostream& md, const PublishedFigures& published, RowsBySolver& by) {
  for (const auto& claim : published.iteration_claims) {
    if (!by.rows.count(claim.solver) || !by.rows.count(claim.baseline)) continue;
    const auto to_best = [](auto& r) { return r.mean_iterations_to_best; };
    const double baseline = mean_over(by.rows[claim.baseline], to_best);
    const double solver = mean_over(by.rows[claim.solver], to_best);
    md << "\n"
       << claim.solver << " reaches its best after "
       << fixed(100.0 * (baseline - solver) / baseline, 1) << " % fewer iterations than "
       << claim.baseline << " on average (published: " << claim.claim << ").\n";
  }
}

void write_published_table(std::ostream& md, const PublishedFigures& published,
                           const std::vector<std::string>& order) {
  if (published.heading.empty()) return;
  md << "\n## " << published.heading << "\n\n" << published.source << "\n\n| solver |";
  for (const auto& column : published.columns) md << " " << column << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < published.columns.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& solver : order) {
    md << "| " << solver << " |";
    const auto it = published.by_solver.find(solver);
    for (std::size_t i = 0; i < published.columns.size(); ++i) {
      const bool have = it != published.by_solver.end() && i < it->second.size();
      md << " " << (have ? it->second[i] : std::string("-")) << " |";
    }
    md << "\n";
  }
  for (const auto& note : published.notes) md << "\n" << note << "\n";
}

void write_convergence_table(std::ostream& md, const Comparison& c,
                             const std::vector<std::string>& order) {
  md << "\n## Convergence at local solve " << c.curve_step << " of each agent (Fig. 9a)\n\n"
     << "Mean best cost after each generation over every agent and run "
        "(`compare_curve.csv` has every generation).\n\n| generation |";
  for (const auto& solver : order) md << " " << solver << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < order.size(); ++i) md << "---|";
  md << "\n";
  for (const std::size_t g : {0, 10, 25, 50, 100, 150, 200, 300}) {
    md << "| " << g << " |";
    for (const auto& solver : order) {
      const auto it = c.curves.find(solver);
      const bool have = it != c.curves.end() && !it->second.empty();
      md << " " << (have ? fixed(it->second[std::min(g, it->second.size() - 1)], 1) : "n/a")
         << " |";
    }
    md << "\n";
  }
}

}  // namespace

std::string comparison_markdown(const Comparison& c, const std::string& command_line) {
  RowsBySolver by = rows_by_solver(c);
  std::ostringstream md;
  md << "# Comparison: " << c.scenario_name << "\n\n";
  if (!command_line.empty()) md << "Command: `" << command_line << "`\n\n";
  const std::size_t runs = by.order.empty() ? 0 : by.rows[by.order[0]].size();
  md << c.agents << " agents; " << runs << " run(s) per solver, seeds "
     << (c.rows.empty() ? 0 : c.rows.front().seed) << " on; means over the runs. Times are "
     << "wall-clock on the machine that ran this.\n\n";
  for (const std::string& note : c.notes) md << "Note: " << note << ".\n\n";
  write_results_table(md, c, by);
  md << "\nIterations are means per local solve: generations for the evolutionary backends, "
        "objective evaluations for nlopt:*, interior-point iterations for ipopt. The "
        "closest pair is the plugin's `min_separation_m` where it reports one (a formation "
        "mission counts only airborne pairs); the decision step is timed at the ticks where "
        "some agent ran its optimiser.\n";
  md << "\nThe problem's own columns, here and below, are means over the runs where the "
        "metric is defined; \"(k of R)\" says how many runs that was, \"never\" that none.\n";
  write_metrics_table(md, c, by);
  write_iteration_claims(md, c.published, by);
  write_published_table(md, c.published, by.order);
  write_convergence_table(md, c, by.order);
  return md.str();
}

}  // namespace skein
