#pragma once
// The problem type `unicycle`: ground robots (unicycle.hpp) holding a regular polygon
// around a reference point that moves at a constant velocity (formation_config.hpp),
// each planning with the cost of formation_cost.hpp and judged by the metrics of
// formation_metrics.hpp.
#include <memory>

#include <skein/scenario/plugin.hpp>

namespace unicycle {

std::shared_ptr<const skein::ProblemPlugin> make_formation_problem();

}  // namespace unicycle
