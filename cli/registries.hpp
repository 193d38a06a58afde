#pragma once
// The problem types and solver backends a command can use: the built-in ones, plus the
// run-time plugins named by --plugin (repeatable) and by a scenario's `plugins:` key.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "skein/scenario/registries.hpp"
#include "skein/scenario/scenario.hpp"

namespace skein::cli {

void add_plugin_option(CLI::App& command, std::vector<std::string>& plugins);

// Built-in registries with each --plugin loaded in order, then each of the scenario's
// plugins (if a scenario is given); a plugin named by both is loaded once. A plugin
// refused while loading is an InputError naming it (and, for a scenario's entry, the
// file and line).
Registries command_registries(const std::vector<std::string>& plugins,
                              const Scenario* scenario = nullptr);

}  // namespace skein::cli
