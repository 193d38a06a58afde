#pragma once
// Key rules, declared once: a settings struct (a plugin's `problem:` keys, the faults,
// the safety scheme) lists each key once in a `visit`, with its valid values and
// meaning. This header holds what that list is made of (KeyRules, KeyRange) and what
// needs no file to read it: describe_keys() lists every key, nested ones included, for
// `skein plugins` and the docs. Reading the keys from a scenario file is the scenario
// layer's (skein/scenario/scenario_keys.hpp: read_keys), so the core knows no YAML.
//
//   struct OrbitKeys {
//     std::array<double, 2> centre_m{0.0, 0.0};
//     double radius_m = 100.0;
//     std::string direction = "ccw";
//     template <class V> void visit(V& v) {
//       v("centre_m", centre_m, "[x, y] of the circle, m");
//       v("radius_m", radius_m, "R of the circle", KeyRules::positive());
//       v("direction", direction, "sense of travel", KeyRules::one_of({"ccw", "cw"}));
//     }
//   };
//   struct Keys {
//     OrbitKeys orbit;                       // a map; absent: its defaults
//     std::optional<MissionKeys> mission;    // a map; absent: nullopt
//     std::vector<AgentKeys> agents;         // a list; each entry's keys declared once
//     template <class V> void visit(V& v) {
//       v.map("orbit", orbit, "the assembly circle");
//       v.map("mission", mission, "take-off and assembly");
//       v.list("agents", agents, "one per agent", KeyRules::entries(1, "agent").as_required());
//     }
//   };
//
// A field's default is its initial value. A std::optional field has none: absent, it
// stays empty, and `default_text` says what applies then. Unit in the key's name (_m,
// _mps, _deg). Checks that relate several keys stay with the plugin, which reads them
// from the filled struct and reports them at the scenario node of the key concerned.
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace skein {

// One key as `skein plugins` lists it.
struct ScenarioKey {
  std::string key;            // under problem:, dotted for nested keys; "vehicles[].name" for a
                              // key of each entry of a list
  std::string meaning;        // unit in the key's name
  std::string type;           // "real", "integer", "bool", "string", "[2 reals]", "map", "list"...
  std::string default_value;  // "required", or "" for a map or list
  std::string valid;          // "> 0", "in (0, 1)", "ccw, cw"; "" when anything of the type is
};

// The reals (or integers) a key accepts: an interval, each end open or closed.
struct KeyRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  std::string text;  // how messages write it, when not from the numbers ("(0, pi)")

  static KeyRange positive() {
    return make(0.0, std::numeric_limits<double>::infinity(), true, false);
  }
  static KeyRange nonnegative() {
    return make(0.0, std::numeric_limits<double>::infinity(), false, false);
  }
  static KeyRange closed(double lo, double hi) { return make(lo, hi, false, false); }
  // (lo, hi]: open below, closed above.
  static KeyRange above_to(double lo, double hi) { return make(lo, hi, true, false); }
  static KeyRange open(double lo, double hi, std::string text = "") {
    KeyRange range = make(lo, hi, true, true);
    range.text = std::move(text);
    return range;
  }

  bool unbounded() const;
  bool contains(double value) const;
  // "> 0", ">= 0", "in [1, 1000]", "in (0, 180]".
  std::string describe() const;

 private:
  static KeyRange make(double lo, double hi, bool lo_open, bool hi_open) {
    KeyRange range;
    range.min = lo;
    range.max = hi;
    range.min_open = lo_open;
    range.max_open = hi_open;
    return range;
  }
};

// What a key accepts beyond its type, and how messages name it. Built from the
// shorthands and chained: KeyRules::one_of({"a", "b"}).with_noun("shape").
struct KeyRules {
  KeyRange range;                    // reals and integers
  std::vector<std::string> choices;  // strings: the valid values; NameOrReal: the names
  std::string noun;                  // "unknown <noun> 'x'"; default: the key's own name
  bool required = false;
  std::string default_text;          // an optional field's default, in words
  std::size_t min_entries = 0;       // lists
  std::string entry_noun = "entry";  // lists: "needs at least one <entry_noun>"

  // No rules: a default argument that makes no temporary (GCC 12 warns about those).
  static const KeyRules& none() {
    static const KeyRules rules;
    return rules;
  }
  static KeyRules in(KeyRange range) { return KeyRules().with_range(std::move(range)); }
  static KeyRules positive() { return in(KeyRange::positive()); }
  static KeyRules nonnegative() { return in(KeyRange::nonnegative()); }
  static KeyRules one_of(std::vector<std::string> choices) {
    return KeyRules().with_choices(std::move(choices));
  }
  static KeyRules required_key() { return KeyRules().as_required(); }
  static KeyRules defaults_to(std::string text) { return KeyRules().with_default(std::move(text)); }
  static KeyRules entries(std::size_t min, std::string noun) {
    KeyRules rules;
    rules.min_entries = min;
    rules.entry_noun = std::move(noun);
    return rules;
  }

  KeyRules with_range(KeyRange value) const {
    KeyRules out = *this;
    out.range = std::move(value);
    return out;
  }
  KeyRules with_choices(std::vector<std::string> value) const {
    KeyRules out = *this;
    out.choices = std::move(value);
    return out;
  }
  KeyRules with_noun(std::string value) const {
    KeyRules out = *this;
    out.noun = std::move(value);
    return out;
  }
  KeyRules with_default(std::string value) const {
    KeyRules out = *this;
    out.default_text = std::move(value);
    return out;
  }
  KeyRules as_required() const {
    KeyRules out = *this;
    out.required = true;
    return out;
  }
};

// A [min, max] pair with min <= max.
struct Interval {
  double min = 0.0;
  double max = 0.0;
};

// One of a few names, or a real number in a range: `lambda: adaptive` or `lambda: 0.5`.
struct NameOrReal {
  std::string name;              // set when a name was given
  std::optional<double> number;  // set when a number was given
};

// How a key's value type is written and named in `skein plugins`; how it is read is the
// scenario layer's (keys_detail::Reader, skein/scenario/scenario_keys.hpp). Non-template
// parts live in key_rules.cpp.
namespace keys_detail {

std::string reals_text(const double* values, std::size_t count);
std::string valid_text(const KeyRules& rules, bool numeric);

template <class T>
struct Value;

template <>
struct Value<double> {
  static std::string text(double v);
  static std::string type() { return "real"; }
  static constexpr bool numeric = true;
};
template <>
struct Value<long long> {
  static std::string text(long long v) { return std::to_string(v); }
  static std::string type() { return "integer"; }
  static constexpr bool numeric = true;
};
template <>
struct Value<bool> {
  static std::string text(bool v) { return v ? "true" : "false"; }
  static std::string type() { return "bool"; }
  static constexpr bool numeric = false;
};
template <>
struct Value<std::string> {
  static std::string text(const std::string& v) { return v; }
  static std::string type() { return "string"; }
  static constexpr bool numeric = false;
};
template <std::size_t N>
struct Value<std::array<double, N>> {
  static std::string text(const std::array<double, N>& v) { return reals_text(v.data(), N); }
  static std::string type() { return "[" + std::to_string(N) + " reals]"; }
  static constexpr bool numeric = false;
};
template <std::size_t N>
struct Value<std::vector<std::array<double, N>>> {
  static std::string text(const std::vector<std::array<double, N>>& v) {
    std::string out = "[";
    for (const auto& item : v) out += (out.size() > 1 ? ", " : "") + reals_text(item.data(), N);
    return out + "]";
  }
  static std::string type() { return "list of [" + std::to_string(N) + " reals]"; }
  static constexpr bool numeric = false;
};
template <>
struct Value<Interval> {
  static std::string text(const Interval& v);
  static std::string type() { return "[min, max]"; }
  static constexpr bool numeric = false;
};
template <>
struct Value<NameOrReal> {
  static std::string text(const NameOrReal& v);
  static std::string type() { return "name or real"; }
  static constexpr bool numeric = true;
};

template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

// Collects the names a struct's visit declares at one level.
class NameCollector {
 public:
  template <class T>
  void operator()(std::string_view name, T&, std::string_view, const KeyRules& = KeyRules::none()) {
    names_.emplace_back(name);
  }
  template <class S>
  void map(std::string_view name, S&, std::string_view, const KeyRules& = KeyRules::none()) {
    names_.emplace_back(name);
  }
  template <class E>
  void list(std::string_view name, E&, std::string_view, const KeyRules& = KeyRules::none()) {
    names_.emplace_back(name);
  }
  template <class E, class P>
  void list(std::string_view name, E&, std::string_view, const KeyRules&, const P&) {
    names_.emplace_back(name);
  }
  const std::vector<std::string>& names() const { return names_; }

 private:
  std::vector<std::string> names_;
};

}  // namespace keys_detail

// Lists every key of a struct, nested maps and list entries included.
class ScenarioKeyDescriber {
 public:
  explicit ScenarioKeyDescriber(std::string prefix = "") : prefix_(std::move(prefix)) {}

  template <class T>
  void operator()(std::string_view name, T& field, std::string_view meaning,
                  const KeyRules& rules = KeyRules::none()) {
    using Plain = typename std::conditional_t<keys_detail::IsOptional<T>::value, T,
                                              std::optional<T>>::value_type;
    std::string default_value;
    if (rules.required) {
      default_value = "required";
    } else if constexpr (keys_detail::IsOptional<T>::value) {
      default_value = field ? keys_detail::Value<Plain>::text(*field)
                            : (rules.default_text.empty() ? "none" : rules.default_text);
    } else {
      default_value = keys_detail::Value<Plain>::text(field);
    }
    keys_.push_back({prefix_ + std::string(name), std::string(meaning),
                     keys_detail::Value<Plain>::type(), default_value,
                     keys_detail::valid_text(rules, keys_detail::Value<Plain>::numeric)});
  }

  template <class S>
  void map(std::string_view name, S& section, std::string_view meaning,
           const KeyRules& rules = KeyRules::none()) {
    add_section(name, "map", meaning, rules);
    ScenarioKeyDescriber inner(prefix_ + std::string(name) + ".");
    if constexpr (keys_detail::IsOptional<S>::value) {
      // Copied, not value_or(T{}): GCC 12 takes the temporary's strings for uninitialised.
      typename S::value_type sample;
      if (section) sample = *section;
      sample.visit(inner);
    } else {
      section.visit(inner);
    }
    append(inner);
  }

  template <class E>
  void list(std::string_view name, E& entries, std::string_view meaning,
            const KeyRules& rules = KeyRules::none()) {
    using Entries =
        std::conditional_t<keys_detail::IsOptional<E>::value, typename E::value_type, E>;
    list(name, entries, meaning, rules, typename Entries::value_type{});
  }
  template <class E, class P>
  void list(std::string_view name, E&, std::string_view meaning, const KeyRules& rules,
            const P& prototype) {
    add_section(name, "list", meaning, rules);
    ScenarioKeyDescriber inner(prefix_ + std::string(name) + "[].");
    P sample = prototype;
    sample.visit(inner);
    append(inner);
  }

  const std::vector<ScenarioKey>& keys() const { return keys_; }

 private:
  void add_section(std::string_view name, const char* type, std::string_view meaning,
                   const KeyRules& rules);
  void append(const ScenarioKeyDescriber& inner);

  std::string prefix_;
  std::vector<ScenarioKey> keys_;
};

template <class Keys>
std::vector<ScenarioKey> describe_keys() {
  Keys keys;
  ScenarioKeyDescriber describer;
  keys.visit(describer);
  return describer.keys();
}

}  // namespace skein
