#include "skein/framework/scenario_node.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "skein/framework/error.hpp"

namespace skein {

struct ScenarioNode::Impl {
  YAML::Node node;
  std::shared_ptr<const std::string> source;
  std::string path;
  // Key paths set by set_path(): their marks point into the --set text, not the file.
  std::shared_ptr<std::vector<std::string>> overridden;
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

std::string syntax_error(const std::string& source, const YAML::Exception& error) {
  std::string where = source;
  if (!error.mark.is_null()) where += ":" + std::to_string(error.mark.line + 1);
  return where + ": YAML syntax error: " + error.msg;
}

std::string describe_scalar(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

}  // namespace

ScenarioNode ScenarioNode::parse_text(const std::string& text, const std::string& source_name) {
  auto impl = std::make_shared<Impl>();
  impl->source = std::make_shared<const std::string>(source_name);
  impl->overridden = std::make_shared<std::vector<std::string>>();
  try {
    impl->node = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw InputError(syntax_error(source_name, error));
  }
  ScenarioNode root(std::move(impl));
  if (!root.is_map()) throw InputError(source_name + ": a scenario must be a YAML map of keys");
  return root;
}

ScenarioNode ScenarioNode::parse_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot read the scenario file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_text(text.str(), file.string());
}

bool ScenarioNode::is_map() const { return impl_->node.IsMap(); }
bool ScenarioNode::is_sequence() const { return impl_->node.IsSequence(); }
bool ScenarioNode::is_scalar() const { return impl_->node.IsScalar(); }

const std::string& ScenarioNode::path() const { return impl_->path; }
const std::string& ScenarioNode::source() const { return *impl_->source; }

std::string ScenarioNode::where() const {
  const YAML::Mark mark = impl_->node.Mark();
  bool from_command_line = false;
  for (const auto& set_path : *impl_->overridden) {
    const auto& path = impl_->path;
    from_command_line =
        from_command_line || (path.compare(0, set_path.size(), set_path) == 0 &&
                              (path.size() == set_path.size() || path[set_path.size()] == '.' ||
                               path[set_path.size()] == '['));
  }
  std::string out = *impl_->source;
  if (from_command_line) {
    out += " (--set on the command line)";
  } else if (!mark.is_null()) {
    out += ":" + std::to_string(mark.line + 1);
  }
  if (!impl_->path.empty()) out += ": key '" + impl_->path + "'";
  return out;
}

void ScenarioNode::fail(const std::string& what) const { throw InputError(where() + ": " + what); }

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
  const std::string key_path =
      impl_->path.empty() ? std::string(key) : impl_->path + "." + std::string(key);
  return child(key_path, &value);
}

ScenarioNode ScenarioNode::operator[](std::string_view key) const {
  auto value = find(key);
  if (!value) fail("missing required key '" + std::string(key) + "'");
  return *value;
}

std::vector<std::string> ScenarioNode::keys() const {
  if (!is_map()) fail("expected a map of keys, got " + describe_scalar(impl_->node));
  std::vector<std::string> out;
  for (const auto& entry : impl_->node) out.push_back(entry.first.as<std::string>());
  return out;
}

void ScenarioNode::expect_only(const std::vector<std::string>& allowed) const {
  for (const auto& entry : impl_->node) {
    const std::string key = entry.first.as<std::string>();
    bool known = false;
    for (const auto& name : allowed) known = known || name == key;
    if (!known) {
      const std::string key_path = impl_->path.empty() ? key : impl_->path + "." + key;
      child(key_path, &entry.first)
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

double ScenarioNode::as_double() const {
  const std::string text = as_string();
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, value);
  if (result.ec != std::errc() || result.ptr != end || !std::isfinite(value)) {
    fail("expected a real number, got '" + text + "'");
  }
  return value;
}

long long ScenarioNode::as_int() const {
  const std::string text = as_string();
  long long value = 0;
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, value);
  if (result.ec != std::errc() || result.ptr != end)
    fail("expected an integer, got '" + text + "'");
  return value;
}

std::uint64_t ScenarioNode::as_uint64() const {
  const std::string text = as_string();
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, value);
  if (result.ec != std::errc() || result.ptr != end) {
    fail("expected a non-negative integer, got '" + text + "'");
  }
  return value;
}

bool ScenarioNode::as_bool() const {
  const std::string text = as_string();
  if (text == "true" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "no" || text == "off") return false;
  fail("expected true or false, got '" + text + "'");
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
  if (number <= 0.0) value->fail("must be > 0 (got " + value->as_string() + ")");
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
  if (number < 0.0) fail("must be >= 0 (got " + as_string() + ")");
  return number;
}

void ScenarioNode::set_path(const std::string& dotted_path, const std::string& value) {
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& error) {
    throw InputError("--set " + dotted_path + "=" + value +
                     ": not a valid YAML value: " + error.msg);
  }
  std::vector<std::string> parts;
  std::string part;
  std::istringstream stream(dotted_path);
  while (std::getline(stream, part, '.')) {
    if (part.empty()) throw InputError("--set " + dotted_path + ": empty key in the path");
    parts.push_back(part);
  }
  if (parts.empty()) throw InputError("--set needs key=value (got '" + dotted_path + "')");
  YAML::Node node = impl_->node;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = node[parts[i]];
    if (next && !next.IsMap()) {
      throw InputError("--set " + dotted_path + ": '" + parts[i] + "' is not a map of keys");
    }
    if (!next) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
    node.reset(node[parts[i]]);
  }
  node[parts.back()] = parsed;
  impl_->overridden->push_back(impl_->path.empty() ? dotted_path : impl_->path + "." + dotted_path);
}

std::string ScenarioNode::dump() const {
  YAML::Emitter out;
  out << impl_->node;
  return std::string(out.c_str()) + "\n";
}

}  // namespace skein
