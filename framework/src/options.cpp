#include "skein/framework/optimization/options.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include "skein/framework/error.hpp"

namespace skein {

std::string format_option_value(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}
std::string format_option_value(long long value) { return std::to_string(value); }
std::string format_option_value(bool value) { return value ? "true" : "false"; }

OptionReader::OptionReader(const OptionMap& values, std::string owner)
    : values_(values), owner_(std::move(owner)) {}

const std::string* OptionReader::take(std::string_view name) {
  known_.emplace_back(name);
  const auto it = values_.find(name);
  return it == values_.end() ? nullptr : &it->second;
}

void OptionReader::bad_value(std::string_view name, const std::string& text,
                             std::string_view expected) const {
  throw InputError("option '" + std::string(name) + "' of " + owner_ + ": expected " +
                   std::string(expected) + ", got " + quote_input(text));
}

namespace {
template <class Integer>
bool parse_integer(const std::string& text, Integer& out) {
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, out);
  return result.ec == std::errc() && result.ptr == end;
}
}  // namespace

void OptionReader::operator()(std::string_view name, int& field, std::string_view) {
  if (const auto* text = take(name)) {
    if (!parse_integer(*text, field)) bad_value(name, *text, "an integer");
  }
}

void OptionReader::operator()(std::string_view name, long long& field, std::string_view) {
  if (const auto* text = take(name)) {
    if (!parse_integer(*text, field)) bad_value(name, *text, "an integer");
  }
}

void OptionReader::operator()(std::string_view name, double& field, std::string_view) {
  if (const auto* text = take(name)) {
    if (*text == "inf" || *text == "+inf") {
      field = std::numeric_limits<double>::infinity();
    } else if (*text == "-inf") {
      field = -std::numeric_limits<double>::infinity();
    } else {
      const char* end = text->data() + text->size();
      const auto result = std::from_chars(text->data(), end, field);
      if (result.ec != std::errc() || result.ptr != end || !std::isfinite(field)) {
        bad_value(name, *text, "a real number");
      }
    }
  }
}

void OptionReader::operator()(std::string_view name, bool& field, std::string_view) {
  if (const auto* text = take(name)) {
    if (*text == "true" || *text == "1" || *text == "yes") {
      field = true;
    } else if (*text == "false" || *text == "0" || *text == "no") {
      field = false;
    } else {
      bad_value(name, *text, "true or false");
    }
  }
}

void OptionReader::operator()(std::string_view name, std::string& field, std::string_view) {
  if (const auto* text = take(name)) field = *text;
}

void OptionReader::finish() const {
  for (const auto& [key, value] : values_) {
    bool claimed = false;
    for (const auto& name : known_) claimed = claimed || name == key;
    if (!claimed) {
      throw InputError("unknown option " + quote_input(key) + " for " + owner_ +
                       "; valid options: " + join(known_));
    }
  }
}

void OptionDescriber::operator()(std::string_view name, const int& field,
                                 std::string_view description) {
  infos_.push_back({std::string(name), "int", std::to_string(field), std::string(description)});
}
void OptionDescriber::operator()(std::string_view name, const long long& field,
                                 std::string_view description) {
  infos_.push_back(
      {std::string(name), "int", format_option_value(field), std::string(description)});
}
void OptionDescriber::operator()(std::string_view name, const double& field,
                                 std::string_view description) {
  infos_.push_back(
      {std::string(name), "real", format_option_value(field), std::string(description)});
}
void OptionDescriber::operator()(std::string_view name, const bool& field,
                                 std::string_view description) {
  infos_.push_back(
      {std::string(name), "bool", format_option_value(field), std::string(description)});
}
void OptionDescriber::operator()(std::string_view name, const std::string& field,
                                 std::string_view description) {
  infos_.push_back({std::string(name), "string", field, std::string(description)});
}

namespace {
// A value for a message: as it is when short and printable, else quote_input's form.
std::string printable(std::string_view text) {
  const std::string quoted = quote_input(text);
  return quoted == "'" + std::string(text) + "'" ? std::string(text) : quoted;
}
}  // namespace

void reject_option(std::string_view owner, std::string_view name, std::string_view requirement,
                   std::string_view got) {
  throw InputError("option '" + std::string(name) + "' of " + std::string(owner) + " must be " +
                   std::string(requirement) + " (got " + printable(got) + ")");
}

}  // namespace skein
