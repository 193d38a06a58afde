#include "skein/experiment/problem_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <tuple>

#include "skein/experiment/output_directory.hpp"
#include "skein/experiment/recorder.hpp"
#include "skein/framework/error.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "skein/scenario/solver_choice.hpp"
#include "text_format.hpp"

namespace skein {

namespace fs = std::filesystem;

namespace {

constexpr double kReachedBest = 1e-6;  // relative excess counted as the best answer

// One agent's copies of the compared solvers and what they answered. Each agent's
// problems are solved on the thread that runs that agent, so nothing here is shared.
struct AgentShadows {
  std::vector<std::unique_ptr<Solver>> solvers;  // [i] for spec.solvers[i]
  std::vector<ProblemSolve> solves;
};

ProblemSolve record(int step, int agent, const std::string& solver, const SolveResult& r) {
  ProblemSolve s;
  s.step = step;
  s.agent = agent;
  s.solver = solver;
  s.status = r.status;
  s.cost = r.usable() ? r.cost : std::nan("");
  s.constraint_violation = r.constraint_violation;
  s.wall_time_s = r.wall_time_s;
  s.evaluations = r.evaluations;
  return s;
}

// Excess of every answer over the best usable answer to the same problem.
void score(std::vector<ProblemSolve>& solves) {
  std::map<std::pair<int, int>, double> best;
  for (const auto& s : solves) {
    if (std::isnan(s.cost)) continue;
    const auto key = std::make_pair(s.step, s.agent);
    const auto it = best.find(key);
    if (it == best.end() || s.cost < it->second) best[key] = s.cost;
  }
  for (auto& s : solves) {
    const auto it = best.find({s.step, s.agent});
    s.excess = std::isnan(s.cost) || it == best.end()
                   ? std::nan("")
                   : (s.cost - it->second) / std::max(std::abs(it->second), 1.0);
  }
}

ProblemSummary summarise(const std::string& solver, const std::vector<ProblemSolve>& solves) {
  ProblemSummary summary;
  summary.solver = solver;
  std::vector<double> excess;
  std::vector<double> times;
  double evaluations = 0.0;
  for (const auto& s : solves) {
    if (s.solver != solver) continue;
    ++summary.problems;
    times.push_back(s.wall_time_s);
    evaluations += static_cast<double>(s.evaluations);
    if (std::isnan(s.excess)) continue;
    ++summary.usable;
    summary.reached_best += s.excess <= kReachedBest ? 1 : 0;
    excess.push_back(s.excess);
  }
  const Spread e = spread_of(excess);
  summary.median_excess = excess.empty() ? std::nan("") : e.median;
  summary.p95_excess = excess.empty() ? std::nan("") : e.p95;
  summary.max_excess = excess.empty() ? std::nan("") : e.max;
  summary.median_solve_time_s = spread_of(times).median;
  summary.mean_evaluations =
      summary.problems ? evaluations / static_cast<double>(summary.problems) : 0.0;
  return summary;
}

void write_csv(const fs::path& file, const ProblemComparison& c) {
  std::ofstream out(file);
  out << "step,agent,solver,status,cost,excess,constraint_violation,wall_time_s,evaluations\n";
  for (const auto& s : c.solves) {
    out << s.step << ',' << s.agent << ',' << text::csv_field(s.solver) << ','
        << to_string(s.status) << ',' << text::csv_number(s.cost) << ','
        << text::csv_number(s.excess) << ',' << text::csv_number(s.constraint_violation) << ','
        << text::csv_number(s.wall_time_s) << ',' << s.evaluations << '\n';
  }
  if (!out) throw Error("failed writing " + file.string());
}

std::string scientific(double value) {
  if (std::isnan(value)) return "n/a";
  std::ostringstream out;
  out << std::scientific << std::setprecision(1) << value;
  return out.str();
}

}  // namespace

ProblemComparison run_problem_comparison(const ProblemComparisonSpec& spec,
                                         const PluginRegistry& plugins,
                                         const SolverRegistry& solvers, const fs::path& out) {
  if (spec.solvers.empty()) throw InputError("--solvers needs at least one solver name");
  if (spec.every < 1) {
    throw InputError("--every must be >= 1 (got " + std::to_string(spec.every) + ")");
  }
  check_output_directory(out, "problems.csv");
  const Scenario base = load_scenario(spec.scenario_file, spec.overrides);
  const std::string reference = spec.reference.empty() ? base.solver : spec.reference;
  // Without --reference the scenario's own solver steers, with its options.
  std::vector<std::string> overrides;
  if (!spec.reference.empty()) overrides.push_back(solver_override(reference));
  overrides.insert(overrides.end(), spec.overrides.begin(), spec.overrides.end());
  const Scenario scenario = load_scenario(spec.scenario_file, overrides);
  // Each compared solver as if it steered the run: unknown names, and solvers that
  // cannot take the problem's constraints, are refused before anything runs.
  // Each entry "NAME" (its defaults) or "NAME{option: value, ...}".
  std::vector<SolverChoice> choices;
  for (const auto& entry : spec.solvers) choices.push_back(parse_solver_choice(entry, "--solvers"));
  for (const SolverChoice& choice : choices) {
    // The backend's defaults, not the scenario's options, then the entry's options: the
    // solver make() builds below.
    std::vector<std::string> as_reference = solver_choice_overrides(choice);
    as_reference.front() = solver_override(choice.name);
    as_reference.insert(as_reference.end(), spec.overrides.begin(), spec.overrides.end());
    ScenarioRun check(load_scenario(spec.scenario_file, as_reference), plugins, solvers, 1);
  }

  ProblemComparison comparison;
  comparison.scenario_name = scenario.name;
  comparison.reference = reference;
  std::vector<std::unique_ptr<AgentShadows>> shadows;
  const auto observers = [&](int agent_id) -> MpcController::ProblemObserver {
    if (static_cast<int>(shadows.size()) <= agent_id) shadows.resize(agent_id + 1);
    shadows[agent_id] = std::make_unique<AgentShadows>();
    AgentShadows* mine = shadows[agent_id].get();
    for (const SolverChoice& choice : choices) {
      mine->solvers.push_back(solvers.make(choice.name, choice.options));
    }
    return [mine, &spec, reference, agent_id](const MpcProblem& problem, const WarmStart& warm,
                                              std::uint64_t seed, int step,
                                              const SolveResult& answer) {
      if (step % spec.every != 0) return;
      mine->solves.push_back(record(step, agent_id, reference + " (reference)", answer));
      for (std::size_t i = 0; i < spec.solvers.size(); ++i) {
        mine->solves.push_back(
            record(step, agent_id, spec.solvers[i], mine->solvers[i]->solve(problem, warm, seed)));
      }
    };
  };
  ScenarioRun run(scenario, plugins, solvers, spec.threads, observers);
  if (spec.progress) {
    std::cerr << "compare-problems: " << reference << " steers " << run.agent_count() << " agents; "
              << spec.solvers.size() << " solvers on every "
              << (spec.every == 1 ? std::string("step") : std::to_string(spec.every) + "th step")
              << "\n";
  }
  const RunOutcome outcome = run.run();
  comparison.agents = outcome.record.agent_count();
  for (const auto& agent : shadows) {
    if (!agent) continue;
    comparison.solves.insert(comparison.solves.end(), agent->solves.begin(), agent->solves.end());
  }
  // By problem; within one, the reference first and the solvers as listed.
  std::stable_sort(comparison.solves.begin(), comparison.solves.end(),
                   [](const auto& a, const auto& b) {
                     return std::tie(a.step, a.agent) < std::tie(b.step, b.agent);
                   });
  score(comparison.solves);
  comparison.summaries.push_back(summarise(reference + " (reference)", comparison.solves));
  comparison.problems = comparison.summaries.front().problems;
  for (const auto& name : spec.solvers) {
    comparison.summaries.push_back(summarise(name, comparison.solves));
  }

  write_directory_atomically(out, "problems.csv", [&](const fs::path& staging) {
    write_csv(staging / "problems.csv", comparison);
    std::ofstream md(staging / "problems.md");
    md << problem_comparison_markdown(comparison, spec.command_line);
    if (!md) throw Error("failed writing problems.md");
    fs::create_directories(staging / "reference");
    write_run_files(staging / "reference", outcome, spec.reference_command);
  });
  return comparison;
}

std::string problem_comparison_markdown(const ProblemComparison& c,
                                        const std::string& command_line) {
  std::ostringstream md;
  md << "# " << c.scenario_name << ": solvers on the same local problems\n\n"
     << c.reference << " steers the run (" << c.agents << " agents); at each sampled step every "
     << "solver below solves each agent's problem from the same warm start with the same seed. "
     << c.problems << " problems. Excess is (cost - best) / max(|best|, 1), best over every "
     << "solver's usable answer to that problem.\n\n"
     << "| solver | usable | reached best | median excess | p95 excess | max excess | "
        "median solve (ms) | mean evaluations |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : c.summaries) {
    md << "| " << s.solver << " | " << s.usable << "/" << s.problems << " | "
       << text::fixed(s.problems ? 100.0 * s.reached_best / s.problems : std::nan(""), 1) << " % | "
       << scientific(s.median_excess) << " | " << scientific(s.p95_excess) << " | "
       << scientific(s.max_excess) << " | " << text::fixed(1e3 * s.median_solve_time_s, 2) << " | "
       << text::fixed(s.mean_evaluations, 0) << " |\n";
  }
  if (!command_line.empty()) md << "\nReproduce: `" << command_line << "`\n";
  return md.str();
}

}  // namespace skein
