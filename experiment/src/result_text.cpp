#include "skein/experiment/result_text.hpp"

#include <cmath>
#include <cstdio>

namespace skein {

namespace {

std::string printed(const char* format, int digits, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, digits, value);
  return buffer;
}

}  // namespace

std::string headline_value_text(const HeadlineResult& result) {
  if (std::isnan(result.value)) return result.if_null;
  const int digits = result.digits < 0 ? 0 : result.digits;
  std::string text = printed("%.*f", digits, result.value);
  // A value that rounds to zero reads as zero, not "-0.0".
  if (text.find_first_not_of("-0.") == std::string::npos && text.front() == '-') text.erase(0, 1);
  if (result.unit.empty()) return text;
  // A degree sign sits on its number; every other unit after a space.
  return text + (result.unit == "°" ? "" : " ") + result.unit;
}

std::string metric_value_text(double value) {
  if (std::isnan(value)) return "null";
  if (std::isinf(value)) return value > 0.0 ? "inf" : "-inf";
  if (value == 0.0) return "0";
  if (std::abs(value) >= 1e6 || (value == std::rint(value) && std::abs(value) < 1e15)) {
    return printed("%.*f", 0, value);
  }
  return printed("%.*g", 6, value);
}

}  // namespace skein
