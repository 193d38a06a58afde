#include "skein/experiment/recorder.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "skein/experiment/report.hpp"
#include "skein/framework/error.hpp"
#include "text_format.hpp"

namespace skein {

namespace fs = std::filesystem;

namespace {

std::string field(const std::string& text) { return text::csv_field(text); }

std::ofstream open_for_writing(const fs::path& file) {
  std::ofstream out(file);
  if (!out) throw Error("cannot write " + file.string());
  return out;
}

void finish(std::ofstream& out, const fs::path& file) {
  out.flush();
  if (!out) throw Error("failed writing " + file.string());
}

// Per-agent matrix series (states or controls) as one CSV: one row per agent and tick.
void write_series(const fs::path& file, const RunRecord& record, const std::vector<Track>& series,
                  bool states) {
  auto out = open_for_writing(file);
  // Agents may have different dynamics: the header is the union, first agent's order.
  std::vector<std::string> columns;
  for (const auto& agent : record.agents) {
    for (const auto& name : *(states ? agent.state_names : agent.control_names)) {
      bool seen = false;
      for (const auto& existing : columns) seen = seen || existing == name;
      if (!seen) columns.push_back(name);
    }
  }
  out << "time_s,agent,name";
  for (const auto& column : columns) out << ',' << field(column);
  out << '\n';
  for (int t = 0; t < record.tick_count(); ++t) {
    for (const auto& agent : record.agents) {
      const auto& names = *(states ? agent.state_names : agent.control_names);
      const Track::View values = series[agent.id][t];
      out << text::shortest(record.times_s[t]) << ',' << agent.id << ',' << field(agent.name);
      for (const auto& column : columns) {
        out << ',';
        for (std::size_t c = 0; c < names.size(); ++c) {
          if (names[c] == column) out << text::shortest(values[static_cast<Eigen::Index>(c)]);
        }
      }
      out << '\n';
    }
  }
  finish(out, file);
}

void write_solver_stats(const fs::path& file, const RunRecord& record) {
  auto out = open_for_writing(file);
  out << "step,time_s,agent,controller,status,cost,iterations,iterations_to_best,evaluations,"
         "wall_time_s,constraint_violation,fell_back,message\n";
  for (const auto& d : record.decisions) {
    out << d.step << ',' << text::shortest(d.time_s) << ',' << d.agent_id << ','
        << field(d.controller);
    if (d.solve) {
      const SolveResult& s = *d.solve;
      out << ',' << to_string(s.status) << ',' << text::shortest(s.cost) << ',' << s.iterations
          << ',' << s.iterations_to_best << ',' << s.evaluations << ','
          << text::shortest(s.wall_time_s) << ',' << text::shortest(s.constraint_violation);
    } else {
      out << ",none,,,,,,";
    }
    out << ',' << (d.fell_back ? 1 : 0) << ',' << field(d.solve ? d.solve->message : "") << '\n';
  }
  finish(out, file);
}

// One row per event a controller reported, in time order.
void write_events(const fs::path& file, const RunRecord& record) {
  auto out = open_for_writing(file);
  out << "time_s,agent,name,event\n";
  for (const auto& d : record.decisions) {
    for (const auto& event : d.events) {
      out << text::shortest(d.time_s) << ',' << d.agent_id << ','
          << field(record.agents[static_cast<std::size_t>(d.agent_id)].name) << ',' << field(event)
          << '\n';
    }
  }
  finish(out, file);
}

void write_metric_table(const fs::path& file, const MetricTable& table) {
  auto out = open_for_writing(file);
  for (std::size_t c = 0; c < table.columns.size(); ++c)
    out << (c ? "," : "") << field(table.columns[c]);
  out << '\n';
  for (const auto& row : table.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << text::shortest(row[c]);
    out << '\n';
  }
  finish(out, file);
}

void write_text_file(const fs::path& file, const std::string& text) {
  auto out = open_for_writing(file);
  out << text;
  finish(out, file);
}

nlohmann::ordered_json spread_json(const Spread& s) {
  return {{"median", s.median}, {"p95", s.p95}, {"max", s.max}};
}

// JSON has no infinity; a run with one agent has no separation.
nlohmann::ordered_json finite_or_null(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

// How the decisions went: solves, failures, fall-backs, safety refusals, evaluations,
// and the spread of solve and decision-step times.
void add_decisions(nlohmann::ordered_json& summary, const RunRecord& record) {
  std::vector<double> solve_times;
  long long failed = 0;
  long long fallbacks = 0;
  long long refused = 0;
  long long evaluations = 0;
  for (const auto& d : record.decisions) {
    fallbacks += d.fell_back ? 1 : 0;
    refused += d.refused ? 1 : 0;
    if (!d.solve) continue;
    solve_times.push_back(d.solve->wall_time_s);
    failed += d.solve->usable() ? 0 : 1;
    evaluations += d.solve->evaluations;
  }
  summary["decisions"] = {{"count", record.decisions.size()},
                          {"solves", solve_times.size()},
                          {"failed", failed},
                          {"fell_back", fallbacks},
                          {"refused_by_safety", refused},
                          {"evaluations", evaluations}};
  summary["solve_time_per_agent_s"] = spread_json(spread_of(solve_times));
  summary["decision_step_time_s"] = spread_json(spread_of(record.step_wall_times_s));
  // The loop's own work at those steps (outside the solves and the safety check), and the
  // senders each solving decision held: on a network with a reach these follow the
  // neighbours, not the fleet.
  summary["loop_time_per_decision_step_s"] = spread_json(spread_of(record.loop_wall_times_s));
  summary["neighbours_heard_per_decision"] = spread_json(neighbours_heard_spread(record));
}

// The headline as the plugin supplied it: value exact (null: not reached), the words
// and digits it reads with.
nlohmann::ordered_json headline_json(const std::vector<HeadlineResult>& results) {
  nlohmann::ordered_json headline = nlohmann::ordered_json::array();
  for (const HeadlineResult& result : results) {
    headline.push_back({{"label", result.label},
                        {"value", finite_or_null(result.value)},
                        {"unit", result.unit},
                        {"digits", result.digits},
                        {"if_null", result.if_null},
                        {"note", result.note},
                        {"metric", result.metric}});
  }
  return headline;
}

void add_metrics(nlohmann::ordered_json& summary, const RunOutcome& outcome) {
  nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
  nlohmann::ordered_json meanings = nlohmann::ordered_json::object();
  // An ordered object's operator[] scans for the key: 100 000 per-agent metrics took
  // about 10 s an object. Names are found in a hash, and a new one is appended. A repeated
  // name keeps its first place and takes the last value, as operator[] would give.
  std::unordered_map<std::string, std::size_t> place_of;
  auto& metric_members = metrics.get_ref<nlohmann::ordered_json::object_t&>();
  auto& meaning_members = meanings.get_ref<nlohmann::ordered_json::object_t&>();
  for (const auto& metric : outcome.metrics) {
    const auto [at, is_new] = place_of.emplace(metric.name, metric_members.size());
    if (is_new) {
      metric_members.emplace_back(metric.name, finite_or_null(metric.value));
      meaning_members.emplace_back(metric.name, metric.meaning);
    } else {
      (metric_members.begin() + static_cast<std::ptrdiff_t>(at->second))->second =
          finite_or_null(metric.value);
      (meaning_members.begin() + static_cast<std::ptrdiff_t>(at->second))->second = metric.meaning;
    }
  }
  summary["metrics"] = metrics;
  summary["metric_meanings"] = meanings;
}

nlohmann::ordered_json final_states_json(const RunRecord& record) {
  nlohmann::ordered_json final_states = nlohmann::ordered_json::array();
  for (const auto& agent : record.agents) {
    nlohmann::ordered_json state = nlohmann::ordered_json::object();
    if (record.tick_count() > 0) {
      const Track::View x = record.states[agent.id].back();
      const std::vector<std::string>& names = *agent.state_names;
      for (std::size_t c = 0; c < names.size(); ++c) {
        state[names[c]] = x[static_cast<Eigen::Index>(c)];
      }
    }
    final_states.push_back(
        {{"agent", agent.id}, {"name", agent.name}, {"role", agent.role}, {"state", state}});
  }
  return final_states;
}

}  // namespace

void check_run_directory_target(const fs::path& directory) {
  check_output_directory(directory, "summary.json");
}

namespace {

nlohmann::ordered_json summary_document(const RunOutcome& outcome,
                                        const std::string& command_line) {
  const RunRecord& record = outcome.record;
  // Ordered: the metrics stay in the plugin's order, as report.html lists them.
  nlohmann::ordered_json summary;
  summary["scenario"] = outcome.scenario_name;
  summary["plugin"] = outcome.plugin;
  summary["solver"] = outcome.solver;
  summary["solver_options"] = nlohmann::ordered_json::object();
  for (const auto& [key, value] : outcome.solver_options) summary["solver_options"][key] = value;
  summary["seed"] = outcome.seed;
  summary["command"] = command_line;
  summary["network"] = outcome.network;
  summary["safety"] = outcome.safety;
  summary["faults"] = outcome.faults;
  summary["warnings"] = outcome.warnings;
  summary["messages"] = {{"delivered", record.messages_delivered}, {"lost", record.messages_lost}};
  // The processes that shared the run (guide.md: runs shared between processes), and
  // the bytes they sent each other.
  nlohmann::ordered_json shares = nlohmann::ordered_json::array();
  for (const auto& share : record.process_shares) {
    shares.push_back({{"agents_at_end", share.agents_at_end},
                      {"bytes_sent", share.bytes_sent},
                      {"record_bytes_sent", share.record_bytes_sent},
                      {"halo_predictions", share.halo_predictions}});
  }
  summary["transport"] = {{"processes", outcome.transport},
                          {"bytes_exchanged", record.bytes_exchanged},
                          {"agents_moved", record.agents_moved},
                          {"per_process", std::move(shares)}};
  summary["agents"] = record.agent_count();
  summary["base_period_s"] = outcome.base_period_s;
  summary["duration_s"] = outcome.duration_s;
  summary["horizon"] = {{"steps", outcome.horizon.steps}, {"dt_s", outcome.horizon.dt_s}};
  summary["ticks"] = record.tick_count();
  summary["wall_time_s"] = record.wall_time_s;
  add_decisions(summary, record);

  const SeparationSummary separation = min_separation(record);
  summary["min_separation"] = {{"distance_m", finite_or_null(separation.min_distance_m)},
                               {"time_s", separation.time_s},
                               {"agents", {separation.agent_a, separation.agent_b}}};
  summary["headline"] = headline_json(outcome.headline);
  add_metrics(summary, outcome);
  summary["final_states"] = final_states_json(record);
  return summary;
}

}  // namespace

std::string summary_json(const RunOutcome& outcome, const std::string& command_line) {
  return summary_document(outcome, command_line).dump(2) + "\n";
}

void write_run_files(const fs::path& directory, const RunOutcome& outcome,
                     const std::string& command_line) {
  write_series(directory / "trajectories.csv", outcome.record, outcome.record.states, true);
  write_series(directory / "controls.csv", outcome.record, outcome.record.controls, false);
  write_solver_stats(directory / "solver_stats.csv", outcome.record);
  write_events(directory / "events.csv", outcome.record);
  if (!outcome.step_metrics.columns.empty()) {
    write_metric_table(directory / "metrics.csv", outcome.step_metrics);
  }
  // One row per decision step that ran an optimiser: the whole system's wall time.
  MetricTable step_times;
  step_times.columns = {"time_s", "wall_time_s"};
  for (std::size_t i = 0; i < outcome.record.step_times_s.size(); ++i) {
    step_times.rows.push_back(
        {outcome.record.step_times_s[i], outcome.record.step_wall_times_s[i]});
  }
  write_metric_table(directory / "step_times.csv", step_times);
  write_text_file(directory / "scenario.yaml", outcome.scenario_yaml);
  {
    // Streamed, as summary_json() has it: at 100 000 vehicles the text is 66 MB, and
    // building it whole would hold it twice while it grows.
    const fs::path file = directory / "summary.json";
    auto out = open_for_writing(file);
    out << std::setw(2) << summary_document(outcome, command_line) << '\n';
    finish(out, file);
  }
  write_report(directory);
}

void write_run_directory(const fs::path& directory, const RunOutcome& outcome,
                         const std::string& command_line) {
  write_directory_atomically(directory, "summary.json", [&](const fs::path& staging) {
    write_run_files(staging, outcome, command_line);
  });
}

}  // namespace skein
