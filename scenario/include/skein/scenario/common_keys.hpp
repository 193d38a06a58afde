#pragma once
// The scenario keys every plugin shares (name, seed, horizon, solver, network, ...),
// each declared once with its type, default, valid values and meaning: read_scenario
// accepts exactly these keys (and names them when it refuses another), and `skein
// plugins` prints this list. The defaults shown are those of a Scenario as
// scenario.hpp initialises it. A plugin's own keys, under `problem:`, are
// ProblemPlugin::keys().
#include <vector>

#include "skein/scenario/scenario_keys.hpp"

namespace skein {

const std::vector<ScenarioKey>& common_scenario_keys();

}  // namespace skein
