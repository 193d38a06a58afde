#pragma once
// A run-time plugin: a shared library that adds problem types and/or solver backends
// to the `skein` tool, which loads it from an explicit path (`--plugin PATH`, or a
// scenario's `plugins: [PATH]`). The library defines one registration function and
// names it once:
//
//   void register_mine(skein::Registries& registries) {
//     registries.problems.add(std::make_shared<MyProblem>());
//     registries.solvers.add(my_solver_info(), make_my_solver);
//   }
//   SKEIN_PLUGIN(register_mine)
//
// SKEIN_PLUGIN also records the skein version and C++ ABI the plugin was compiled
// against. The loader reads that record before calling anything else in the library and
// refuses a plugin built against another skein (the message names both versions):
// skein promises no binary compatibility between versions, so a plugin is rebuilt with
// each skein it runs in (find_package(skein VERSION EXACT)).
#include "skein/scenario/registries.hpp"
#include "skein/framework/version.hpp"

namespace skein {

// What a plugin was built against. Plain C data, and `layout` first, so that a loader
// can read it from any plugin, even one whose C++ types do not match its own.
struct PluginAbi {
  int layout;                 // plugin_abi_layout when the plugin was compiled
  const char* skein_version;  // SKEIN_VERSION_STRING
  int gxx_abi;                // __GXX_ABI_VERSION: the compiler's C++ ABI
  int cxx11_strings;          // _GLIBCXX_USE_CXX11_ABI: std::string's layout
};
inline constexpr int plugin_abi_layout = 1;

// The record for code compiled now, with this header: what SKEIN_PLUGIN stores in a
// plugin, and what the loader compares it with.
#if defined(__GXX_ABI_VERSION)
#define SKEIN_DETAIL_GXX_ABI __GXX_ABI_VERSION
#else
#define SKEIN_DETAIL_GXX_ABI 0
#endif
#if defined(_GLIBCXX_USE_CXX11_ABI)
#define SKEIN_DETAIL_CXX11_STRINGS _GLIBCXX_USE_CXX11_ABI
#else
#define SKEIN_DETAIL_CXX11_STRINGS -1
#endif
#define SKEIN_PLUGIN_ABI_HERE \
  ::skein::PluginAbi { ::skein::plugin_abi_layout, SKEIN_VERSION_STRING, SKEIN_DETAIL_GXX_ABI, SKEIN_DETAIL_CXX11_STRINGS }

// The two symbols the loader looks up, by these names.
using PluginAbiFunction = const PluginAbi*();
using PluginRegisterFunction = void(Registries&);
inline constexpr const char* plugin_abi_symbol = "skein_plugin_abi";
inline constexpr const char* plugin_register_symbol = "skein_plugin_register";

}  // namespace skein

// Defines the plugin's two entry points; `register_function` is a
// `void(skein::Registries&)` that may throw (an InputError, say, if its own
// configuration is bad): the loader reports what it threw and loads nothing of it.
#define SKEIN_PLUGIN(register_function)                                                \
  extern "C" __attribute__((visibility("default"))) const ::skein::PluginAbi*          \
  skein_plugin_abi() {                                                                 \
    static const ::skein::PluginAbi abi = SKEIN_PLUGIN_ABI_HERE;                       \
    return &abi;                                                                       \
  }                                                                                    \
  extern "C" __attribute__((visibility("default"))) void skein_plugin_register(        \
      ::skein::Registries& registries) {                                               \
    register_function(registries);                                                     \
  }
