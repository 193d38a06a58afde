#pragma once
// Loading run-time plugins (plugin_export.hpp) into a Registries, with Boost.DLL.
//
// Only the path given is opened: a relative path is taken from the current directory
// (a scenario's `plugins:` entries are resolved against the scenario file's directory
// before they get here), and no search path is consulted. A plugin is refused — with
// an InputError naming the file and the reason, and nothing of it registered — when
// the file is missing or is not a loadable shared library, when it lacks the
// SKEIN_PLUGIN entry points, when it was built against another skein version or C++
// ABI (both are named), or when its registration throws or adds a name that exists.
//
// A loaded library stays loaded until the process exits: the objects it made (problem
// plugins, solver factories, and everything those build) have code in it, and may be
// held anywhere.
#include <filesystem>
#include <string>
#include <vector>

#include "skein/scenario/registries.hpp"

namespace skein::plugins {

struct LoadedPlugin {
  std::filesystem::path path;          // as canonical path
  std::vector<std::string> problems;   // the problem types it added
  std::vector<std::string> solvers;    // the solver backends it added
};

// Loads `path` into `registries`. Loading a file whose names `registries` already
// holds is refused like any other clash of names.
LoadedPlugin load_plugin(const std::filesystem::path& path, Registries& registries);

// Loads each path in order, skipping any that names a file loaded earlier in the list
// (the same plugin given by --plugin and by a scenario's plugins: key).
std::vector<LoadedPlugin> load_plugins(const std::vector<std::filesystem::path>& paths,
                                       Registries& registries);

// The built-in problem types and solver backends of the `skein` tool.
Registries builtin_registries();

}  // namespace skein::plugins
