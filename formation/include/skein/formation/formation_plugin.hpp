#pragma once
// The paper's multi-UAV formation reconfiguration problem as a plugin (SPEC sections 1
// and 3): fixed-wing vehicles, a leader that steers for the destination and wings that
// take their slots in a formation around it, each with the cost of eq. 3-10.
#include <memory>

#include "skein/scenario/plugin.hpp"

namespace skein::formation {

std::shared_ptr<const ProblemPlugin> make_formation_plugin();

}  // namespace skein::formation
