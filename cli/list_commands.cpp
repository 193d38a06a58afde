// skein solvers | skein plugins: what this build offers, with options and keys.
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "registries.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/options.hpp"
#include "skein/framework/scenario.hpp"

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
    std::cout << "Scenario keys common to every plugin: " << join(Scenario::top_level_keys())
              << "\n\n";
    for (const auto& plugin : command_registries(*plugins).problems.list()) {
      std::cout << plugin->name() << " — " << plugin->summary() << "\n  problem: keys\n";
      std::size_t width = 0;
      for (const auto& key : plugin->keys()) width = std::max(width, key.key.size() + 2);
      for (const auto& key : plugin->keys()) {
        std::cout << "    " << std::left << std::setw(static_cast<int>(width)) << key.key
                  << key.meaning << "\n";
      }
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
