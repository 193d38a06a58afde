#pragma once
// What a finished unicycle run is judged by. With e_i(t) = |p_i(t) - slot_i(t)| and
// E(t) = max_i e_i(t):
//
//   final_max_slot_error_m  E at the last tick
//   formed_at_s             the first time from which E stays below formed_tolerance_m
//                           to the end (null: never formed)
//   min_separation_m        the smallest distance between any two robots over the run
//   ticks_below_separation  recorded ticks with a pair closer than separation_m
//
// and per tick (metrics.csv): time_s, max_slot_error_m, min_separation_m. The core measures
// them (formation_error.hpp, closest_pair.hpp); the plugin says where the slots are. The
// run's headline (headline.hpp) reads three of them in words.
#include <vector>

#include <skein/experiment/headline.hpp>
#include <skein/scenario/plugin.hpp>
#include <skein/framework/loop/run_record.hpp>

#include "formation_config.hpp"

namespace unicycle {

std::vector<skein::Metric> formation_metrics(const skein::RunRecord& record,
                                             const FormationConfig& config);
// `metrics` are formation_metrics' for the run.
std::vector<skein::HeadlineResult> formation_headline(const std::vector<skein::Metric>& metrics,
                                                      const FormationConfig& config);
skein::MetricTable formation_step_metrics(const skein::RunRecord& record,
                                          const FormationConfig& config);

}  // namespace unicycle
