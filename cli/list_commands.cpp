// skein solvers | skein plugins: what this build offers, with options and keys.
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "registries.hpp"
#include "skein/scenario/common_keys.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/optimization/options.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/scenario/scenario_keys.hpp"

namespace skein::cli {

namespace {

// "needs exact gradients; takes inequality and equality constraints; ..."
std::string describe(const SolverCapabilities& c) {
  std::vector<std::string> parts;
  if (c.needs_gradient) parts.push_back("needs exact gradients");
  if (c.handles_equality_constraints) {
    parts.push_back("takes inequality and equality constraints");
  } else if (c.handles_constraints) {
    parts.push_back("takes inequality constraints");
  } else {
    parts.push_back("no constraints");
  }
  if (c.stochastic) parts.push_back("stochastic (seeded)");
  if (c.uses_previous_best && c.uses_previous_population) {
    parts.push_back("warm start: previous plan and population");
  } else if (c.uses_previous_best) {
    parts.push_back("warm start: previous plan");
  } else if (c.uses_previous_population) {
    parts.push_back("warm start: previous population");
  } else {
    parts.push_back("starts afresh");
  }
  std::string out;
  for (const auto& part : parts) out += (out.empty() ? "" : "; ") + part;
  return out;
}

// One line per key: name, type, default, valid values, meaning, in columns, under
// `heading`.
void print_keys(const std::string& heading, const std::vector<ScenarioKey>& keys) {
  std::size_t key_width = 3;
  std::size_t type_width = 4;
  std::size_t default_width = 7;
  std::size_t valid_width = 5;
  for (const auto& key : keys) {
    key_width = std::max(key_width, key.key.size());
    type_width = std::max(type_width, key.type.size());
    default_width = std::max(default_width, key.default_value.size());
    valid_width = std::max(valid_width, key.valid.size());
  }
  const auto row = [&](const std::string& key, const std::string& type,
                       const std::string& default_value, const std::string& valid,
                       const std::string& meaning) {
    std::cout << "    " << std::left << std::setw(static_cast<int>(key_width + 2)) << key
              << std::setw(static_cast<int>(type_width + 2)) << type
              << std::setw(static_cast<int>(default_width + 2)) << default_value
              << std::setw(static_cast<int>(valid_width + 2)) << valid << meaning << "\n";
  };
  std::cout << heading << "\n";
  row("key", "type", "default", "valid", "meaning");
  for (const auto& key : keys) row(key.key, key.type, key.default_value, key.valid, key.meaning);
}

}  // namespace

Action add_solvers_command(CLI::App& app) {
  CLI::App* command =
      app.add_subcommand("solvers", "List every solver backend with its options and defaults");
  auto plugins = std::make_shared<std::vector<std::string>>();
  add_plugin_option(*command, *plugins);
  return [plugins] {
    for (const auto& solver : command_registries(*plugins).solvers.list()) {
      std::cout << solver.name << " — " << solver.summary;
      if (!solver.available) std::cout << " [" << solver.unavailable_reason << "]";
      std::cout << "\n    " << describe(solver.capabilities) << "\n";
      std::size_t name_width = 0;
      for (const auto& option : solver.options)
        name_width = std::max(name_width, option.name.size());
      for (const auto& option : solver.options) {
        std::cout << "    " << std::left << std::setw(static_cast<int>(name_width + 2))
                  << option.name << std::setw(8) << option.type << std::setw(10)
                  << option.default_value << option.description << "\n";
      }
      std::cout << "\n";
    }
    std::cout << "Set options in a scenario (solver: {name: de, options: {population: 40}}) or "
                 "with --set solver.options.population=40.\n";
    return exit_ok;
  };
}

Action add_plugins_command(CLI::App& app) {
  CLI::App* command =
      app.add_subcommand("plugins", "List every problem type with its scenario keys");
  auto plugins = std::make_shared<std::vector<std::string>>();
  add_plugin_option(*command, *plugins);
  return [plugins] {
    print_keys("Scenario keys common to every plugin", common_scenario_keys());
    std::cout << "\n";
    for (const auto& plugin : command_registries(*plugins).problems.list()) {
      std::cout << plugin->name() << " — " << plugin->summary() << "\n";
      print_keys("  problem: keys (a[].b is key b of every entry of the list a)", plugin->keys());
      std::cout << "  cost terms (reweight or disable under costs:), default weight, meaning\n";
      for (const auto& term : plugin->cost_terms()) {
        std::cout << "    " << std::left << std::setw(26) << term.name << std::setw(10)
                  << format_option_value(term.default_weight) << term.meaning << "\n";
      }
      std::cout << "\n";
    }
    return exit_ok;
  };
}

}  // namespace skein::cli
