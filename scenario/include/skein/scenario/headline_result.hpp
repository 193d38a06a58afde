#pragma once
// One result of a run's headline, in plain words with its unit and rounding: what a
// run's summary and report.html lead with (skein/experiment/headline.hpp says where the
// results come from). Plain data, carried by the run's outcome.
#include <limits>
#include <string>

namespace skein {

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

}  // namespace skein
