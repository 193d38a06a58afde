// A property test over generated inputs: every numeric scalar of every shipped scenario
// (scenarios/*.yaml, numbers inside lists included) is replaced, one at a time, by a
// hostile value (NaN, infinities, 0, its negation, +-1e308, a word, a map, a list, an
// empty string, null) and `skein run` is started on the result with a short duration
// (and at most 100 random starts, unless their count is the key mutated).
// Whatever the input, the run must:
//   - exit 0 or 2: never a signal, never another status, never run past a wall-clock bound;
//   - on exit 2, print exactly one line on stderr, starting with "skein: error:" and
//     naming the scenario file or --set;
//   - on exit 0, leave a run directory whose summary.json, printed metrics and
//     trajectories.csv hold only finite, plausible numbers (null only for a metric not
//     reached; see check_finished_run), with at least one tick and not every solve failed.
//
// The cases are drawn with a fixed seed, so a case id (printed on failure) names one run
// for good; a failure reproduces with SKEIN_MUTATION_ONLY=<id> or with the skein command
// printed beside it. Half of the mutations of keys outside lists go through --set, the
// others (and every key inside a list) through a mutated copy of the file.
//
// Environment (all optional):
//   SKEIN_MUTATION_BUDGET     cases per scenario as a multiple of its numeric keys
//                             (default 3: every key with three kinds; 12: every key with
//                             every kind; 0: the smallest set, one case per kind and
//                             scenario). A sanitizer build uses 0 or 1.
//   SKEIN_MUTATION_ONLY       run only this case id (any id of the full product).
//   SKEIN_MUTATION_TIMEOUT_S  wall-clock bound per run (default 30 s); past it the run is
//                             killed and the case fails as a hang.
//   SKEIN_MUTATION_JOBS       runs at once (default 2).
//   SKEIN_MUTATION_MEMORY_MB  address-space limit per run (default 4096; 0 for none, which
//                             AddressSanitizer needs: it reserves terabytes of shadow).
//   SKEIN_MUTATION_SEED       another seed for the draw, to explore (default fixed).
//   SKEIN_MUTATION_SOLVER     run every scenario that has a solver with this backend
//                             instead (--solver, which drops the file's solver options),
//                             to explore the gradient backends: ipopt, nlopt:slsqp, ...
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>

extern char** environ;

namespace skein {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kDefaultSeed = 20241215;
// Cases per scenario, as a multiple of its numeric keys: each key with three kinds.
constexpr double kDefaultBudget = 3;
// The simulated time of every run whose mutation is not of duration_s itself: long
// enough for two DMPC decisions at the shipped 0.5 s period.
constexpr const char* kShortDuration = "2";
// A generation cap for scenarios that leave the solver's at its default (300), to keep
// each run well under a second; scenarios that set it themselves keep theirs.
constexpr const char* kGenerationCap = "30";
// Random starts for scenarios that draw more than kMostStarts (fleet-10000), to keep
// each run of those under a few seconds too; a mutation of the count itself keeps it.
constexpr long kMostStarts = 1000;
constexpr const char* kStartsCap = "100";
constexpr const char* kStartsKey = "problem.random_start.count";
// No quantity of a shipped scenario run for a few seconds comes near this (positions are
// kilometres, costs below 1e9, counts below 1e7); a larger number in summary.json means
// an absurd input was accepted and carried into the answer.
constexpr double kMaxPlausibleMagnitude = 1e12;

// ---------------------------------------------------------------------------------------
// Environment

std::string env_or(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' ? std::string(value) : fallback;
}

double env_number(const char* name, double fallback) {
  const std::string text = env_or(name, "");
  if (text.empty()) return fallback;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(value) || value < 0) {
    ADD_FAILURE() << name << "='" << text << "' is not a non-negative number; using " << fallback;
    return fallback;
  }
  return value;
}

// ---------------------------------------------------------------------------------------
// Numeric keys of a scenario

struct NumericKey {
  std::string path;    // horizon.steps, problem.vehicles[1].start_m[0]
  std::size_t offset;  // of the scalar's text in the file
  std::string text;    // the scalar as written
  int line;            // 1-based
  bool in_list;        // below a list: only a mutated file can reach it
};

bool is_number(const std::string& text) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (begin != end && *begin == '+') ++begin;
  const auto [stop, error] = std::from_chars(begin, end, value);
  return error == std::errc() && stop == end;
}

void collect_numbers(const YAML::Node& node, const std::string& path, bool in_list,
                     std::vector<NumericKey>* out) {
  if (node.IsMap()) {
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      collect_numbers(entry.second, path.empty() ? key : path + "." + key, in_list, out);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      collect_numbers(node[i], path + "[" + std::to_string(i) + "]", true, out);
    }
  } else if (node.IsScalar() && node.Tag() == "?" && is_number(node.Scalar())) {
    // Tag "?" is a plain scalar: a quoted "5" is a string, not a number.
    const YAML::Mark mark = node.Mark();
    NumericKey key{path, static_cast<std::size_t>(mark.pos), node.Scalar(), mark.line + 1, in_list};
    out->push_back(std::move(key));
  }
}

// ---------------------------------------------------------------------------------------
// Mutations

struct MutationKind {
  const char* name;
  // The replacement text, valid YAML in block and flow context alike.
  std::string (*text)(const std::string& original);
};

std::string negated(const std::string& original) {
  const double value = std::strtod(original.c_str(), nullptr);
  if (value == 0.0) return "-1";
  return original[0] == '-' ? original.substr(1) : "-" + original;
}

const std::vector<MutationKind>& mutation_kinds() {
  static const std::vector<MutationKind> kinds = {
      {"nan", [](const std::string&) { return std::string(".nan"); }},
      {"inf", [](const std::string&) { return std::string(".inf"); }},
      {"-inf", [](const std::string&) { return std::string("-.inf"); }},
      {"zero", [](const std::string&) { return std::string("0"); }},
      {"negated", negated},
      {"huge", [](const std::string&) { return std::string("1e308"); }},
      {"-huge", [](const std::string&) { return std::string("-1e308"); }},
      {"word", [](const std::string&) { return std::string("abc"); }},
      {"map", [](const std::string&) { return std::string("{a: 1}"); }},
      {"list", [](const std::string&) { return std::string("[1, 2]"); }},
      {"empty", [](const std::string&) { return std::string("''"); }},
      {"null", [](const std::string&) { return std::string("~"); }},
  };
  return kinds;
}

enum class Channel { file, set };

struct Scenario {
  fs::path file;
  std::string name;  // the file's name: table7-5.yaml
  std::string text;
  std::vector<NumericKey> keys;
  bool has_solver = false;        // a DMPC run: it has a solver key
  bool caps_generations = false;  // a solver without its own max_generations
  bool caps_starts = false;       // more than kMostStarts random starts
};

struct Case {
  const Scenario* scenario;
  const NumericKey* key;
  const MutationKind* kind;
  Channel channel;
  std::string id() const {
    return scenario->name + ":" + key->path + "=" + kind->name + ":" +
           (channel == Channel::set ? "set" : "file");
  }
};

std::vector<fs::path> shipped_scenarios() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(fs::path(SKEIN_SOURCE_DIR) / "scenarios")) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

Scenario load(const fs::path& file) {
  Scenario s;
  s.file = file;
  s.name = file.filename().string();
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  s.text = text.str();
  const YAML::Node root = YAML::Load(s.text);
  collect_numbers(root, "", false, &s.keys);
  const YAML::Node solver = root["solver"];
  s.has_solver = solver && solver.IsMap();
  s.caps_generations = s.has_solver && !(solver["options"] && solver["options"]["max_generations"]);
  const YAML::Node problem = root["problem"];
  const YAML::Node count = problem && problem.IsMap() && problem["random_start"]
                               ? problem["random_start"]["count"]
                               : YAML::Node();
  s.caps_starts = count && count.IsScalar() && count.as<long>() > kMostStarts;
  return s;
}

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t hash = 1469598103934665603ull;
  for (const unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  return hash;
}

// Every (key, kind) pair of a scenario, in the order the budget takes them: first one
// case of each kind on distinct keys, then the remaining keys once each, then further
// rounds that give every key another kind. Keys and kinds are shuffled with the seed;
// the channel of each pair is drawn once, so ids do not depend on the budget.
std::vector<Case> full_product(const Scenario& s, std::uint64_t seed) {
  const auto& kinds = mutation_kinds();
  std::mt19937_64 random(seed ^ fnv1a(s.name));
  std::vector<std::size_t> key_order(s.keys.size());
  for (std::size_t i = 0; i < key_order.size(); ++i) key_order[i] = i;
  std::shuffle(key_order.begin(), key_order.end(), random);
  std::vector<std::size_t> kind_order(kinds.size());
  for (std::size_t i = 0; i < kind_order.size(); ++i) kind_order[i] = i;
  std::shuffle(kind_order.begin(), kind_order.end(), random);

  std::vector<Case> cases;
  std::bernoulli_distribution via_set(0.5);
  for (std::size_t round = 0; round < kinds.size(); ++round) {
    for (std::size_t i = 0; i < key_order.size(); ++i) {
      const NumericKey& key = s.keys[key_order[i]];
      const MutationKind& kind = kinds[kind_order[(i + round) % kinds.size()]];
      const bool set = via_set(random);
      cases.push_back({&s, &key, &kind, !key.in_list && set ? Channel::set : Channel::file});
    }
  }
  return cases;
}

std::vector<Case> budgeted(const std::vector<Case>& product, std::size_t key_count, double budget) {
  const std::size_t kind_count = mutation_kinds().size();
  const std::size_t first = std::min(kind_count, key_count);
  std::size_t wanted =
      std::max(first, static_cast<std::size_t>(std::ceil(budget * static_cast<double>(key_count))));
  wanted = std::min(wanted, product.size());
  // product is round-major with the round-0 kinds of the first `kind_count` keys all
  // distinct, so its prefix is exactly the order described above.
  return {product.begin(), product.begin() + static_cast<std::ptrdiff_t>(wanted)};
}

// ---------------------------------------------------------------------------------------
// Running one case

struct Invocation {
  std::vector<std::string> arguments;  // after the program
  fs::path scenario_file;              // what skein is given
  fs::path out;
};

std::string shell_word(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789_./=:,@%+-") == std::string::npos) {
    return word;
  }
  std::string out = "'";
  for (const char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string command_line(const Invocation& invocation) {
  std::string line = SKEIN_CLI_PATH;
  for (const auto& argument : invocation.arguments) line += " " + shell_word(argument);
  return line;
}

Invocation prepare(const Case& c, const fs::path& work) {
  const Scenario& s = *c.scenario;
  const std::string replacement = c.kind->text(c.key->text);
  Invocation invocation;
  invocation.out = work / "run";
  std::vector<std::string> sets;
  if (c.channel == Channel::file) {
    std::string text = s.text;
    text.replace(c.key->offset, c.key->text.size(), replacement);
    invocation.scenario_file = work / s.name;
    std::ofstream(invocation.scenario_file) << text;
  } else {
    invocation.scenario_file = s.file;
    sets.push_back(c.key->path + "=" + replacement);
  }
  // Shortened after the mutation, so that --set of the mutated key comes first and a
  // mutation of duration_s itself is left alone.
  if (c.key->path != "duration_s") sets.push_back(std::string("duration_s=") + kShortDuration);
  if (s.caps_starts && c.key->path != kStartsKey)
    sets.push_back(std::string(kStartsKey) + "=" + kStartsCap);
  const std::string solver = env_or("SKEIN_MUTATION_SOLVER", "");
  if (s.caps_generations && solver.empty()) {
    sets.push_back(std::string("solver.options.max_generations=") + kGenerationCap);
  }
  invocation.arguments = {"run", invocation.scenario_file.string()};
  if (!solver.empty() && s.has_solver) {
    invocation.arguments.push_back("--solver");
    invocation.arguments.push_back(solver);
  }
  for (const auto& set : sets) {
    invocation.arguments.push_back("--set");
    invocation.arguments.push_back(set);
  }
  // One thread per run: the runs themselves go in parallel.
  for (const char* a : {"--threads", "1", "--quiet", "--out"}) invocation.arguments.push_back(a);
  invocation.arguments.push_back(invocation.out.string());
  return invocation;
}

struct Outcome {
  bool exited = false;
  int status = -1;  // exit status, or the signal
  bool timed_out = false;
  double seconds = 0.0;
};

class Child {
 public:
  Child(const Invocation& invocation, const fs::path& work, double memory_mb) {
    const std::string out = (work / "stdout").string();
    const std::string err = (work / "stderr").string();
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&files, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&files, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    // Its own process group, so that a kill reaches anything it starts.
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);
    std::vector<std::string> words = {SKEIN_CLI_PATH};
    words.insert(words.end(), invocation.arguments.begin(), invocation.arguments.end());
    std::vector<char*> argv;
    for (auto& word : words) argv.push_back(word.data());
    argv.push_back(nullptr);
    start_ = std::chrono::steady_clock::now();
    const int error = posix_spawn(&pid_, SKEIN_CLI_PATH, &files, &attributes, argv.data(), environ);
    posix_spawn_file_actions_destroy(&files);
    posix_spawnattr_destroy(&attributes);
    if (error != 0) {
      ADD_FAILURE() << "posix_spawn " << SKEIN_CLI_PATH << ": " << std::strerror(error);
      pid_ = -1;
      return;
    }
    // Limits for the child alone. It is still in the dynamic loader here, long before it
    // could allocate anything large.
    if (memory_mb > 0) {
      const rlim_t bytes = static_cast<rlim_t>(memory_mb * 1024.0 * 1024.0);
      const rlimit memory{bytes, bytes};
      prlimit(pid_, RLIMIT_AS, &memory, nullptr);
    }
    const rlimit no_core{0, 0};
    prlimit(pid_, RLIMIT_CORE, &no_core, nullptr);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // The outcome once the child has ended (killing it past `timeout_s`), or nothing yet.
  std::optional<Outcome> poll(double timeout_s) {
    if (pid_ < 0) return Outcome{};
    int raw = 0;
    const pid_t done = waitpid(pid_, &raw, WNOHANG);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (done == 0) {
      if (elapsed <= timeout_s) return std::nullopt;
      kill(-pid_, SIGKILL);
      waitpid(pid_, &raw, 0);
      timed_out_ = true;
    }
    Outcome outcome;
    outcome.seconds = elapsed;
    outcome.timed_out = timed_out_;
    outcome.exited = WIFEXITED(raw);
    outcome.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : WIFSIGNALED(raw) ? WTERMSIG(raw) : -1;
    pid_ = -1;
    return outcome;
  }

  ~Child() {
    if (pid_ > 0) {
      kill(-pid_, SIGKILL);
      int raw = 0;
      waitpid(pid_, &raw, 0);
    }
  }

 private:
  pid_t pid_ = -1;
  bool timed_out_ = false;
  std::chrono::steady_clock::time_point start_;
};

// ---------------------------------------------------------------------------------------
// Judging one run

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

bool non_finite_word(const std::string& word) {
  std::string lower;
  for (const char c : word) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* bad : {"nan", "-nan", "inf", "-inf", "+inf", "infinity", "-infinity"}) {
    if (lower == bad) return true;
  }
  return false;
}

// summary.json has no JSON inf or NaN (the recorder writes non-finite metrics as null, and
// nlohmann writes any other non-finite double as null too): so a null is only allowed where
// a value may legitimately be missing, a metric not reached or the separation of a
// single agent. Any other null is a non-finite number in disguise.
void check_json(const nlohmann::json& value, const std::string& path,
                std::vector<std::string>* problems) {
  if (value.is_object()) {
    for (const auto& [key, child] : value.items()) {
      check_json(child, path.empty() ? key : path + "." + key, problems);
    }
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      check_json(value[i], path + "[" + std::to_string(i) + "]", problems);
    }
  } else if (value.is_null()) {
    // A headline result's value is its metric's, or not reached (headline.hpp).
    const bool headline_value = path.rfind("headline[", 0) == 0 && path.size() > 6 &&
                                path.compare(path.size() - 6, 6, ".value") == 0;
    const bool may_be_missing =
        path.rfind("metrics.", 0) == 0 || path == "min_separation.distance_m" || headline_value;
    if (!may_be_missing) problems->push_back("summary.json: " + path + " is null (non-finite)");
  } else if (value.is_number()) {
    const double number = value.get<double>();
    if (!std::isfinite(number)) {
      problems->push_back("summary.json: " + path + " is not finite");
    } else if (std::fabs(number) > kMaxPlausibleMagnitude && path != "seed") {
      std::ostringstream text;
      text << "summary.json: " << path << " = " << number << " (beyond " << kMaxPlausibleMagnitude
           << ")";
      problems->push_back(text.str());
    }
  }
}

// A run that exited 0: its answer must be usable.
std::vector<std::string> check_finished_run(const fs::path& out, const std::string& stdout_text) {
  std::vector<std::string> problems;
  const fs::path summary_file = out / "summary.json";
  if (!fs::is_regular_file(summary_file)) return {"no " + summary_file.string()};
  nlohmann::json summary;
  try {
    summary = nlohmann::json::parse(read_text(summary_file));
  } catch (const nlohmann::json::exception& error) {
    return {std::string("summary.json is not JSON (a NaN or Infinity token?): ") + error.what()};
  }
  if (!summary["ticks"].is_number_integer() || summary["ticks"].get<long long>() < 1) {
    problems.push_back("summary.json: ticks = " + summary["ticks"].dump() + " (nothing simulated)");
  }
  const auto& decisions = summary["decisions"];
  if (decisions.is_object() && decisions["solves"].is_number_integer() &&
      decisions["failed"].is_number_integer()) {
    const long long solves = decisions["solves"].get<long long>();
    const long long failed = decisions["failed"].get<long long>();
    if (solves > 0 && failed == solves) {
      problems.push_back("every solve failed (" + std::to_string(failed) + " of " +
                         std::to_string(solves) + ")");
    }
  }
  // JSON writes an infinite metric as null, like a metric not reached; stdout tells them
  // apart ("null" against "inf").
  bool in_metrics = false;
  for (const auto& line : lines_of(stdout_text)) {
    if (line == "all metrics (rounded; exact in summary.json)") {
      in_metrics = true;
      continue;
    }
    std::istringstream words(line);
    std::vector<std::string> fields;
    for (std::string word; words >> word;) fields.push_back(word);
    if (in_metrics && line.rfind("  ", 0) == 0 && fields.size() == 2) {
      if (non_finite_word(fields[1])) problems.push_back("stdout: metric " + line);
    } else {
      in_metrics = false;
    }
    // A headline's number, or its words where undefined: never "nan" or "inf".
    if (!in_metrics && std::any_of(fields.begin(), fields.end(), non_finite_word)) {
      problems.push_back("stdout: " + line);
    }
  }
  check_json(summary, "", &problems);
  // The trajectories themselves: a NaN state is no answer either.
  std::ifstream trajectories(out / "trajectories.csv");
  std::string row;
  std::getline(trajectories, row);  // the header
  for (int number = 2; std::getline(trajectories, row); ++number) {
    std::istringstream fields(row);
    for (std::string field; std::getline(fields, field, ',');) {
      if (non_finite_word(field)) {
        problems.push_back("trajectories.csv:" + std::to_string(number) + ": '" + field + "'");
        break;
      }
    }
    if (problems.size() > 8) break;
  }
  return problems;
}

std::string signal_name(int number) {
  const char* name = sigabbrev_np(number);
  return name != nullptr ? std::string("SIG") + name : "signal " + std::to_string(number);
}

struct Verdict {
  std::string id;
  std::string problem;  // empty: the property holds
  std::string command;
  std::string stderr_first_line;
  std::string status;  // "exit 2", "SIGSEGV", "hang"
  double seconds = 0.0;
};

Verdict judge(const Case& c, const Invocation& invocation, const Outcome& outcome,
              const fs::path& work) {
  Verdict v;
  v.id = c.id();
  v.command = command_line(invocation);
  v.seconds = outcome.seconds;
  const std::string err = read_text(work / "stderr");
  const auto err_lines = lines_of(err);
  if (!err_lines.empty()) v.stderr_first_line = err_lines.front();
  std::ostringstream took;
  took.precision(3);
  took << outcome.seconds << " s";
  v.status = outcome.timed_out ? "hang"
             : outcome.exited  ? "exit " + std::to_string(outcome.status)
                               : signal_name(outcome.status);
  if (outcome.timed_out) {
    v.problem = "hang: killed after " + took.str();
  } else if (!outcome.exited) {
    v.problem = "killed by " + signal_name(outcome.status) + " after " + took.str();
  } else if (outcome.status == 2) {
    const std::string error_prefix = "skein: error:";
    if (err_lines.size() != 1 || err_lines[0].rfind(error_prefix, 0) != 0) {
      v.problem = "exit 2 with " + std::to_string(err_lines.size()) +
                  " stderr lines, not one 'skein: error:' line";
    } else if (err_lines[0].find(invocation.scenario_file.string()) == std::string::npos &&
               err_lines[0].find("--set") == std::string::npos) {
      v.problem = "exit 2 with an error that names neither the scenario file nor --set";
    }
  } else if (outcome.status == 0) {
    const auto problems = check_finished_run(invocation.out, read_text(work / "stdout"));
    if (!problems.empty()) {
      // Up to four, so that one problem masks no other.
      for (std::size_t i = 0; i < problems.size() && i < 4; ++i) {
        v.problem += (i == 0 ? "" : "; ") + problems[i];
      }
      if (problems.size() > 4) v.problem += "; +" + std::to_string(problems.size() - 4) + " more";
    }
  } else {
    v.problem = "exit " + std::to_string(outcome.status) + " after " + took.str();
  }
  if (outcome.exited && outcome.status == 0 && !v.problem.empty())
    v.problem = "exit 0: " + v.problem;
  return v;
}

// ---------------------------------------------------------------------------------------
// Running many cases, a few at a time

std::vector<Verdict> run_cases(const std::vector<Case>& cases, const fs::path& root,
                               const fs::path& keep) {
  const auto jobs = static_cast<std::size_t>(std::max(1.0, env_number("SKEIN_MUTATION_JOBS", 2)));
  const double timeout_s = env_number("SKEIN_MUTATION_TIMEOUT_S", 30);
  const double memory_mb = env_number("SKEIN_MUTATION_MEMORY_MB", 4096);

  struct Running {
    std::size_t index;
    fs::path work;
    Invocation invocation;
    std::unique_ptr<Child> child;
  };
  std::vector<Verdict> verdicts(cases.size());
  std::deque<Running> running;
  std::size_t next = 0;
  while (next < cases.size() || !running.empty()) {
    while (next < cases.size() && running.size() < jobs) {
      Running r;
      r.index = next;
      r.work = root / ("case-" + std::to_string(next));
      fs::create_directories(r.work);
      r.invocation = prepare(cases[next], r.work);
      r.child = std::make_unique<Child>(r.invocation, r.work, memory_mb);
      running.push_back(std::move(r));
      ++next;
    }
    bool progressed = false;
    for (auto it = running.begin(); it != running.end();) {
      const auto outcome = it->child->poll(timeout_s);
      if (!outcome) {
        ++it;
        continue;
      }
      Verdict v = judge(cases[it->index], it->invocation, *outcome, it->work);
      if (!v.problem.empty()) {
        // The command to print: the mutated file kept where it finds it, and an output
        // directory that outlives this test.
        std::string name = v.id;
        for (char& ch : name) {
          if (ch == '/' || ch == ':' || ch == '[' || ch == ']' || ch == '=') ch = '_';
        }
        fs::create_directories(keep);
        Invocation replay = it->invocation;
        if (cases[it->index].channel == Channel::file) {
          const fs::path kept = keep / (name + ".yaml");
          fs::copy_file(it->invocation.scenario_file, kept, fs::copy_options::overwrite_existing);
          replay.arguments[1] = kept.string();
        }
        replay.arguments.back() = (keep / (name + ".out")).string();
        v.command = command_line(replay);
      }
      verdicts[it->index] = std::move(v);
      std::error_code ignored;
      fs::remove_all(it->work, ignored);
      it = running.erase(it);
      progressed = true;
    }
    if (!progressed) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return verdicts;
}

class TempRoot {
 public:
  TempRoot() {
    std::random_device device;
    path_ = fs::temp_directory_path() /
            ("skein-mutation-" + std::to_string(device()) + "-" + std::to_string(device()));
    fs::create_directories(path_);
  }
  ~TempRoot() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempRoot(const TempRoot&) = delete;
  TempRoot& operator=(const TempRoot&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// ---------------------------------------------------------------------------------------

// The test's name for a scenario file: its stem, with '_' for anything but letters and digits.
std::string test_name_of(const fs::path& file) {
  std::string name = file.stem().string();
  for (char& c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0) c = '_';
  }
  return name;
}

class ShippedScenario : public ::testing::TestWithParam<fs::path> {};

TEST_P(ShippedScenario, SurvivesScalarMutationsOfEveryNumericKey) {
  const Scenario scenario = load(GetParam());
  // Every scalar's mark must point at its text, or the mutated copies would be garbage.
  for (const auto& key : scenario.keys) {
    ASSERT_EQ(scenario.text.compare(key.offset, key.text.size(), key.text), 0)
        << scenario.name << ":" << key.line << ": " << key.path;
  }
  ASSERT_GE(scenario.keys.size(), mutation_kinds().size())
      << scenario.name << ": too few numeric keys to try every kind of mutation";

  const auto seed = static_cast<std::uint64_t>(
      env_number("SKEIN_MUTATION_SEED", static_cast<double>(kDefaultSeed)));
  const std::vector<Case> product = full_product(scenario, seed);
  std::vector<Case> cases;
  const std::string only = env_or("SKEIN_MUTATION_ONLY", "");
  if (!only.empty()) {
    for (const auto& c : product) {
      if (c.id() == only) cases.push_back(c);
    }
    if (cases.empty()) GTEST_SKIP() << only << " is not a case of " << scenario.name;
  } else {
    cases = budgeted(product, scenario.keys.size(),
                     env_number("SKEIN_MUTATION_BUDGET", kDefaultBudget));
  }

  // Coverage of the default set: every kind at least once per scenario.
  if (only.empty()) {
    for (const auto& kind : mutation_kinds()) {
      const bool tried =
          std::any_of(cases.begin(), cases.end(), [&](const Case& c) { return c.kind == &kind; });
      EXPECT_TRUE(tried) << scenario.name << ": no case of kind " << kind.name;
    }
  }

  TempRoot root;
  const auto started = std::chrono::steady_clock::now();
  const std::vector<Verdict> verdicts =
      run_cases(cases, root.path(), fs::path(SKEIN_MUTATION_KEEP_DIR));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  std::size_t failures = 0;
  std::map<std::string, int> statuses;  // exit 0, exit 2, ...: how far the inputs got
  for (const auto& v : verdicts) {
    ++statuses[v.status];
    if (v.problem.empty()) continue;
    ++failures;
    ADD_FAILURE() << v.id << ": " << v.problem << "\n  stderr: " << v.stderr_first_line
                  << "\n  rerun:  " << v.command
                  << "\n  or:     SKEIN_MUTATION_ONLY=" << shell_word(v.id) << " "
                  << ::testing::internal::GetArgvs()[0] << " --gtest_filter='*/"
                  << test_name_of(scenario.file) << "'";
  }
  std::cout << scenario.name << ": " << cases.size() << " cases (";
  for (const auto& [status, count] : statuses) {
    std::cout << (status == statuses.begin()->first ? "" : ", ") << count << " " << status;
  }
  std::cout << "), " << failures << " failed, in " << seconds << " s\n";
}

std::string test_name(const ::testing::TestParamInfo<fs::path>& info) {
  return test_name_of(info.param);
}

INSTANTIATE_TEST_SUITE_P(Mutation, ShippedScenario, ::testing::ValuesIn(shipped_scenarios()),
                         test_name);

}  // namespace
}  // namespace skein
