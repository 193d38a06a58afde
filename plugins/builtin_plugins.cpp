#include "skein/plugins/builtin_plugins.hpp"

#include "skein/formation/formation_plugin.hpp"
#include "skein/rendezvous/rendezvous_plugin.hpp"

namespace skein::plugins {

void register_builtin_plugins(PluginRegistry& registry) {
  registry.add(formation::make_formation_plugin());
  registry.add(rendezvous::make_rendezvous_plugin());
}

const PluginRegistry& builtin_plugins() {
  static const PluginRegistry registry = [] {
    PluginRegistry r;
    register_builtin_plugins(r);
    return r;
  }();
  return registry;
}

}  // namespace skein::plugins
