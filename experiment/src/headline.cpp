#include "skein/experiment/headline.hpp"
#include "skein/experiment/published_figures.hpp"

#include <cmath>

#include "skein/framework/error.hpp"
#include "skein/framework/loop/run_record.hpp"

namespace skein {

HeadlineSource::~HeadlineSource() = default;
PublishedFiguresSource::~PublishedFiguresSource() = default;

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

std::vector<HeadlineResult> run_headline(const ProblemInstance& instance, const RunRecord& record,
                                         const std::vector<Metric>& metrics) {
  if (const auto* source = dynamic_cast<const HeadlineSource*>(&instance)) {
    auto headline = source->headline(record, metrics);
    if (!headline.empty()) return headline;
  }
  return generic_headline(record);
}

}  // namespace skein
