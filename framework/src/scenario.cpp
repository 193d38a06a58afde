#include "skein/framework/scenario.hpp"

#include <cmath>

#include "skein/framework/error.hpp"

namespace skein {

const std::vector<std::string>& Scenario::top_level_keys() {
  static const std::vector<std::string> keys{"name",       "description",   "plugin",  "seed",
                                             "duration_s", "base_period_s", "horizon", "solver",
                                             "network",    "costs",         "problem"};
  return keys;
}

namespace {

// Term names are dotted ("rendezvous.effort"); a scenario may write them dotted or
// nested (costs: {rendezvous: {effort: 2}}), which is also what --set costs.a.b=2
// produces. A map whose keys are only weight/enabled is a term's setting; any other map
// is a namespace.
void read_cost_settings(const ScenarioNode& node, const std::string& prefix,
                        std::vector<CostSetting>& out) {
  for (const auto& key : node.keys()) {
    const ScenarioNode entry = node[key];
    const std::string term = prefix + key;
    if (entry.is_scalar()) {
      out.push_back({term, entry.nonnegative_double_value(), std::nullopt, entry});
      continue;
    }
    bool is_setting = entry.is_map();
    for (const auto& inner : entry.is_map() ? entry.keys() : std::vector<std::string>{}) {
      is_setting = is_setting && (inner == "weight" || inner == "enabled");
    }
    if (is_setting) {
      CostSetting setting{term, std::nullopt, std::nullopt, entry};
      if (entry.has("weight")) setting.weight = entry.nonnegative_double("weight");
      if (entry.has("enabled")) setting.enabled = entry["enabled"].as_bool();
      out.push_back(std::move(setting));
    } else if (entry.is_map()) {
      read_cost_settings(entry, term + ".", out);
    } else {
      entry.fail("expected a weight or a map of weight and enabled");
    }
  }
}

}  // namespace

Scenario load_scenario(const std::filesystem::path& file,
                       const std::vector<std::string>& overrides) {
  ScenarioNode root = ScenarioNode::parse_file(file);
  for (const auto& assignment : overrides) {
    const auto equals = assignment.find('=');
    if (equals == std::string::npos || equals == 0) {
      throw InputError("--set expects key=value (got '" + assignment + "')");
    }
    root.set_path(assignment.substr(0, equals), assignment.substr(equals + 1));
  }
  return read_scenario(std::move(root));
}

Scenario read_scenario(ScenarioNode root) {
  root.expect_only(Scenario::top_level_keys());
  Scenario s(root);
  s.name = root.get_string("name", std::filesystem::path(root.source()).stem().string());
  s.description = root.get_string("description", "");
  s.plugin = root["plugin"].as_string();
  s.seed = root.has("seed") ? root["seed"].as_uint64() : 0;
  s.duration_s = root.positive_double("duration_s");
  s.base_period_s = root.positive_double("base_period_s", 0.1);

  const ScenarioNode horizon = root["horizon"];
  horizon.expect_only({"steps", "dt_s"});
  const long long steps = horizon["steps"].as_int();
  if (steps < 1 || steps > 1000)
    horizon["steps"].fail("must be in [1, 1000] (got " + std::to_string(steps) + ")");
  s.horizon.steps = static_cast<int>(steps);
  s.horizon.dt_s = horizon.positive_double("dt_s");
  const double ratio = s.horizon.dt_s / s.base_period_s;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    horizon["dt_s"].fail("must be a whole multiple of base_period_s (" +
                         std::to_string(s.base_period_s) + " s)");
  }
  const double ticks = s.duration_s / s.base_period_s;
  if (std::abs(ticks - std::round(ticks)) > 1e-9 * ticks) {
    root["duration_s"].fail("must be a whole multiple of base_period_s (" +
                            std::to_string(s.base_period_s) + " s)");
  }

  if (const auto solver = root.find("solver")) {
    if (solver->is_scalar()) {
      s.solver = solver->as_string();
    } else {
      solver->expect_only({"name", "options"});
      s.solver = (*solver)["name"].as_string();
      if (const auto options = solver->find("options")) {
        for (const auto& key : options->keys()) s.solver_options[key] = (*options)[key].as_string();
      }
    }
  }

  if (const auto network = root.find("network")) {
    network->expect_only({"type", "range_m"});
    s.network.type = (*network)["type"].as_string();
    if (s.network.type == "range") {
      s.network.range_m = network->positive_double("range_m");
    } else if (s.network.type == "all-to-all") {
      if (network->has("range_m"))
        (*network)["range_m"].fail("only a 'range' network takes range_m");
    } else {
      (*network)["type"].fail("unknown network type '" + s.network.type +
                              "'; valid types: all-to-all, range");
    }
  }

  if (const auto costs = root.find("costs")) read_cost_settings(*costs, "", s.costs);

  s.problem = root.find("problem");
  return s;
}

std::unique_ptr<Network> make_network(const NetworkSetting& setting) {
  if (setting.type == "range") return std::make_unique<RangeLimitedNetwork>(setting.range_m);
  return std::make_unique<AllToAllNetwork>();
}

}  // namespace skein
