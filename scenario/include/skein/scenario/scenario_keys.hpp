#pragma once
// Scenario keys, read: read_keys() fills a settings struct whose `visit` declares its
// keys (skein/framework/key_rules.hpp) from a ScenarioNode. Errors name file:line, the
// key and what is valid; unknown keys are rejected listing the valid ones.
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "skein/framework/key_rules.hpp"
#include "skein/scenario/scenario_node.hpp"

namespace skein {

// How to read each value type a key may have. Non-template parts live in
// scenario_keys.cpp.
namespace keys_detail {

double read_real(const ScenarioNode& node, const KeyRules& rules);
long long read_integer(const ScenarioNode& node, const KeyRules& rules);
std::string read_string(const ScenarioNode& node, const KeyRules& rules);
std::vector<double> read_reals(const ScenarioNode& node, int count);
Interval read_interval(const ScenarioNode& node);
NameOrReal read_name_or_real(const ScenarioNode& node, const KeyRules& rules);
void check_entries(const ScenarioNode& list, const KeyRules& rules);

template <class T>
struct Reader;

template <>
struct Reader<double> {
  static double read(const ScenarioNode& n, const KeyRules& r) { return read_real(n, r); }
};
template <>
struct Reader<long long> {
  static long long read(const ScenarioNode& n, const KeyRules& r) { return read_integer(n, r); }
};
template <>
struct Reader<bool> {
  static bool read(const ScenarioNode& n, const KeyRules&) { return n.as_bool(); }
};
template <>
struct Reader<std::string> {
  static std::string read(const ScenarioNode& n, const KeyRules& r) { return read_string(n, r); }
};
template <std::size_t N>
struct Reader<std::array<double, N>> {
  static std::array<double, N> read(const ScenarioNode& n, const KeyRules&) {
    const auto values = read_reals(n, static_cast<int>(N));
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = values[i];
    return out;
  }
};
template <std::size_t N>
struct Reader<std::vector<std::array<double, N>>> {
  static std::vector<std::array<double, N>> read(const ScenarioNode& n, const KeyRules& r) {
    std::vector<std::array<double, N>> out;
    for (const auto& item : n.items()) out.push_back(Reader<std::array<double, N>>::read(item, r));
    return out;
  }
};
template <>
struct Reader<Interval> {
  static Interval read(const ScenarioNode& n, const KeyRules&) { return read_interval(n); }
};
template <>
struct Reader<NameOrReal> {
  static NameOrReal read(const ScenarioNode& n, const KeyRules& r) {
    return read_name_or_real(n, r);
  }
};

}  // namespace keys_detail

template <class Keys>
void read_keys(const ScenarioNode& node, Keys& keys);

// Fills the fields of one map level from `node`; read_keys() drives it.
class ScenarioKeyReader {
 public:
  explicit ScenarioKeyReader(const ScenarioNode& node) : node_(node) {}

  template <class T>
  void operator()(std::string_view name, T& field, std::string_view,
                  const KeyRules& rules = KeyRules::none()) {
    const auto value = node_.find(name);
    if (!value) {
      if (rules.required) (void)node_[name];  // throws: missing required key
      return;
    }
    if constexpr (keys_detail::IsOptional<T>::value) {
      field = keys_detail::Reader<typename T::value_type>::read(*value, rules);
    } else {
      field = keys_detail::Reader<T>::read(*value, rules);
    }
  }

  // A nested map: a struct (absent: its defaults) or a std::optional of one.
  template <class S>
  void map(std::string_view name, S& section, std::string_view,
           const KeyRules& rules = KeyRules::none()) {
    const auto value = rules.required ? std::optional<ScenarioNode>(node_[name]) : node_.find(name);
    if (!value) return;
    if constexpr (keys_detail::IsOptional<S>::value) {
      typename S::value_type filled;
      read_keys(*value, filled);
      section = std::move(filled);
    } else {
      read_keys(*value, section);
    }
  }

  // A list of maps, each entry read with the same keys, starting from `prototype`.
  template <class E>
  void list(std::string_view name, E& entries, std::string_view meaning,
            const KeyRules& rules = KeyRules::none()) {
    list(name, entries, meaning, rules, entry_type_t<E>{});
  }
  template <class E, class P>
  void list(std::string_view name, E& entries, std::string_view, const KeyRules& rules,
            const P& prototype) {
    const auto value = rules.required ? std::optional<ScenarioNode>(node_[name]) : node_.find(name);
    if (!value) return;
    keys_detail::check_entries(*value, rules);
    std::vector<P> filled;
    for (std::size_t i = 0; i < value->size(); ++i) {
      P entry = prototype;
      read_keys(value->at(i), entry);
      filled.push_back(std::move(entry));
    }
    entries = std::move(filled);
  }

 private:
  template <class E>
  struct EntryType {
    using type = typename E::value_type;
  };
  template <class E>
  struct EntryType<std::optional<E>> {
    using type = typename E::value_type;
  };
  template <class E>
  using entry_type_t = typename EntryType<E>::type;

  const ScenarioNode& node_;
};

// Fills `keys` from the map `node`: first rejects any key the struct does not declare
// (listing the valid ones), then reads each declared key present; absent ones keep the
// struct's values.
template <class Keys>
void read_keys(const ScenarioNode& node, Keys& keys) {
  keys_detail::NameCollector names;
  keys.visit(names);
  node.expect_only(names.names());
  ScenarioKeyReader reader(node);
  keys.visit(reader);
}

template <class Keys>
Keys read_keys(const ScenarioNode& node) {
  Keys keys;
  read_keys(node, keys);
  return keys;
}

}  // namespace skein
