#include "skein/scenario/scenario_node.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include <yaml-cpp/yaml.h>

#include "skein/framework/error.hpp"
#include "utf8.hpp"

namespace skein {

struct ScenarioNode::Impl {
  YAML::Node node;
  std::shared_ptr<const std::string> source;
  std::string path;
  // Key paths set by set_path(): their marks point into the --set text, not the file.
  std::shared_ptr<std::vector<std::string>> overridden;

  bool from_command_line() const;
  // `seen` holds the start offsets of the maps and lists already checked: an alias
  // is the very node of its anchor (same mark), so each is walked once and an alias
  // bomb costs no more than its text.
  static void check_keys(const ScenarioNode& node, std::unordered_set<std::size_t>& seen);
};

ScenarioNode::ScenarioNode(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

ScenarioNode ScenarioNode::child(std::string key_path, const void* yaml_node) const {
  auto impl = std::make_shared<Impl>();
  impl->node = *static_cast<const YAML::Node*>(yaml_node);
  impl->source = impl_->source;
  impl->overridden = impl_->overridden;
  impl->path = std::move(key_path);
  return ScenarioNode(std::move(impl));
}

namespace {

// Key paths are names the user wrote, usually short; long enough for deep real ones.
constexpr std::size_t kMaxShownPath = 200;

// Where text stops being what a scenario can be: a byte that is not UTF-8, NUL or
// another control character YAML does not allow (tab, line feed and carriage return
// are fine). yaml-cpp would otherwise read binary files as odd scalars.
struct NotText {
  std::size_t line = 0;    // 1-based
  std::size_t column = 0;  // 1-based, in bytes
  unsigned char byte = 0;
};
std::optional<NotText> find_non_text(std::string_view text) {
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t at = 0; at < text.size();) {
    const text::Utf8Char c = text::decode_utf8(text, at);
    const bool control = c.length == 1 && ((c.code_point < 0x20 && c.code_point != '\t' &&
                                            c.code_point != '\n' && c.code_point != '\r') ||
                                           c.code_point == 0x7F);
    if (c.length == 0 || control) {
      return NotText{line, at - line_start + 1, static_cast<unsigned char>(text[at])};
    }
    if (text[at] == '\n') ++line, line_start = at + 1;
    at += c.length;
  }
  return std::nullopt;
}

std::string syntax_error(const std::string& source, const YAML::Exception& error) {
  std::string where = printable_input(source, kMaxShownPath);
  if (!error.mark.is_null()) where += ":" + std::to_string(error.mark.line + 1);
  return where + ": YAML syntax error: " + printable_input(error.msg, kMaxShownPath);
}

std::string describe_scalar(const YAML::Node& node) {
  if (node.IsScalar()) return quote_input(node.Scalar());
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

std::string join_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

}  // namespace

ScenarioNode ScenarioNode::parse_text(const std::string& text, const std::string& source_name) {
  auto impl = std::make_shared<Impl>();
  impl->source = std::make_shared<const std::string>(source_name);
  impl->overridden = std::make_shared<std::vector<std::string>>();
  if (const auto bad = find_non_text(text)) {
    throw InputError(printable_input(source_name, kMaxShownPath) + ":" + std::to_string(bad->line) +
                     ": not UTF-8 text: byte " + text::hex_byte(bad->byte) + " at column " +
                     std::to_string(bad->column) + "; a scenario is a YAML text file in UTF-8");
  }
  try {
    impl->node = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw InputError(syntax_error(source_name, error));
  }
  ScenarioNode root(std::move(impl));
  if (!root.is_map()) {
    throw InputError(printable_input(source_name, kMaxShownPath) +
                     ": a scenario must be a YAML map of keys");
  }
  root.check_keys();
  return root;
}

ScenarioNode ScenarioNode::parse_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw InputError(printable_input(file.string(), kMaxShownPath) +
                     ": cannot read the scenario file");
  }
  std::stringstream text;
  text << in.rdbuf();
  return parse_text(text.str(), file.string());
}

bool ScenarioNode::is_map() const { return impl_->node.IsMap(); }
bool ScenarioNode::is_sequence() const { return impl_->node.IsSequence(); }
bool ScenarioNode::is_scalar() const { return impl_->node.IsScalar(); }

const std::string& ScenarioNode::path() const { return impl_->path; }
const std::string& ScenarioNode::source() const { return *impl_->source; }

bool ScenarioNode::Impl::from_command_line() const {
  for (const auto& set_path : *overridden) {
    if (path.compare(0, set_path.size(), set_path) == 0 &&
        (path.size() == set_path.size() || path[set_path.size()] == '.' ||
         path[set_path.size()] == '[')) {
      return true;
    }
  }
  return false;
}

std::string ScenarioNode::where() const {
  const YAML::Mark mark = impl_->node.Mark();
  std::string out = printable_input(*impl_->source, kMaxShownPath);
  if (impl_->from_command_line()) {
    out += " (--set on the command line)";
  } else if (!mark.is_null()) {
    out += ":" + std::to_string(mark.line + 1);
  }
  if (!impl_->path.empty()) out += ": key '" + printable_input(impl_->path, kMaxShownPath) + "'";
  return out;
}

void ScenarioNode::fail(const std::string& what) const { throw InputError(where() + ": " + what); }

void ScenarioNode::Impl::check_keys(const ScenarioNode& node,
                                    std::unordered_set<std::size_t>& seen) {
  const YAML::Node& yaml = node.impl_->node;
  if (!yaml.IsMap() && !yaml.IsSequence()) return;
  const YAML::Mark mark = yaml.Mark();
  if (!mark.is_null() && !seen.insert(static_cast<std::size_t>(mark.pos)).second) return;
  const std::string& path = node.impl_->path;
  if (yaml.IsSequence()) {
    for (std::size_t i = 0; i < yaml.size(); ++i) {
      const YAML::Node item = yaml[i];
      check_keys(node.child(path + "[" + std::to_string(i) + "]", &item), seen);
    }
    return;
  }
  std::unordered_map<std::string, int> first_line;  // key -> its line (0-based; -1 unknown)
  for (const auto& entry : yaml) {
    if (!entry.first.IsScalar()) {
      node.child(path, &entry.first)
          .fail("a key must be a single name, got " + describe_scalar(entry.first));
    }
    const std::string& key = entry.first.Scalar();
    const ScenarioNode key_node = node.child(join_path(path, key), &entry.first);
    const int line = entry.first.Mark().is_null() ? -1 : entry.first.Mark().line;
    const auto [first, inserted] = first_line.emplace(key, line);
    if (!inserted) {
      if (key_node.impl_->from_command_line() || first->second < 0 || line < 0) {
        key_node.fail("duplicate key in the same map");
      }
      key_node.fail("duplicate key; first given at line " + std::to_string(first->second + 1));
    }
    check_keys(node.child(join_path(path, key), &entry.second), seen);
  }
}

void ScenarioNode::check_keys() const {
  std::unordered_set<std::size_t> seen;
  Impl::check_keys(*this, seen);
}

bool ScenarioNode::has(std::string_view key) const {
  if (!is_map()) return false;
  const YAML::Node& node = impl_->node;
  return static_cast<bool>(node[std::string(key)]);
}

std::optional<ScenarioNode> ScenarioNode::find(std::string_view key) const {
  if (!is_map()) fail("expected a map of keys, got " + describe_scalar(impl_->node));
  const YAML::Node& node = impl_->node;
  const YAML::Node value = node[std::string(key)];
  if (!value) return std::nullopt;
  return child(join_path(impl_->path, std::string(key)), &value);
}

ScenarioNode ScenarioNode::operator[](std::string_view key) const {
  auto value = find(key);
  if (!value) fail("missing required key " + quote_input(key));
  return *value;
}

std::vector<std::string> ScenarioNode::keys() const {
  if (!is_map()) fail("expected a map of keys, got " + describe_scalar(impl_->node));
  std::vector<std::string> out;
  for (const auto& entry : impl_->node) {
    if (!entry.first.IsScalar()) {
      child(impl_->path, &entry.first)
          .fail("a key must be a single name, got " + describe_scalar(entry.first));
    }
    out.push_back(entry.first.Scalar());
  }
  return out;
}

void ScenarioNode::expect_only(const std::vector<std::string>& allowed) const {
  if (!is_map()) fail("expected a map of keys, got " + describe_scalar(impl_->node));
  for (const auto& key : keys()) {
    bool known = false;
    for (const auto& name : allowed) known = known || name == key;
    if (!known) {
      const YAML::Node& node = impl_->node;
      YAML::Node key_node;
      for (const auto& entry : node) {
        if (entry.first.Scalar() == key) {
          key_node = entry.first;
          break;
        }
      }
      child(join_path(impl_->path, key), &key_node)
          .fail("unknown key; valid keys" + (impl_->path.empty() ? std::string() : " here") + ": " +
                join(allowed));
    }
  }
}

std::size_t ScenarioNode::size() const {
  if (!is_sequence()) fail("expected a list, got " + describe_scalar(impl_->node));
  return impl_->node.size();
}

ScenarioNode ScenarioNode::at(std::size_t index) const {
  if (index >= size()) fail("list has no entry " + std::to_string(index));
  const YAML::Node value = impl_->node[index];
  return child(impl_->path + "[" + std::to_string(index) + "]", &value);
}

std::vector<ScenarioNode> ScenarioNode::items() const {
  std::vector<ScenarioNode> out;
  for (std::size_t i = 0; i < size(); ++i) out.push_back(at(i));
  return out;
}

std::string ScenarioNode::as_string() const {
  if (!is_scalar()) fail("expected a single value, got " + describe_scalar(impl_->node));
  return impl_->node.Scalar();
}

namespace {

// YAML writes +5 as well as 5; std::from_chars takes no sign but '-'.
std::string_view without_plus(std::string_view text) {
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  return text;
}

bool names_infinity_or_nan(std::string_view text) {
  if (!text.empty() && (text[0] == '+' || text[0] == '-')) text.remove_prefix(1);
  if (!text.empty() && text[0] == '.') text.remove_prefix(1);
  std::string lower;
  for (const char c : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower == "inf" || lower == "infinity" || lower == "nan";
}

}  // namespace

double ScenarioNode::as_double() const {
  const std::string text = as_string();
  const std::string_view number = without_plus(text);
  double value = 0.0;
  const char* end = number.data() + number.size();
  const auto result = std::from_chars(number.data(), end, value);
  if (result.ec == std::errc::result_out_of_range && result.ptr == end) {
    fail("out of range for a real number (got " + quote_input(text) +
         "); magnitudes must be below about 1.8e308 and, unless 0, above about 4.9e-324");
  }
  if (names_infinity_or_nan(text) ||
      (result.ec == std::errc() && result.ptr == end && !std::isfinite(value))) {
    fail("expected a finite real number, got " + quote_input(text));
  }
  if (result.ec != std::errc() || result.ptr != end) {
    fail("expected a real number, got " + quote_input(text));
  }
  return value;
}

long long ScenarioNode::as_int() const {
  const std::string text = as_string();
  const std::string_view number = without_plus(text);
  long long value = 0;
  const char* end = number.data() + number.size();
  const auto result = std::from_chars(number.data(), end, value);
  if (result.ec == std::errc::result_out_of_range && result.ptr == end) {
    fail("out of range for an integer (got " + quote_input(text) + "); integers must be in [" +
         std::to_string(std::numeric_limits<long long>::min()) + ", " +
         std::to_string(std::numeric_limits<long long>::max()) + "]");
  }
  if (result.ec != std::errc() || result.ptr != end) {
    fail("expected an integer, got " + quote_input(text));
  }
  return value;
}

std::uint64_t ScenarioNode::as_uint64() const {
  const std::string text = as_string();
  const std::string_view number = without_plus(text);
  std::uint64_t value = 0;
  const char* end = number.data() + number.size();
  const auto result = std::from_chars(number.data(), end, value);
  if (result.ec == std::errc::result_out_of_range && result.ptr == end) {
    fail("out of range for a non-negative integer (got " + quote_input(text) +
         "); the largest is " + std::to_string(std::numeric_limits<std::uint64_t>::max()));
  }
  if (result.ec != std::errc() || result.ptr != end) {
    fail("expected a non-negative integer, got " + quote_input(text));
  }
  return value;
}

bool ScenarioNode::as_bool() const {
  const std::string text = as_string();
  if (text == "true" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "no" || text == "off") return false;
  fail("expected true or false, got " + quote_input(text));
}

std::vector<double> ScenarioNode::as_doubles(int expected_size) const {
  if (!is_sequence()) {
    fail("expected a list of " +
         (expected_size >= 0 ? std::to_string(expected_size) + " " : std::string()) +
         "numbers, got " + describe_scalar(impl_->node));
  }
  if (expected_size >= 0 && static_cast<int>(size()) != expected_size) {
    fail("expected a list of " + std::to_string(expected_size) + " numbers, got " +
         std::to_string(size()));
  }
  std::vector<double> out;
  for (const auto& item : items()) out.push_back(item.as_double());
  return out;
}

double ScenarioNode::get_double(std::string_view key, double fallback) const {
  const auto value = find(key);
  return value ? value->as_double() : fallback;
}
long long ScenarioNode::get_int(std::string_view key, long long fallback) const {
  const auto value = find(key);
  return value ? value->as_int() : fallback;
}
bool ScenarioNode::get_bool(std::string_view key, bool fallback) const {
  const auto value = find(key);
  return value ? value->as_bool() : fallback;
}
std::string ScenarioNode::get_string(std::string_view key, const std::string& fallback) const {
  const auto value = find(key);
  return value ? value->as_string() : fallback;
}

double ScenarioNode::positive_double(std::string_view key, std::optional<double> fallback) const {
  const auto value = fallback ? find(key) : std::optional<ScenarioNode>((*this)[key]);
  if (!value) return *fallback;
  const double number = value->as_double();
  if (number <= 0.0) value->fail("must be > 0 (got " + printable_input(value->as_string()) + ")");
  return number;
}

double ScenarioNode::nonnegative_double(std::string_view key,
                                        std::optional<double> fallback) const {
  const auto value = fallback ? find(key) : std::optional<ScenarioNode>((*this)[key]);
  if (!value) return *fallback;
  return value->nonnegative_double_value();
}

double ScenarioNode::nonnegative_double_value() const {
  const double number = as_double();
  if (number < 0.0) fail("must be >= 0 (got " + printable_input(as_string()) + ")");
  return number;
}

namespace {

// One step of a --set path: a key, then the list entries picked after it ("a[0][2]").
struct PathStep {
  std::string key;
  std::vector<std::size_t> indices;
};

constexpr const char* kSetPathHelp =
    "; --set takes key.path=value, keys joined by single dots, a list entry as key[N] "
    "(e.g. horizon.steps=8, problem.vehicles[0].speed_mps=10)";

std::vector<PathStep> parse_set_path(const std::string& path) {
  const std::string shown = "--set " + quote_input(path);
  const auto refuse = [&](const std::string& what) {
    throw InputError(shown + ": " + what + kSetPathHelp);
  };
  std::vector<PathStep> steps;
  std::size_t at = 0;
  while (true) {
    PathStep step;
    const std::size_t start = at;
    while (at < path.size() && path[at] != '.' && path[at] != '[' && path[at] != ']') ++at;
    step.key = path.substr(start, at - start);
    if (step.key.empty()) {
      if (start == 0) refuse("the path starts with an empty key");
      if (start == path.size()) refuse("the path ends with '.'");
      refuse("empty key at character " + std::to_string(start + 1));
    }
    while (at < path.size() && path[at] == '[') {
      const std::size_t close = path.find(']', at);
      const std::string digits =
          path.substr(at + 1, close == std::string::npos ? std::string::npos : close - at - 1);
      std::size_t index = 0;
      const char* end = digits.data() + digits.size();
      const auto result = std::from_chars(digits.data(), end, index);
      if (close == std::string::npos || digits.empty() || result.ec != std::errc() ||
          result.ptr != end) {
        refuse("a list index is a whole number in brackets, like [0], at character " +
               std::to_string(at + 1));
      }
      step.indices.push_back(index);
      at = close + 1;
    }
    steps.push_back(std::move(step));
    if (at == path.size()) return steps;
    if (path[at] != '.') {
      refuse("expected '.' or '[' at character " + std::to_string(at + 1) + ", got " +
             quote_input(path.substr(at, 1)));
    }
    ++at;
  }
}

std::string kind_of(const YAML::Node& node) {
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  if (node.IsScalar()) return "a single value";
  return "empty";
}

}  // namespace

void ScenarioNode::set_path(const std::string& dotted_path, const std::string& value) {
  const std::vector<PathStep> steps = parse_set_path(dotted_path);
  const std::string shown = "--set " + quote_input(dotted_path);
  if (const auto bad = find_non_text(value)) {
    throw InputError(shown + ": the value is not UTF-8 text: byte " + text::hex_byte(bad->byte) +
                     (bad->line > 1 ? " on its line " + std::to_string(bad->line) : std::string()) +
                     " at column " + std::to_string(bad->column));
  }
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& error) {
    throw InputError(shown + ": " + quote_input(value) +
                     " is not a valid YAML value: " + printable_input(error.msg, kMaxShownPath));
  }

  // The path as every message prints it ("a.b[0].c"), so that where() sees values under
  // it as set from the command line.
  std::string walked = impl_->path;
  YAML::Node node = impl_->node;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const PathStep& step = steps[s];
    const bool last = s + 1 == steps.size();
    if (!node.IsMap()) {
      throw InputError(shown + ": '" + printable_input(walked, kMaxShownPath) +
                       "' is not a map of keys (it is " + kind_of(node) + ")");
    }
    walked = join_path(walked, step.key);
    if (last && step.indices.empty()) {
      node[step.key] = parsed;
      break;
    }
    YAML::Node next = node[step.key];
    if (!next || next.IsNull()) {
      if (!step.indices.empty()) {
        throw InputError(shown + ": '" + printable_input(walked, kMaxShownPath) +
                         "' is not in the scenario; [N] picks an entry of an existing list");
      }
      // A missing or empty key becomes a map for the keys below it.
      node[step.key] = YAML::Node(YAML::NodeType::Map);
      next = node[step.key];
    }
    node.reset(next);
    for (std::size_t k = 0; k < step.indices.size(); ++k) {
      const std::size_t index = step.indices[k];
      if (!node.IsSequence()) {
        throw InputError(shown + ": '" + printable_input(walked, kMaxShownPath) +
                         "' is not a list (it is " + kind_of(node) + "), so [" +
                         std::to_string(index) + "] picks nothing");
      }
      if (index >= node.size()) {
        throw InputError(shown + ": '" + printable_input(walked, kMaxShownPath) + "' has " +
                         std::to_string(node.size()) + (node.size() == 1 ? " entry" : " entries") +
                         (node.size() == 0 ? std::string()
                                           : ", [0] to [" + std::to_string(node.size() - 1) + "]") +
                         "; there is no [" + std::to_string(index) + "]");
      }
      walked += "[" + std::to_string(index) + "]";
      if (last && k + 1 == step.indices.size()) {
        node[index] = parsed;
      } else {
        YAML::Node item = node[index];
        node.reset(item);
      }
    }
  }
  impl_->overridden->push_back(walked);
  std::unordered_set<std::size_t> seen;
  Impl::check_keys(child(walked, &parsed), seen);
}

void ScenarioNode::apply_override(const std::string& assignment) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos) {
    throw InputError("--set expects key=value (got " + quote_input(assignment) +
                     ", which has no '=')" + kSetPathHelp);
  }
  if (equals == 0) {
    throw InputError("--set expects key=value (got " + quote_input(assignment) +
                     ", with no key before '=')" + kSetPathHelp);
  }
  set_path(assignment.substr(0, equals), assignment.substr(equals + 1));
}

std::string ScenarioNode::dump() const {
  YAML::Emitter out;
  out << impl_->node;
  return std::string(out.c_str()) + "\n";
}

}  // namespace skein
