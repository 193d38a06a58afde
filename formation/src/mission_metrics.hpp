#pragma once
// A mission's metrics (mission.hpp; docs/formation.md has the definitions): Table 3's
// stable time and distance, when assembly ended and cruise began, Fig. 8's wing-to-leader
// distances and, on the orbit, the exit and Fig. 7's tracking.
#include <vector>

#include "skein/formation/mission.hpp"
#include "skein/framework/metrics/closest_pair.hpp"
#include "skein/framework/metrics/formation_error.hpp"
#include "skein/scenario/plugin.hpp"
#include "skein/framework/loop/run_record.hpp"

namespace skein::formation {

// `wing_errors` are the distances of every wing to its slot around the leader.
std::vector<Metric> mission_metrics(const MissionSettings& mission, const RunRecord& record,
                                    const FormationError& wing_errors);

// Per tick, the closest pair of airborne vehicles (+inf: none): a mission's vehicles
// share the runway, so only pairs in the air count.
std::vector<ClosestPair> airborne_closest_pairs(const RunRecord& record);

}  // namespace skein::formation
