#pragma once
// The formation plugin's headline (headline.hpp), read from its metrics
// (formation_metrics.cpp): for a mission, when the formation became stable and whether it
// held, when it left the orbit, the closest airborne pair and where the leader is at the
// end; for a reconfiguration alone, when it formed, the final largest wing error and the
// closest pair. A metric the run lacks leaves its line out; an assembly run (circle
// guidance alone) has none, and gets the framework's.
#include <vector>

#include "formation_config.hpp"
#include "skein/experiment/headline.hpp"
#include "skein/scenario/plugin.hpp"
#include "skein/framework/loop/run_record.hpp"

namespace skein::formation {

std::vector<HeadlineResult> formation_headline(const Config& config, const RunRecord& record,
                                               const std::vector<Metric>& metrics);

}  // namespace skein::formation
