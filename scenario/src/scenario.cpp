#include "skein/scenario/scenario.hpp"

#include "skein/scenario/fault_keys.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <string_view>

#include <yaml-cpp/yaml.h>

#include "skein/framework/error.hpp"
#include "skein/framework/loop/dmpc_loop.hpp"
#include "skein/scenario/common_keys.hpp"
#include "skein/scenario/plugin.hpp"
#include "skein/scenario/solver_choice.hpp"

namespace skein {

const std::vector<ScenarioKey>& common_scenario_keys() {
  static const std::vector<ScenarioKey> keys = [] {
    // The defaults a Scenario starts from, written once in scenario.hpp.
    const Scenario defaults(ScenarioNode::parse_text("{}", "(defaults)"));
    const std::string period = format_option_value(defaults.base_period_s);
    std::vector<ScenarioKey> out{
        {"name", "names the run; the default run directory is runs/<name>", "string",
         "the file's name", ""},
        {"description", "free text for people", "string", "\"\"", ""},
        {"plugin", "the problem type", "string", "required", "skein plugins lists them"},
        {"plugins", "run-time plugins (shared libraries) to load first, relative to this file",
         "list of paths", "none", ""},
        {"seed", "seeds every random draw (with the agent and step)", "integer",
         std::to_string(defaults.seed), "[0, 2^64 - 1]"},
        {"duration_s", "simulated time", "real", "required",
         "> 0, a whole multiple of base_period_s"},
        {"base_period_s", "simulation period: every agent advances each tick", "real", period,
         "> 0"},
        {"horizon", "the plan", "map", "", ""},
        {"horizon.steps", "N, controls in a plan", "integer", "required",
         "[1, " + std::to_string(max_horizon_steps) + "]"},
        {"horizon.dt_s", "a plan step, and the DMPC period", "real", "required",
         "> 0, a whole multiple of base_period_s"},
        {"solver", "the backend: a name, or a map of name and options", "string or map",
         defaults.solver, "skein solvers lists them"},
        {"solver.name", "the backend", "string", defaults.solver, "skein solvers lists them"},
        {"solver.options", "the backend's options by name", "map", "its defaults",
         "skein solvers lists them"},
        {"compare", "what `skein compare` runs", "map", "", ""},
        {"compare.solvers",
         "the solvers `skein compare` runs without --solvers, each a name or a map of name "
         "and options (over the scenario's own where it names the same backend)",
         "list of strings or maps", "none: --solvers is required", "skein solvers lists them"},
        {"network", "who hears whom", "map", "", ""},
        {"network.type", "all-to-all, or only within range_m", "string", defaults.network.type,
         "all-to-all, range"},
        {"network.range_m", "hearing range of a range network", "real", "required for range",
         "> 0"},
        {"network.culling",
         "hand each agent only the neighbour predictions that can change its cost; exact, "
         "so the run is the same either way, only faster",
         "boolean", defaults.network.culling ? "true" : "false", "true, false"},
        {"processes", "how a run shared by several processes (mpirun) divides its agents", "map",
         "", ""},
        {"processes.repartition_every_s",
         "redo the spatial partition of the agents between processes from where they are, "
         "this often; an agent moves with its controller's state, and the run is the same "
         "either way",
         "real", format_option_value(defaults.processes.repartition_every_s),
         ">= 0 (0: never), a whole multiple of base_period_s"},
        {"safety", "how plans stay apart: none, verified, or a map of scheme and distances",
         "string or map", defaults.safety.scheme, "none, verified"},
        {"safety.scheme",
         "none: solvers' answers fly as they are; verified: only plans checked "
         "tick by tick to keep separation_m and floor_m fly",
         "string", defaults.safety.scheme, "none, verified"},
        {"safety.separation_m", "least distance between any two agents at any tick", "real",
         "the problem's", "> 0"},
        {"safety.floor_m", "lowest position (up) any agent may reach at any tick", "real",
         "the problem's, else none", "finite"},
        {"safety.margin_m",
         "extra separation the solvers' constraints ask for, so that "
         "plans made at the same time pass against each other",
         "real", "separation_m", ">= 0"},
        {"safety.revision_m",
         "how far an adopted plan may move from the committed plan it replaces, at any "
         "tick; what a neighbour may have revised unheard",
         "real", "each agent's reach bound's divergence over its horizon", "> 0"},
        {"costs", "term: W, or term: {weight: W, enabled: false}; dotted or nested names", "map",
         "the plugin's weights", "weights in [0, 1e12]"},
        {"problem", "the plugin's keys, listed below", "map", "", ""},
    };
    const std::vector<ScenarioKey> faults = fault_keys();
    out.insert(out.end() - 1, faults.begin(), faults.end());  // before "problem"
    return out;
  }();
  return keys;
}

const std::vector<std::string>& Scenario::top_level_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> names;
    for (const auto& key : common_scenario_keys()) {
      if (key.key.find('.') == std::string::npos) names.push_back(key.key);
    }
    return names;
  }();
  return keys;
}

namespace {

// The largest cost weight accepted. Weights are relative: next to a weight of 1, one
// above 1e12 leaves the other terms below double precision's resolution, and weights
// near 1e308 overflow the cost to infinity.
constexpr double max_cost_weight = 1e12;

double cost_weight(const ScenarioNode& node) {
  const double weight = node.nonnegative_double_value();
  if (weight > max_cost_weight) {
    node.fail("a weight must be in [0, 1e12] (got " + number_text(weight) +
              "); weights are relative, so scale every weight down together");
  }
  return weight;
}

// The physical scale of a scenario's numbers, by the unit its key names. Past these a
// problem has no meaning for vehicles (10,000 km, 100 km/s) and its squared distances,
// weighted and summed over a horizon, approach double precision's range; a number
// without a unit (a count, a gain, a tolerance) is held to 1e9.
struct ScaleLimit {
  std::string_view suffix;
  double limit;
  std::string_view unit;
};
constexpr ScaleLimit scale_limits[] = {
    {"_mps2", 1e5, "m/s^2"}, {"_mps", 1e5, "m/s"},   {"_m", 1e7, "m"},     {"_s", 1e9, "s"},
    {"_deg", 1e6, "deg"},    {"_dps", 1e6, "deg/s"}, {"_rad", 1e6, "rad"},
};
constexpr double unitless_limit = 1e9;

const ScaleLimit* limit_for(std::string_view key) {
  for (const ScaleLimit& limit : scale_limits) {
    if (key.size() > limit.suffix.size() &&
        key.substr(key.size() - limit.suffix.size()) == limit.suffix) {
      return &limit;
    }
  }
  return nullptr;
}

// The most values one section may expand to. YAML aliases share nodes, so a few lines
// can expand to billions ("alias bombs"); a real problem of 1000 vehicles is a few
// tens of thousands.
constexpr long long max_section_values = 200000;

// The deepest nesting a section may have. A YAML alias inside the node it names makes
// the document a cycle, which would nest without end; a real scenario nests a few
// levels.
constexpr int max_section_depth = 64;

// Walks every number under `node`; `unit` is the unit of the nearest enclosing key,
// `budget` what is left of max_section_values, `depth` how deep `node` lies.
void check_scale(const ScenarioNode& node, const ScaleLimit* unit, long long& budget,
                 int depth) {
  if (--budget < 0) {
    node.fail("this section expands to more than " + std::to_string(max_section_values) +
              " values (through YAML aliases?); write the values out");
  }
  if (depth > max_section_depth) {
    node.fail("this section nests deeper than " + std::to_string(max_section_depth) +
              " levels (a YAML alias inside the node it names?); write the values out");
  }
  if (node.is_map()) {
    for (const auto& key : node.keys()) {
      const ScaleLimit* inner = limit_for(key);
      check_scale(node[key], inner ? inner : unit, budget, depth + 1);
    }
  } else if (node.is_sequence()) {
    for (const auto& item : node.items()) check_scale(item, unit, budget, depth + 1);
  } else if (node.is_scalar()) {
    const std::string text = node.as_string();
    double value = 0.0;
    const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
    if (result.ec != std::errc() || result.ptr != text.data() + text.size())
      return;                       // not a number
    if (std::isnan(value)) return;  // the key's own reader names it
    const double limit = unit ? unit->limit : unitless_limit;
    if (!(std::abs(value) <= limit)) {
      node.fail(number_text(value) +
                " is beyond skein's physical scale (|value| <= " + number_text(limit) +
                (unit ? " for a key in " + std::string(unit->unit) : std::string(" for a number")) +
                ")");
    }
  }
}

void check_scale(const ScenarioNode& node, const ScaleLimit* unit = nullptr) {
  long long budget = max_section_values;
  check_scale(node, unit, budget, 0);
}

// Term names are dotted ("rendezvous.effort"); a scenario may write them dotted or
// nested (costs: {rendezvous: {effort: 2}}), which is also what --set costs.a.b=2
// produces. A map whose keys are only weight/enabled is a term's setting; any other map
// is a namespace.
void read_cost_settings(const ScenarioNode& node, const std::string& prefix,
                        std::vector<CostSetting>& out, int depth = 0) {
  if (depth > max_section_depth) {
    node.fail("nests deeper than " + std::to_string(max_section_depth) +
              " levels (a YAML alias inside the node it names?); write the terms out");
  }
  for (const auto& key : node.keys()) {
    const ScenarioNode entry = node[key];
    const std::string term = prefix + key;
    if (entry.is_scalar()) {
      out.push_back({term, cost_weight(entry), std::nullopt, entry});
      continue;
    }
    bool is_setting = entry.is_map();
    for (const auto& inner : entry.is_map() ? entry.keys() : std::vector<std::string>{}) {
      is_setting = is_setting && (inner == "weight" || inner == "enabled");
    }
    if (is_setting) {
      CostSetting setting{term, std::nullopt, std::nullopt, entry};
      if (entry.has("weight")) setting.weight = cost_weight(entry["weight"]);
      if (entry.has("enabled")) setting.enabled = entry["enabled"].as_bool();
      out.push_back(std::move(setting));
    } else if (entry.is_map()) {
      read_cost_settings(entry, term + ".", out, depth + 1);
    } else {
      entry.fail("expected a weight or a map of weight and enabled");
    }
  }
}

// The backend the scenario names now ("" if none).
std::string solver_name_of(const ScenarioNode& root) {
  const auto solver = root.find("solver");
  if (!solver) return "";
  if (solver->is_scalar()) return solver->as_string();
  if (solver->is_map()) {
    if (const auto name = solver->find("name"); name && name->is_scalar()) return name->as_string();
  }
  return "";
}

// `--set solver=NAME` means what `--solver NAME` does: the backend NAME, with the
// scenario's options when it names NAME already (nothing changes), else with NAME's
// defaults, the old backend's options dropped, later --set adding options (which need
// a map to go into). Any other assignment, a map value included, is left as it is.
// Empty: nothing to apply.
std::string solver_name_as_override(const std::string& assignment, const ScenarioNode& root) {
  constexpr std::string_view key = "solver=";
  if (assignment.compare(0, key.size(), key) != 0) return assignment;
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(key.size()));
  } catch (const YAML::Exception&) {
    return assignment;  // apply_override reports it
  }
  if (!value.IsScalar()) return assignment;
  // The same backend keeps its options; a scalar `solver: NAME` has none, and becomes
  // the map that later solver.options assignments go into.
  const auto solver = root.find("solver");
  if (value.Scalar() == solver_name_of(root) && solver && solver->is_map()) return "";
  return solver_override(value.Scalar());
}

}  // namespace

Scenario load_scenario(const std::filesystem::path& file,
                       const std::vector<std::string>& overrides) {
  ScenarioNode root = ScenarioNode::parse_file(file);
  for (const auto& assignment : overrides) {
    const std::string applied = solver_name_as_override(assignment, root);
    if (!applied.empty()) root.apply_override(applied);
  }
  return read_scenario(std::move(root));
}

namespace {

// The scenario's `plugins:` list, each path relative to the scenario file, so that a
// scenario and its plugin can move together.
void read_plugin_paths(const ScenarioNode& root, Scenario& s) {
  const auto plugins = root.find("plugins");
  if (!plugins) return;
  if (!plugins->is_sequence()) plugins->fail("expected a list of shared-library paths");
  const std::filesystem::path base = std::filesystem::path(root.source()).parent_path();
  for (const ScenarioNode& entry : plugins->items()) {
    const std::string text = entry.as_string();
    if (text.empty()) entry.fail("an empty path; give the path of a plugin's shared library");
    const std::filesystem::path path(text);
    s.plugins.push_back({path.is_absolute() ? path : base / path, entry});
  }
}

// duration_s, base_period_s and the horizon, which must all be whole multiples of the
// base period and fit the loop's tick count.
// Whether `ratio` (a time over base_period_s) is whole, to a relative 1e-9.
bool whole(double ratio) { return std::abs(ratio - std::round(ratio)) <= 1e-9 * ratio; }

void read_timing(const ScenarioNode& root, Scenario& s) {
  for (const char* key : {"duration_s", "base_period_s"}) {
    if (const auto node = root.find(key)) check_scale(*node, limit_for(key));
  }
  s.duration_s = root.positive_double("duration_s");
  s.base_period_s = root.positive_double("base_period_s", s.base_period_s);

  const ScenarioNode horizon = root["horizon"];
  expect_keys(horizon, common_scenario_keys(), "horizon.");
  check_scale(horizon);
  const long long steps = horizon["steps"].as_int();
  if (steps < 1 || steps > max_horizon_steps) {
    horizon["steps"].fail("must be in [1, " + std::to_string(max_horizon_steps) + "] (got " +
                          std::to_string(steps) + ")");
  }
  s.horizon.steps = static_cast<int>(steps);
  s.horizon.dt_s = horizon.positive_double("dt_s");
  if (!whole(s.horizon.dt_s / s.base_period_s)) {
    horizon["dt_s"].fail("must be a whole multiple of base_period_s (" +
                         number_text(s.base_period_s) + " s)");
  }
  const double ticks = s.duration_s / s.base_period_s;
  if (!(ticks <= static_cast<double>(max_tick_count))) {
    root["duration_s"].fail("is " + number_text(ticks) + " ticks of base_period_s (" +
                            number_text(s.base_period_s) + " s); a run may take at most " +
                            std::to_string(max_tick_count) + " ticks");
  }
  if (!whole(ticks)) {
    root["duration_s"].fail("must be a whole multiple of base_period_s (" +
                            number_text(s.base_period_s) + " s)");
  }
}

// `solver: name` or `solver: {name, options}`.
void read_solver(const ScenarioNode& solver, Scenario& s) {
  if (solver.is_scalar()) {
    s.solver = solver.as_string();
    return;
  }
  expect_keys(solver, common_scenario_keys(), "solver.");
  s.solver = solver["name"].as_string();
  if (const auto options = solver.find("options")) {
    for (const auto& key : options->keys()) s.solver_options[key] = (*options)[key].as_string();
  }
}

// An option value as a --solvers entry writes it: bare where YAML reads it back as the
// same text, else single-quoted.
std::string choice_value(const std::string& value) {
  const bool bare = !value.empty() && std::all_of(value.begin(), value.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' ||
           c == '+';
  });
  if (bare) return value;
  std::string quoted = "'";
  for (const char c : value) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  return quoted + "'";
}

// `compare: {solvers: [de, {name: de, options: {crossover_rate: 0.9}}, ...]}`, each
// entry turned into the text --solvers takes and checked as such.
void read_compare(const ScenarioNode& compare, Scenario& s) {
  expect_keys(compare, common_scenario_keys(), "compare.");
  const auto solvers = compare.find("solvers");
  if (!solvers) return;
  if (!solvers->is_sequence() || solvers->items().empty()) {
    solvers->fail("expected a list of solvers, each a name or a map of name and options");
  }
  for (const ScenarioNode& entry : solvers->items()) {
    std::string text;
    if (entry.is_scalar()) {
      text = entry.as_string();
    } else if (entry.is_map()) {
      entry.expect_only({"name", "options"});
      text = entry["name"].as_string();
      if (const auto options = entry.find("options")) {
        if (!options->is_map()) options->fail("expected a map of option names and values");
        std::string inner;
        for (const auto& key : options->keys()) {
          inner +=
              (inner.empty() ? "" : ", ") + key + ": " + choice_value((*options)[key].as_string());
        }
        text += "{" + inner + "}";
      }
    } else {
      entry.fail("expected a solver name or a map of name and options");
    }
    try {
      static_cast<void>(parse_solver_choice(text, "compare.solvers entry"));
    } catch (const InputError& e) {
      entry.fail(e.what());
    }
    if (std::find(s.compare_solvers.begin(), s.compare_solvers.end(), text) !=
        s.compare_solvers.end()) {
      entry.fail(quote_input(text) + " is listed twice; give each solver once");
    }
    s.compare_solvers.push_back(text);
  }
}

void read_network(const ScenarioNode& network, Scenario& s) {
  expect_keys(network, common_scenario_keys(), "network.");
  if (network.has("type") || !network.has("culling")) {
    s.network.type = network["type"].as_string();
  }
  if (network.has("culling")) s.network.culling = network["culling"].as_bool();
  if (s.network.type == "range") {
    s.network.range_m = network.positive_double("range_m");
  } else if (s.network.type == "all-to-all") {
    if (network.has("range_m")) network["range_m"].fail("only a 'range' network takes range_m");
  } else {
    network["type"].fail("unknown network type " + quote_input(s.network.type) +
                         "; valid types: all-to-all, range");
  }
}

void read_processes(const ScenarioNode& processes, Scenario& s) {
  expect_keys(processes, common_scenario_keys(), "processes.");
  check_scale(processes);
  if (!processes.has("repartition_every_s")) return;
  const ScenarioNode every = processes["repartition_every_s"];
  s.processes.repartition_every_s = processes.nonnegative_double("repartition_every_s");
  if (!whole(s.processes.repartition_every_s / s.base_period_s)) {
    every.fail("must be a whole multiple of base_period_s (" + number_text(s.base_period_s) +
               " s), or 0 for never");
  }
}

// `safety: scheme` or `safety: {scheme, separation_m, floor_m, margin_m, revision_m}`.
void read_safety(const ScenarioNode& safety, Scenario& s) {
  s.safety.node = safety;
  const auto scheme_of = [](const ScenarioNode& node) {
    const std::string scheme = node.as_string();
    if (scheme != "none" && scheme != "verified") {
      node.fail("unknown safety scheme " + quote_input(scheme) + "; valid schemes: none, verified");
    }
    return scheme;
  };
  if (safety.is_scalar()) {
    s.safety.scheme = scheme_of(safety);
    return;
  }
  expect_keys(safety, common_scenario_keys(), "safety.");
  s.safety.scheme = scheme_of(safety["scheme"]);
  if (safety.has("separation_m")) s.safety.separation_m = safety.positive_double("separation_m");
  if (safety.has("floor_m")) s.safety.floor_m = safety["floor_m"].as_double();
  if (safety.has("margin_m")) s.safety.margin_m = safety.nonnegative_double("margin_m");
  if (safety.has("revision_m")) s.safety.revision_m = safety.positive_double("revision_m");
}

}  // namespace

Scenario read_scenario(ScenarioNode root) {
  root.expect_only(Scenario::top_level_keys());
  Scenario s(root);
  s.name = root.get_string("name", std::filesystem::path(root.source()).stem().string());
  s.description = root.get_string("description", "");
  s.plugin = root["plugin"].as_string();
  read_plugin_paths(root, s);
  if (root.has("seed")) s.seed = root["seed"].as_uint64();
  read_timing(root, s);
  if (const auto solver = root.find("solver")) read_solver(*solver, s);
  if (const auto compare = root.find("compare")) read_compare(*compare, s);
  if (const auto network = root.find("network")) read_network(*network, s);
  if (const auto safety = root.find("safety")) read_safety(*safety, s);
  if (const auto processes = root.find("processes")) read_processes(*processes, s);
  if (const auto costs = root.find("costs")) read_cost_settings(*costs, "", s.costs);
  if (const auto faults = root.find("faults")) {
    check_scale(*faults);
    s.faults = read_faults(*faults);
  }
  s.problem = root.find("problem");
  if (s.problem) check_scale(*s.problem);
  return s;
}

std::string solver_override(const std::string& name) {
  std::string quoted = "'";
  for (const char c : name) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  return "solver={name: " + quoted + "'}";
}

std::unique_ptr<Network> make_network(const NetworkSetting& setting) {
  if (setting.type == "range") return std::make_unique<RangeLimitedNetwork>(setting.range_m);
  return std::make_unique<AllToAllNetwork>();
}

}  // namespace skein
