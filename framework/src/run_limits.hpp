#pragma once
// Run limits: what a DMPC loop checks before it allocates anything, so that a run that
// cannot finish is refused with a reason instead of failing hours in. Internal to the
// DMPC loop (dmpc_loop.cpp).
#include <string>
#include <vector>

#include "skein/framework/loop/agent.hpp"
#include "skein/framework/loop/dmpc_loop.hpp"

namespace skein {

// `numerator / denominator` as a whole number of base periods; throws InputError naming
// `what` when it is not one.
int whole_ratio(double numerator, double denominator, const std::string& what);

// The run's tick count (duration_s / base_period_s), after checking the settings that
// make it: throws InputError for a period or duration that is not positive and finite,
// negative threads, or more than max_tick_count ticks.
int checked_tick_count(const LoopSettings& settings);

// Throws InputError when a lower bound on what the run holds in memory at its end (the
// record of every tick, every agent's inbox and newest broadcast, one record per
// decision) exceeds the share
// of the machine's memory a run may take. An agent's inbox holds what it heard of its
// `neighbours[i]` senders: everyone else, or on a network with a reach those within it
// at the start.
void check_memory(const std::vector<Agent>& agents, const std::vector<double>& neighbours,
                  const std::vector<int>& ticks_per_decision, long long tick_count);

// "t = 12.5 s", for messages about a tick.
std::string at_time(int tick, double base_period_s);

}  // namespace skein
