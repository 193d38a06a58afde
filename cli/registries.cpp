#include "registries.hpp"

#include <filesystem>
#include <set>

#include "skein/framework/error.hpp"
#include "skein/plugins/plugin_loader.hpp"

namespace skein::cli {

void add_plugin_option(CLI::App& command, std::vector<std::string>& plugins) {
  command
      .add_option("--plugin", plugins,
                  "Load a run-time plugin (a shared library built against this skein) that "
                  "adds problem types or solver backends; repeatable. Only this path is opened")
      ->allow_extra_args(false);
}

Registries command_registries(const std::vector<std::string>& plugins, const Scenario* scenario) {
  Registries registries = plugins::builtin_registries();
  std::set<std::filesystem::path> loaded;
  // False when `path` names a file loaded already (by --plugin and the scenario both).
  const auto first_time = [&loaded](const std::filesystem::path& path) {
    std::error_code error;
    const auto canonical = std::filesystem::weakly_canonical(path, error);
    return error || loaded.insert(canonical).second;
  };
  for (const auto& plugin : plugins) {
    if (plugin.empty()) throw InputError("--plugin '': give the path of a plugin's shared library");
    if (first_time(plugin)) plugins::load_plugin(plugin, registries);
  }
  if (scenario != nullptr) {
    for (const ScenarioPlugin& plugin : scenario->plugins) {
      if (!first_time(plugin.path)) continue;
      try {
        plugins::load_plugin(plugin.path, registries);
      } catch (const InputError& refused) {
        plugin.node.fail(refused.what());
      }
    }
  }
  return registries;
}

}  // namespace skein::cli
