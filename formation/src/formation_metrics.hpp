#pragma once
// The formation plugin's metrics from a finished run: formation error and time (Fig. 11),
// separation, the leader's arrival; a mission's Table 3 and Figs. 7-8 figures
// (mission_metrics.hpp); circle tracking for an assembly run (assembly_metrics.hpp).
// docs/formation.md defines each.
#include <vector>

#include "formation_config.hpp"
#include "skein/scenario/plugin.hpp"
#include "skein/framework/loop/run_record.hpp"

namespace skein::formation {

// The leader has arrived once within this of the destination (leader_arrival_time_s).
inline constexpr double kArrivalRadiusM = 100.0;

std::vector<Metric> formation_metrics(const Config& config, const RunRecord& record);
// Per tick: summed and largest wing error, closest pair, each wing's error; a mission
// adds wing-to-leader distances and, on the orbit, tracking errors.
MetricTable formation_step_metrics(const Config& config, const RunRecord& record);

}  // namespace skein::formation
