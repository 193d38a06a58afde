#pragma once
// The problem plugins built into the `skein` tool.
#include "skein/scenario/plugin.hpp"

namespace skein::plugins {

void register_builtin_plugins(PluginRegistry& registry);
const PluginRegistry& builtin_plugins();

}  // namespace skein::plugins
