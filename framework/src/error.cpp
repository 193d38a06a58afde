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

void invariant_failed(const char* condition, const char* file, int line, std::string_view message) {
  throw Error(std::string("internal error: ") + std::string(message) + " [" + condition + " at " +
              file + ":" + std::to_string(line) + "]");
}

}  // namespace skein
