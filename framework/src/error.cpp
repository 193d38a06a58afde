#include "skein/framework/error.hpp"

#include <cstdio>

namespace skein {

std::string join(const std::vector<std::string>& items, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += separator;
    out += items[i];
  }
  return out;
}

std::string number_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

std::string quoted_input(std::string_view text, std::size_t max_chars) {
  std::string out = "'";
  std::size_t shown = 0;
  for (const char c : text) {
    if (shown == max_chars) break;
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f) {
      out += c;
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", byte);
      out += escaped;
    }
    ++shown;
  }
  out += "'";
  if (text.size() > shown) out += " (cut; " + std::to_string(text.size()) + " characters in all)";
  return out;
}

void invariant_failed(const char* condition, const char* file, int line, std::string_view message) {
  throw Error(std::string("internal error: ") + std::string(message) + " [" + condition + " at " +
              file + ":" + std::to_string(line) + "]");
}

}  // namespace skein
