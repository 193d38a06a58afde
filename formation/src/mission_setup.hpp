#pragma once
// The phase a run flies besides DMPC (formation_config.hpp's Phase): a mission's
// take-off, assembly and exit settings, or an assembly run's circle guidance.
#include "formation_config.hpp"
#include "formation_keys.hpp"
#include "skein/scenario/plugin.hpp"

namespace skein::formation {

// The phase `keys` (read from `problem`) ask for; throws InputError at the key of a
// conflict. A mission's fleet and destination are filled in by complete_mission.
Phase read_phase(const FormationKeys& keys, const ScenarioNode& problem, const Horizon& horizon);

// With the vehicles, destination and slots known: the mission's fleet, its validation
// and its exit (the window's reach and the predicted exit's fold table); `node` is
// problem.mission.
void complete_mission(const ScenarioNode& node, Config& config, const PluginContext& context);

}  // namespace skein::formation
