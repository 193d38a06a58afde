#pragma once
// The formation plugin's entry to its set-up: make_config turns the declared keys
// (formation_keys.hpp) into the settings (formation_config.hpp), with the checks that
// relate several keys; the vehicles and agents are vehicle_setup.hpp's, the phase before
// DMPC mission_setup.hpp's, and each agent's costs agent_costs.hpp's.
#include "agent_costs.hpp"
#include "formation_config.hpp"
#include "formation_keys.hpp"
#include "skein/scenario/plugin.hpp"
#include "vehicle_setup.hpp"

namespace skein::formation {

// Throws InputError naming the file, line and key of any bad or conflicting entry;
// `keys` was read from `problem`.
Config make_config(const FormationKeys& keys, const ScenarioNode& problem,
                   const PluginContext& context);

}  // namespace skein::formation
