#include "skein/framework/headline.hpp"

#include <cmath>

#include "skein/framework/error.hpp"
#include "skein/framework/run_record.hpp"

namespace skein {

std::vector<HeadlineResult> generic_headline(const RunRecord& record) {
  const SeparationSummary closest = min_separation(record);
  if (!std::isfinite(closest.min_distance_m)) return {};
  const double d = closest.min_distance_m;
  // Centimetres where the agents come within metres of each other; tenths, whole metres
  // further apart.
  const int digits = d < 10.0 ? 2 : d < 1000.0 ? 1 : 0;
  const auto name = [&](int agent) { return record.agents[static_cast<std::size_t>(agent)].name; };
  return {{.label = "closest approach of any two agents",
           .value = d,
           .unit = "m",
           .digits = digits,
           .note = name(closest.agent_a) + " and " + name(closest.agent_b) +
                   " at t = " + number_text(closest.time_s) + " s"}};
}

}  // namespace skein
