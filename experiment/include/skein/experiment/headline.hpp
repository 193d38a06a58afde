#pragma once
// A run's headline: the few results a person reads first, in plain words with units and
// rounded to what they mean. The run's summary and report.html lead with it; the full
// metrics follow, exact in summary.json. (Not HeadlineMetric, published_figures.hpp: the
// columns of a comparison of solvers.)
//
// A problem supplies its own by having its ProblemInstance also derive from
// HeadlineSource, an optional interface of the experiment layer: the core and the
// scenario layer know nothing of how a run is reported.
#include <vector>

#include "skein/scenario/headline_result.hpp"
#include "skein/scenario/plugin.hpp"

namespace skein {

struct RunRecord;

class HeadlineSource {
 public:
  virtual ~HeadlineSource();
  // The results read from the run and its `metrics` (the instance's, computed once). A
  // plugin that supplies a headline supplies all of it, its own separation included;
  // empty: the run leads with generic_headline.
  virtual std::vector<HeadlineResult> headline(const RunRecord& record,
                                               const std::vector<Metric>& metrics) const = 0;
};

// The headline of a plugin that supplies none: the closest approach of any two agents
// over the run (none with fewer than two agents).
std::vector<HeadlineResult> generic_headline(const RunRecord& record);

// The run's headline: `instance`'s own, where it is a HeadlineSource and gives one, or
// else generic_headline.
std::vector<HeadlineResult> run_headline(const ProblemInstance& instance, const RunRecord& record,
                                         const std::vector<Metric>& metrics);

}  // namespace skein
