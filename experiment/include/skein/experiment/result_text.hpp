#pragma once
// How a run's results read to a person, in the run's summary and report.html: a headline
// result (headline.hpp) with its unit or, where undefined, its words; a metric's value
// rounded for reading. summary.json keeps every value exact.
#include <string>

#include "skein/experiment/headline.hpp"

namespace skein {

// "30.6 s", "1026 m", "0.0°"; NaN: the result's `if_null` ("never in the run's 85 s").
std::string headline_value_text(const HeadlineResult& result);

// Six significant digits, integers in full, no exponent above a million: "424.264",
// "31.9" (not 31.900000000000002), "12", "2345678"; "null" where undefined (NaN, as
// summary.json writes it), "inf" and "-inf".
std::string metric_value_text(double value);

}  // namespace skein
