#pragma once
// Number and field formatting shared by the files skein writes (private to the framework).
#include <charconv>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

namespace skein::text {

// Shortest text that reads back to the same double ("nan", "inf" as to_chars spells them).
inline std::string shortest(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

// A CSV text field (RFC 4180): quoted, its quotes doubled, only when it must be.
inline std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// A CSV number: empty where undefined (NaN).
inline std::string csv_number(double value) { return std::isnan(value) ? "" : shortest(value); }

// For tables people read: fixed digits, "n/a" where undefined.
inline std::string fixed(double value, int digits) {
  if (std::isnan(value)) return "n/a";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

}  // namespace skein::text
