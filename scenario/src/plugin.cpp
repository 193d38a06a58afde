#include "skein/scenario/plugin.hpp"

#include "skein/framework/error.hpp"

namespace skein {

std::vector<CostTermInfo> describe_cost(const Cost& cost) {
  std::vector<CostTermInfo> out;
  for (const auto& entry : cost.entries()) {
    out.push_back({entry.term->name(), entry.weight, entry.term->description()});
  }
  return out;
}

void PluginRegistry::add(std::shared_ptr<const ProblemPlugin> plugin) {
  SKEIN_ASSERT(plugin != nullptr, "PluginRegistry::add needs a plugin");
  for (const auto& existing : plugins_) {
    if (existing->name() == plugin->name()) {
      throw Error("plugin '" + plugin->name() + "' registered twice");
    }
  }
  plugins_.push_back(std::move(plugin));
}

const ProblemPlugin& PluginRegistry::get(const std::string& name) const {
  for (const auto& plugin : plugins_) {
    if (plugin->name() == name) return *plugin;
  }
  throw InputError("unknown plugin " + quote_input(name) + "; valid plugins: " + join(names()) +
                   " (a problem type from a shared library is loaded with --plugin PATH or "
                   "the scenario's plugins: [PATH])");
}

std::vector<std::shared_ptr<const ProblemPlugin>> PluginRegistry::list() const { return plugins_; }

std::vector<std::string> PluginRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& plugin : plugins_) out.push_back(plugin->name());
  return out;
}

void expect_keys(const ScenarioNode& node, const std::vector<ScenarioKey>& keys,
                 const std::string& prefix) {
  std::vector<std::string> allowed;
  for (const auto& key : keys) {
    if (key.key.rfind(prefix, 0) != 0) continue;
    const std::string rest = key.key.substr(prefix.size());
    const std::string first = rest.substr(0, rest.find_first_of(".["));
    bool seen = false;
    for (const auto& name : allowed) seen = seen || name == first;
    if (!seen && !first.empty()) allowed.push_back(first);
  }
  node.expect_only(allowed);
}

}  // namespace skein
