#pragma once
// The paper's published figures (formation/data/paper-results.json, compiled in), in
// the shape a comparison prints beside its own: Fig. 9b's iterations to best, Fig. 11's
// time to a summed error below 30 m, and Table 7's computation times by fleet size.
#include "skein/experiment/published_figures.hpp"

namespace skein::formation {

PublishedFigures paper_figures(int agent_count);
std::vector<HeadlineMetric> formation_headline_metrics();

}  // namespace skein::formation
