#include "skein/framework/key_rules.hpp"

#include <cmath>

#include "skein/framework/error.hpp"

namespace skein {

bool KeyRange::unbounded() const { return std::isinf(min) && std::isinf(max) && text.empty(); }

bool KeyRange::contains(double value) const {
  const bool above = min_open ? value > min : value >= min;
  const bool below = max_open ? value < max : value <= max;
  return above && below;
}

std::string KeyRange::describe() const {
  if (!text.empty()) return "in " + text;
  if (std::isinf(max)) return (min_open ? "> " : ">= ") + number_text(min);
  if (std::isinf(min)) return (max_open ? "< " : "<= ") + number_text(max);
  return std::string("in ") + (min_open ? "(" : "[") + number_text(min) + ", " + number_text(max) +
         (max_open ? ")" : "]");
}

namespace keys_detail {

std::string reals_text(const double* values, std::size_t count) {
  std::string out = "[";
  for (std::size_t i = 0; i < count; ++i) out += (i ? ", " : "") + number_text(values[i]);
  return out + "]";
}

std::string valid_text(const KeyRules& rules, bool numeric) {
  std::string out;
  if (!rules.choices.empty()) out = join(rules.choices);
  if (numeric && !rules.range.unbounded()) {
    out += (out.empty() ? "" : ", or a real ") + rules.range.describe();
  }
  return out;
}

std::string Value<double>::text(double v) { return number_text(v); }

std::string Value<Interval>::text(const Interval& v) {
  const double values[2] = {v.min, v.max};
  return reals_text(values, 2);
}

std::string Value<NameOrReal>::text(const NameOrReal& v) {
  return v.number ? number_text(*v.number) : v.name;
}

}  // namespace keys_detail

void ScenarioKeyDescriber::add_section(std::string_view name, const char* type,
                                       std::string_view meaning, const KeyRules& rules) {
  std::string valid;
  if (rules.min_entries > 0) valid = "at least " + std::to_string(rules.min_entries);
  keys_.push_back({prefix_ + std::string(name), std::string(meaning), type,
                   rules.required ? "required" : rules.default_text, valid});
}

void ScenarioKeyDescriber::append(const ScenarioKeyDescriber& inner) {
  keys_.insert(keys_.end(), inner.keys_.begin(), inner.keys_.end());
}

}  // namespace skein
