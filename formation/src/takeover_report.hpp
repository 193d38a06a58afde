#pragma once
// What a finished run says about its leader (leader_takeover.hpp): who led at the end,
// the formation around that leader, and the warnings for the run's summary when a wing
// had no leader to form on (docs/formation.md, "Losing the leader").
#include <string>
#include <vector>

#include "formation_config.hpp"
#include "skein/scenario/plugin.hpp"
#include "skein/framework/loop/run_record.hpp"

namespace skein::formation {

// With a takeover in the run: takeover_time_s, takeover_leader and the formation error
// around the final leader with the slots moved to it; nothing without one.
void add_takeover_metrics(const Config& config, const RunRecord& record, std::vector<Metric>& out);

// One sentence per wing that never heard the leader it followed, per wing that lost it
// for longer than the timeout without a takeover, and one if the vehicles disagree on
// the leader at the end.
std::vector<std::string> formation_warnings(const Config& config, const RunRecord& record);

}  // namespace skein::formation
