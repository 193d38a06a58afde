#include "skein/experiment/recorder.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <climits>
#include <fstream>
#include <limits>
#include <system_error>

#include <nlohmann/json.hpp>

#include "skein/framework/error.hpp"
#include "skein/experiment/report.hpp"
#include "text_format.hpp"

namespace skein {

namespace fs = std::filesystem;

namespace {

std::string number(double value) { return text::shortest(value); }

// A CSV field: quoted only when it must be.
std::string field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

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
void write_series(const fs::path& file, const RunRecord& record,
                  const std::vector<Track>& series, bool states) {
  auto out = open_for_writing(file);
  // Agents may have different dynamics: the header is the union, first agent's order.
  std::vector<std::string> columns;
  for (const auto& agent : record.agents) {
    for (const auto& name : states ? agent.state_names : agent.control_names) {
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
      const auto& names = states ? agent.state_names : agent.control_names;
      const Track::View values = series[agent.id][t];
      out << number(record.times_s[t]) << ',' << agent.id << ',' << field(agent.name);
      for (const auto& column : columns) {
        out << ',';
        for (std::size_t c = 0; c < names.size(); ++c) {
          if (names[c] == column) out << number(values[static_cast<Eigen::Index>(c)]);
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
    out << d.step << ',' << number(d.time_s) << ',' << d.agent_id << ',' << field(d.controller);
    if (d.solve) {
      const SolveResult& s = *d.solve;
      out << ',' << to_string(s.status) << ',' << number(s.cost) << ',' << s.iterations << ','
          << s.iterations_to_best << ',' << s.evaluations << ',' << number(s.wall_time_s) << ','
          << number(s.constraint_violation);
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
      out << number(d.time_s) << ',' << d.agent_id << ','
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
    for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << number(row[c]);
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

}  // namespace

namespace {

// The staging and retired siblings of a target directory: ".NAME.tmp-PID-N" and
// ".NAME.old-PID-N". The longest tag is a 10-digit pid and a 10-digit counter.
std::string sibling_prefix(const fs::path& target, const char* kind) {
  return "." + target.filename().string() + "." + kind + "-";
}
constexpr std::size_t longest_tag_chars = 21;

// The absolute target without a trailing separator ("runs/x/" names "runs/x").
fs::path normal_target(const fs::path& directory) {
  fs::path target = fs::absolute(directory).lexically_normal();
  if (!target.has_filename() && target.has_parent_path()) target = target.parent_path();
  return target;
}

// The nearest ancestor of `target` that exists (the target itself does not, or is
// about to be replaced).
fs::path existing_ancestor(const fs::path& target) {
  fs::path ancestor = target.parent_path();
  std::error_code error;
  while (!ancestor.empty() && !fs::exists(ancestor, error)) {
    if (ancestor == ancestor.parent_path()) break;
    ancestor = ancestor.parent_path();
  }
  return ancestor;
}

// What a staging directory holds while skein fills it: the writer's pid and host, so
// that a later run removes only staging directories it can prove abandoned. Removed
// before the directory is renamed into place.
constexpr const char* staging_marker = ".skein-staging";

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "";
  return name;
}

// The pid of a sibling named exactly PREFIX + PID + "-" + N, else 0.
long sibling_pid(const std::string& name, const std::string& prefix) {
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return 0;
  const char* end = name.data() + name.size();
  long pid = 0;
  const auto parsed = std::from_chars(name.data() + prefix.size(), end, pid);
  if (parsed.ec != std::errc() || pid <= 0 || pid > std::numeric_limits<pid_t>::max() ||
      parsed.ptr == end || *parsed.ptr != '-') {
    return 0;
  }
  long counter = 0;
  const auto rest = std::from_chars(parsed.ptr + 1, end, counter);
  return rest.ec == std::errc() && rest.ptr == end && rest.ptr != parsed.ptr + 1 ? pid : 0;
}

bool process_gone(long pid) { return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH; }

// A killed run leaves its staging directory: removed once its marker shows it was this
// host's and its process is gone. A retired directory whose replacement never arrived
// is put back under the target's name, and never removed.
void clean_stale_siblings(const fs::path& target) {
  std::error_code error;
  const fs::path parent = target.parent_path();
  if (!fs::is_directory(parent, error)) return;
  const std::string staging_prefix = sibling_prefix(target, "tmp");
  const std::string retired_prefix = sibling_prefix(target, "old");
  const std::string host = host_name();
  for (const auto& entry : fs::directory_iterator(parent, error)) {
    const std::string name = entry.path().filename().string();
    std::error_code ignored;
    if (const long pid = sibling_pid(name, staging_prefix); pid != 0) {
      std::ifstream marker(entry.path() / staging_marker);
      long marked_pid = 0;
      std::string marked_host;
      if (!(marker >> marked_pid >> marked_host) || marked_pid != pid || marked_host != host ||
          !process_gone(pid)) {
        continue;
      }
      fs::remove_all(entry.path(), ignored);
    } else if (const long old_pid = sibling_pid(name, retired_prefix); old_pid != 0) {
      if (process_gone(old_pid) && !fs::exists(target, ignored)) {
        fs::rename(entry.path(), target, ignored);
      }
    }
  }
}

}  // namespace

void check_output_directory(const fs::path& directory, const std::string& marker) {
  if (directory.empty()) throw InputError("the output directory name is empty; give --out DIR");
  const std::string name = quote_path(directory.string());
  const fs::path target = normal_target(directory);
  if (target.filename().empty() || target == target.root_path()) {
    throw InputError(name + ": not usable as an output directory (it has no name)");
  }
  std::error_code error;
  if (fs::exists(directory, error)) {
    if (!fs::is_directory(directory)) {
      throw InputError(name + ": exists and is not a directory");
    }
    if (!fs::is_empty(directory, error) && !fs::is_regular_file(directory / marker, error)) {
      throw InputError(name + ": exists and is not a skein output directory (no " + marker +
                       "); refusing to replace it — choose another --out");
    }
  }
  // Everything the write will need, checked before any work: a writable place to
  // create the directory and its staging sibling, and names the file system takes.
  const fs::path ancestor = existing_ancestor(target);
  if (!fs::is_directory(ancestor, error)) {
    throw InputError(name + ": cannot be created, " + ancestor.string() + " is not a directory");
  }
  long name_max = ::pathconf(ancestor.c_str(), _PC_NAME_MAX);
  if (name_max <= 0) name_max = 255;
  const std::size_t staging_chars = sibling_prefix(target, "tmp").size() + longest_tag_chars;
  for (const auto& part : target.lexically_relative(ancestor)) {
    if (part.string().size() > static_cast<std::size_t>(name_max)) {
      throw InputError(name + ": the name '" + part.string().substr(0, 40) +
                       "...' is longer than the file system's " + std::to_string(name_max) +
                       " characters");
    }
  }
  if (staging_chars > static_cast<std::size_t>(name_max)) {
    throw InputError(name +
                     ": the name is too long: skein writes through a staging "
                     "directory named ." +
                     target.filename().string().substr(0, 20) +
                     "....tmp-PID-N, and that must fit the file system's " +
                     std::to_string(name_max) + " characters (keep the name under " +
                     std::to_string(name_max - static_cast<long>(staging_chars) +
                                    static_cast<long>(target.filename().string().size())) +
                     ")");
  }
  // A real probe, not access(): it answers for root, read-only mounts and /proc alike,
  // and proves that a name as long as the staging directory's is taken.
  const fs::path probe =
      ancestor / (sibling_prefix(target, "tmp") + std::to_string(::getpid()) + "-probe" +
                  std::string(longest_tag_chars - std::to_string(::getpid()).size() - 6, '0'));
  if (::mkdir(probe.c_str(), 0700) != 0) {
    throw InputError(name + ": cannot be written: creating a directory in " + ancestor.string() +
                     " failed (" + std::generic_category().message(errno) + ")");
  }
  ::rmdir(probe.c_str());
  // runs/<solver>-seed<20 digits>/figures/<file>, under the staging name.
  constexpr std::size_t longest_inner_path_chars = 160;
  if (target.string().size() + longest_inner_path_chars > PATH_MAX) {
    throw InputError(name +
                     ": the path is too long for the files skein writes "
                     "inside it (at most " +
                     std::to_string(PATH_MAX - longest_inner_path_chars) + " characters)");
  }
}

void check_run_directory_target(const fs::path& directory) {
  check_output_directory(directory, "summary.json");
}

std::string summary_json(const RunOutcome& outcome, const std::string& command_line) {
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
  summary["transport"] = {{"processes", outcome.transport}, {"bytes_exchanged", record.bytes_exchanged}};
  summary["agents"] = record.agent_count();
  summary["base_period_s"] = outcome.base_period_s;
  summary["duration_s"] = outcome.duration_s;
  summary["horizon"] = {{"steps", outcome.horizon.steps}, {"dt_s", outcome.horizon.dt_s}};
  summary["ticks"] = record.tick_count();
  summary["wall_time_s"] = record.wall_time_s;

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

  const SeparationSummary separation = min_separation(record);
  summary["min_separation"] = {{"distance_m", finite_or_null(separation.min_distance_m)},
                               {"time_s", separation.time_s},
                               {"agents", {separation.agent_a, separation.agent_b}}};
  // The headline as the plugin supplied it: value exact (null: not reached), the words
  // and digits it reads with.
  nlohmann::ordered_json headline = nlohmann::ordered_json::array();
  for (const HeadlineResult& result : outcome.headline) {
    headline.push_back({{"label", result.label},
                        {"value", finite_or_null(result.value)},
                        {"unit", result.unit},
                        {"digits", result.digits},
                        {"if_null", result.if_null},
                        {"note", result.note},
                        {"metric", result.metric}});
  }
  summary["headline"] = headline;
  nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
  nlohmann::ordered_json meanings = nlohmann::ordered_json::object();
  for (const auto& metric : outcome.metrics) {
    metrics[metric.name] = finite_or_null(metric.value);
    meanings[metric.name] = metric.meaning;
  }
  summary["metrics"] = metrics;
  summary["metric_meanings"] = meanings;

  nlohmann::ordered_json final_states = nlohmann::ordered_json::array();
  for (const auto& agent : record.agents) {
    nlohmann::ordered_json state = nlohmann::ordered_json::object();
    if (record.tick_count() > 0) {
      const Track::View x = record.states[agent.id].back();
      for (std::size_t c = 0; c < agent.state_names.size(); ++c) {
        state[agent.state_names[c]] = x[static_cast<Eigen::Index>(c)];
      }
    }
    final_states.push_back(
        {{"agent", agent.id}, {"name", agent.name}, {"role", agent.role}, {"state", state}});
  }
  summary["final_states"] = final_states;
  return summary.dump(2) + "\n";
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
  write_text_file(directory / "summary.json", summary_json(outcome, command_line));
  write_report(directory);
}

void write_directory_atomically(const fs::path& directory, const std::string& marker,
                                const std::function<void(const fs::path&)>& fill) {
  check_output_directory(directory, marker);
  const fs::path target = normal_target(directory);
  const fs::path parent = target.parent_path();
  fs::create_directories(parent);
  clean_stale_siblings(target);
  static std::atomic<int> counter = 0;
  const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(++counter);
  const fs::path staging = parent / (sibling_prefix(target, "tmp") + tag);
  const fs::path retired = parent / (sibling_prefix(target, "old") + tag);
  try {
    fs::create_directory(staging);
    write_text_file(staging / staging_marker,
                    std::to_string(::getpid()) + " " + host_name() + "\n");
    fill(staging);
    fs::remove(staging / staging_marker);
    const bool replacing = fs::exists(target);
    if (replacing) fs::rename(target, retired);
    fs::rename(staging, target);
    if (replacing) fs::remove_all(retired);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    if (fs::exists(retired, ignored) && !fs::exists(target, ignored)) {
      fs::rename(retired, target, ignored);
    }
    throw;
  }
}

void write_run_directory(const fs::path& directory, const RunOutcome& outcome,
                         const std::string& command_line) {
  write_directory_atomically(directory, "summary.json", [&](const fs::path& staging) {
    write_run_files(staging, outcome, command_line);
  });
}

}  // namespace skein
