#include "skein/scenario/scenario_keys.hpp"

#include "skein/framework/error.hpp"

namespace skein {

namespace keys_detail {

namespace {

[[noreturn]] void out_of_range(const ScenarioNode& node, const KeyRange& range) {
  node.fail("must be " + range.describe() + " (got " + printable_input(node.as_string()) + ")");
}

// The name a message gives the key's values: "unknown direction 'up'".
std::string noun_of(const ScenarioNode& node, const KeyRules& rules) {
  if (!rules.noun.empty()) return rules.noun;
  const std::string& path = node.path();
  const auto dot = path.find_last_of('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

bool is_choice(const std::string& text, const KeyRules& rules) {
  for (const auto& choice : rules.choices) {
    if (choice == text) return true;
  }
  return false;
}

}  // namespace

double read_real(const ScenarioNode& node, const KeyRules& rules) {
  const double value = node.as_double();
  if (!rules.range.contains(value)) out_of_range(node, rules.range);
  return value;
}

long long read_integer(const ScenarioNode& node, const KeyRules& rules) {
  const long long value = node.as_int();
  if (!rules.range.contains(static_cast<double>(value))) out_of_range(node, rules.range);
  return value;
}

std::string read_string(const ScenarioNode& node, const KeyRules& rules) {
  std::string text = node.as_string();
  if (!rules.choices.empty() && !is_choice(text, rules)) {
    node.fail("unknown " + noun_of(node, rules) + " " + quote_input(text) +
              "; valid: " + join(rules.choices));
  }
  return text;
}

std::vector<double> read_reals(const ScenarioNode& node, int count) {
  return node.as_doubles(count);
}

Interval read_interval(const ScenarioNode& node) {
  const auto values = node.as_doubles(2);
  if (values[0] > values[1]) node.fail("expected [min, max] with min <= max");
  return {values[0], values[1]};
}

NameOrReal read_name_or_real(const ScenarioNode& node, const KeyRules& rules) {
  const std::string text = node.as_string();
  if (is_choice(text, rules)) return {text, std::nullopt};
  double value = 0.0;
  try {
    value = node.as_double();
  } catch (const InputError&) {
    std::vector<std::string> names;
    for (const auto& choice : rules.choices) names.push_back("'" + choice + "'");
    node.fail("expected " + join(names, " or ") + " or a real number " + rules.range.describe() +
              ", got " + quote_input(text));
  }
  if (!rules.range.contains(value)) out_of_range(node, rules.range);
  return {"", value};
}

void check_entries(const ScenarioNode& list, const KeyRules& rules) {
  const std::size_t size = list.size();  // throws unless a list
  if (size >= rules.min_entries) return;
  list.fail("needs at least " + (rules.min_entries == 1 ? "one " + rules.entry_noun
                                                        : std::to_string(rules.min_entries) + " " +
                                                              rules.entry_noun + "s"));
}

}  // namespace keys_detail

}  // namespace skein
