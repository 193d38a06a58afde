#pragma once
// The scenario's `faults:` map, read and listed (the keys are declared once, in
// FaultSettings::visit, skein/framework/loop/fault_model.hpp).
#include <vector>

#include "skein/framework/loop/fault_model.hpp"
#include "skein/scenario/scenario_keys.hpp"
#include "skein/scenario/scenario_node.hpp"

namespace skein {

// Reads the `faults:` map itself (the node of key `faults`, not the document): ranges
// are checked here, errors name file:line and the key; agent names are checked by
// FaultModel, which knows the agents.
FaultSettings read_faults(const ScenarioNode& faults);

// The `faults` key and every key under it ("faults.dropouts[].agent"), in the form of
// common_scenario_keys(), for `skein plugins` and the top-level key check.
std::vector<ScenarioKey> fault_keys();

}  // namespace skein
