#pragma once
// The registry of every backend built into skein.
#include "skein/framework/optimization/solver_registry.hpp"

namespace skein::solvers {

// Registers skein's built-in backends into `registry`.
void register_builtin_solvers(SolverRegistry& registry);

// A registry holding exactly the built-in backends, built on first use.
const SolverRegistry& builtin_solvers();

}  // namespace skein::solvers
