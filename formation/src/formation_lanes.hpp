#pragma once
// The formation's lane kernels (formation_lanes.cpp), dispatched at run time to the
// machine's Highway target. Each works on a LaneBlock of lane_count() candidates and
// returns false, leaving the scalar path to do the work, if the block has another width.
#include <span>

#include "skein/formation/fixed_wing.hpp"
#include "skein/framework/mpc/cost_term.hpp"

namespace skein::formation::lane_kernels {

// FixedWing::advance, block.steps times from `start` (6 states) in every lane.
bool roll_out_fixed_wing(const double* start, const VehicleLimits& limits, double dt_s,
                         const LaneBlock& block);

// sum over q in [first, end) of the squared distance from the position (states 0..2) at
// q to slots_m's column q (3 x (N + 1), column-major).
bool slot_distances(const LaneBlock& block, const double* slots_m, int first, int end,
                    double* values);

// HeadingTerm: sum over q = 0 .. N-1 of wrap(heading - bearing to the destination)^2.
bool heading_errors(const LaneBlock& block, double east_m, double north_m, double* values);

}  // namespace skein::formation::lane_kernels
