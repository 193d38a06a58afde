#pragma once
// An assembly run's metrics (circle guidance for the whole run, Fig. 2): each vehicle's
// convergence to the orbit, its final error and oscillation, and how often the adaptive
// lambda interval was empty.
#include <vector>

#include "formation_config.hpp"
#include "skein/scenario/plugin.hpp"
#include "skein/framework/loop/run_record.hpp"

namespace skein::formation {

// Oscillation is the tracking error's spread over this last stretch of the run.
inline constexpr double kSpreadWindowS = 10.0;

std::vector<Metric> assembly_metrics(const Assembly& assembly, const Config& config,
                                     const RunRecord& record);
// Per tick: each vehicle's tracking error.
MetricTable assembly_step_metrics(const Assembly& assembly, const RunRecord& record);

}  // namespace skein::formation
