#pragma once
// ScenarioNode: one node of a YAML scenario document, with the context that makes an
// error useful. Every accessor that can fail throws InputError naming the file, the
// line, the dotted key and what would be valid:
//
//   scenarios/x.yaml:12: key 'horizon.steps': expected an integer, got 'five'
//
// It wraps yaml-cpp so that yaml-cpp stays out of skein's public headers.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "skein/framework/error.hpp"

namespace skein {

class ScenarioNode {
 public:
  // Throws InputError for an unreadable file or a YAML syntax error (with its line).
  static ScenarioNode parse_file(const std::filesystem::path& file);
  static ScenarioNode parse_text(const std::string& text, const std::string& source_name);

  bool is_map() const;
  bool is_sequence() const;
  bool is_scalar() const;

  // Map access. operator[] requires the key; find() does not.
  bool has(std::string_view key) const;
  ScenarioNode operator[](std::string_view key) const;
  std::optional<ScenarioNode> find(std::string_view key) const;
  std::vector<std::string> keys() const;  // in file order
  // Rejects any key not in `allowed`, listing the allowed ones.
  void expect_only(const std::vector<std::string>& allowed) const;

  // Sequence access.
  std::size_t size() const;
  ScenarioNode at(std::size_t index) const;
  std::vector<ScenarioNode> items() const;

  // Scalars.
  std::string as_string() const;
  double as_double() const;  // finite
  long long as_int() const;
  std::uint64_t as_uint64() const;
  bool as_bool() const;
  // A list of reals; `expected_size` >= 0 requires exactly that many.
  std::vector<double> as_doubles(int expected_size = -1) const;

  // Shorthands for optional keys with defaults.
  double get_double(std::string_view key, double fallback) const;
  long long get_int(std::string_view key, long long fallback) const;
  bool get_bool(std::string_view key, bool fallback) const;
  std::string get_string(std::string_view key, const std::string& fallback) const;

  // Typed checks that name the key on failure.
  double positive_double(std::string_view key, std::optional<double> fallback = {}) const;
  double nonnegative_double(std::string_view key, std::optional<double> fallback = {}) const;
  double nonnegative_double_value() const;  // this node itself

  // "file.yaml:12: key 'horizon.steps'" (line 1-based); values set from the command
  // line say so instead of a line.
  std::string where() const;
  const std::string& path() const;    // dotted key path ("" for the root)
  const std::string& source() const;  // file name
  [[noreturn]] void fail(const std::string& what) const;

  // Overrides a value by dotted path ("solver.options.population"), creating maps on
  // the way; `value` is parsed as YAML so lists work ("[1, 2]"). A key followed by
  // [N] picks entry N of an existing list ("problem.vehicles[1].speed_mps"). Used by
  // --set; InputError for an empty key, a bad index or a value that is not YAML.
  void set_path(const std::string& dotted_path, const std::string& value);
  // One --set assignment, "key.path=value" (split at the first '='), as set_path.
  void apply_override(const std::string& assignment);

  // The document as YAML text.
  std::string dump() const;

  // Throws InputError for a duplicate key or a key that is not a single value, in any
  // map of the document (yaml-cpp would silently keep the first of two equal keys).
  void check_keys() const;

  struct Impl;

 private:
  explicit ScenarioNode(std::shared_ptr<Impl> impl);
  ScenarioNode child(std::string key_path, const void* yaml_node) const;
  std::shared_ptr<Impl> impl_;
};

}  // namespace skein
