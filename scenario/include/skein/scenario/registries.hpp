#pragma once
// Registries: everything a run can be composed from, by name — the problem types
// (ProblemPlugin) and the solver backends. The `skein` tool starts from the built-in
// ones and lets each run-time plugin (plugin_export.hpp) add its own; a C++ user
// composes the same set for ScenarioRun.
#include "skein/scenario/plugin.hpp"
#include "skein/framework/optimization/solver_registry.hpp"

namespace skein {

struct Registries {
  PluginRegistry problems;
  SolverRegistry solvers;
};

}  // namespace skein
