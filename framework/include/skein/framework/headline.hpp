#pragma once
// A run's headline: the few results a person reads first, in plain words with units and
// rounded to what they mean, supplied by the problem plugin for the run it just did
// (ProblemInstance::headline). The run's summary and report.html lead with it; the full
// metrics follow, exact in summary.json. (Not HeadlineMetric, published_figures.hpp: the
// columns of a comparison of solvers.)
#include <limits>
#include <string>
#include <vector>

namespace skein {

struct RunRecord;

struct HeadlineResult {
  // Read before the value, in plain words: "formation stable at", "closest airborne pair".
  std::string label{};
  // In `unit`. NaN: not reached, read as `if_null` instead of a number.
  double value = std::numeric_limits<double>::quiet_NaN();
  // "s", "m", "°"; empty for a count.
  std::string unit{};
  // Decimals shown: 1 for times (0.1 s), 0 for distances of kilometres.
  int digits = 1;
  // What a NaN value reads as: "never", "not reached in the run's 85 s, 815 m to go".
  std::string if_null = "never";
  // A short explanation read after the value, with its own numbers rounded:
  // "every wing within 5 m of its slot for 5 s". Empty: none.
  std::string note{};
  // The metric it reports, as summary.json's "metrics" names it; empty when it reports
  // none of them (the framework's closest approach of any two agents).
  std::string metric{};
};

// The headline of a plugin that supplies none: the closest approach of any two agents
// over the run (none with fewer than two agents).
std::vector<HeadlineResult> generic_headline(const RunRecord& record);

}  // namespace skein
