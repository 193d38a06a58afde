#pragma once
// What a problem plugin tells a comparison of solvers about itself: the metrics worth a
// column of their own, and the figures published for the problem (a paper's tables),
// printed beside the measured ones. A problem plugin supplies them by also deriving
// from PublishedFiguresSource, an optional interface: the core and the scenario layer
// need nothing of the tooling that prints them (compare.md).
#include <map>
#include <string>
#include <vector>

namespace skein {

// A plugin metric shown as a column of a comparison's table.
struct HeadlineMetric {
  std::string metric;   // as the plugin names it: "formation_time_s"
  std::string heading;  // column heading, with unit: "formed at (s)"
  int digits = 1;       // decimals shown
};

// A published claim that `solver` reaches its best in fewer iterations than `baseline`
// (a warm start against a cold one), set beside the measured reduction.
struct PublishedIterationClaim {
  std::string solver;
  std::string baseline;
  std::string claim;  // as published: "16-30 %"
};

struct PublishedFigures {
  std::string heading;               // "The paper's figures"; empty: nothing published
  std::string source;                // citation, and where the figures are kept
  std::vector<std::string> columns;  // one per figure, with unit
  // solver (as skein names it) -> one text per column, as published ("~200", ">= 14")
  std::map<std::string, std::vector<std::string>> by_solver;
  std::vector<std::string> notes;  // printed under the table, one paragraph each
  std::vector<PublishedIterationClaim> iteration_claims;
};

class PublishedFiguresSource {
 public:
  virtual ~PublishedFiguresSource();
  // The metrics that get a column of their own in a comparison of solvers.
  virtual std::vector<HeadlineMetric> headline_metrics() const = 0;
  // What was published for a fleet of `agent_count`; a heading left empty: nothing.
  virtual PublishedFigures published_figures(int agent_count) const = 0;
};

}  // namespace skein
