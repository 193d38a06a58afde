#include "skein/plugins/plugin_loader.hpp"

#include <cstring>
#include <map>
#include <mutex>
#include <set>

#include <boost/dll/shared_library.hpp>

#include "skein/framework/error.hpp"
#include "skein/scenario/plugin_export.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "skein/solvers/builtin_solvers.hpp"

namespace skein::plugins {

namespace fs = std::filesystem;

namespace {

// Every library loaded in this process, by canonical path, never unloaded (see the
// header): leaked on purpose, so that no static destructor unloads one while objects
// it made are still alive.
std::mutex& libraries_mutex() {
  static std::mutex mutex;
  return mutex;
}
std::map<fs::path, boost::dll::shared_library>& libraries() {
  static auto* loaded = new std::map<fs::path, boost::dll::shared_library>();
  return *loaded;
}

std::string abi_text(const PluginAbi& abi) {
  return "skein " + printable_input(abi.skein_version ? abi.skein_version : "(none)", 40) +
         ", C++ ABI " + std::to_string(abi.gxx_abi) +
         (abi.cxx11_strings == 1 ? " with" : " without") + " the C++11 std::string";
}

[[noreturn]] void refuse(const fs::path& path, const std::string& why) {
  throw InputError("plugin " + quote_path(path.string()) + ": " + why);
}

std::vector<std::string> added_names(const std::vector<std::string>& before,
                                     const std::vector<std::string>& after) {
  const std::set<std::string> old(before.begin(), before.end());
  std::vector<std::string> out;
  for (const auto& name : after) {
    if (!old.count(name)) out.push_back(name);
  }
  return out;
}

}  // namespace

LoadedPlugin load_plugin(const fs::path& path, Registries& registries) {
  std::error_code error;
  if (path.empty()) throw InputError("plugin path is empty; give the path of a shared library");
  const fs::file_status status = fs::status(path, error);
  if (!fs::exists(status)) refuse(path, "no such file");
  if (!fs::is_regular_file(status)) refuse(path, "not a regular file (a shared library is)");
  const fs::path canonical = fs::canonical(path, error);
  if (error) refuse(path, "cannot resolve the path: " + error.message());

  const std::lock_guard lock(libraries_mutex());
  auto found = libraries().find(canonical);
  if (found == libraries().end()) {
    boost::dll::shared_library opened;
    try {
      // Local binding keeps one plugin's symbols from satisfying another's; lazy
      // binding lets the version check run before any skein function of a mismatched
      // plugin is resolved.
      opened.load(canonical, boost::dll::load_mode::rtld_lazy | boost::dll::load_mode::rtld_local);
    } catch (const std::exception& failure) {
      refuse(path, std::string("cannot be loaded as a shared library: ") + failure.what());
    }
    found = libraries().emplace(canonical, std::move(opened)).first;
  }
  boost::dll::shared_library& library = found->second;
  if (!library.has(plugin_abi_symbol) || !library.has(plugin_register_symbol)) {
    refuse(path, std::string("is not a skein plugin: it does not define ") + plugin_abi_symbol +
                     " and " + plugin_register_symbol +
                     " (a plugin names its registration function with "
                     "SKEIN_PLUGIN, from <skein/scenario/plugin_export.hpp>)");
  }
  const PluginAbi* abi = library.get<PluginAbiFunction>(plugin_abi_symbol)();
  const PluginAbi here = SKEIN_PLUGIN_ABI_HERE;
  if (abi == nullptr || abi->layout != plugin_abi_layout) {
    refuse(path, "was built against a skein whose plugin record has another layout (" +
                     std::to_string(abi ? abi->layout : 0) + ", this skein reads layout " +
                     std::to_string(plugin_abi_layout) + ", " + abi_text(here) +
                     "); rebuild the plugin against this skein");
  }
  const bool same_version =
      abi->skein_version != nullptr && std::strcmp(abi->skein_version, library_version()) == 0;
  if (!same_version || abi->gxx_abi != here.gxx_abi || abi->cxx11_strings != here.cxx11_strings) {
    PluginAbi running = here;
    running.skein_version = library_version();
    refuse(path, "was built against " + abi_text(*abi) + "; this is " + abi_text(running) +
                     ": rebuild the plugin against this skein (find_package(skein " +
                     library_version() + " EXACT))");
  }

  // Registration works on copies, so that a plugin that throws, or that adds a name
  // already taken, leaves the registries as they were.
  Registries trial = registries;
  try {
    library.get<PluginRegisterFunction>(plugin_register_symbol)(trial);
  } catch (const std::exception& failure) {
    refuse(path, std::string("its registration failed: ") + failure.what());
  }
  LoadedPlugin plugin;
  plugin.path = canonical;
  plugin.problems = added_names(registries.problems.names(), trial.problems.names());
  plugin.solvers = added_names(registries.solvers.names(), trial.solvers.names());
  if (plugin.problems.empty() && plugin.solvers.empty()) {
    refuse(path, "its registration added neither a problem type nor a solver backend");
  }
  registries = std::move(trial);
  return plugin;
}

std::vector<LoadedPlugin> load_plugins(const std::vector<fs::path>& paths, Registries& registries) {
  std::vector<LoadedPlugin> out;
  std::set<fs::path> seen;
  for (const auto& path : paths) {
    std::error_code error;
    const fs::path canonical = fs::weakly_canonical(path, error);
    if (!error && !seen.insert(canonical).second) continue;
    out.push_back(load_plugin(path, registries));
  }
  return out;
}

Registries builtin_registries() {
  Registries registries;
  registries.problems = builtin_plugins();
  registries.solvers = solvers::builtin_solvers();
  return registries;
}

}  // namespace skein::plugins
