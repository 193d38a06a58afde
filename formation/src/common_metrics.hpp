#pragma once
// Measures every kind of formation run shares: the lowest airborne altitude and circle
// tracking (docs/formation.md defines each).
#include <vector>

#include "formation_config.hpp"
#include "skein/formation/circle_guidance.hpp"
#include "skein/scenario/plugin.hpp"
#include "skein/framework/loop/run_record.hpp"

namespace skein::formation {

// The lowest altitude of any airborne vehicle over the run, when and which, and the
// ticks with an airborne vehicle below its floor.
void add_lowest_airborne(const Config& config, const RunRecord& record, std::vector<Metric>& out);

// Circle tracking (Fig. 2, Fig. 7): |distance to the centre - R| / R, [agent][tick].
std::vector<std::vector<double>> tracking_errors(const RunRecord& record, const Orbit& orbit);

}  // namespace skein::formation
