#include "skein/scenario/solver_choice.hpp"

#include <yaml-cpp/yaml.h>

#include "skein/framework/error.hpp"

namespace skein {

namespace {

// 'text' as a YAML single-quoted scalar.
std::string single_quoted(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  return quoted + "'";
}

[[noreturn]] void reject(const std::string& flag, const std::string& text, const std::string& why) {
  throw InputError(flag + " " + quote_input(text) + ": " + why +
                   "; give a solver name (see 'skein solvers'), alone or with options as in "
                   "de{crossover_rate: 0.9, population: 40}");
}

}  // namespace

SolverChoice parse_solver_choice(const std::string& text, const std::string& flag) {
  SolverChoice choice;
  const std::size_t brace = text.find('{');
  choice.name = text.substr(0, brace);
  if (choice.name.empty()) reject(flag, text, "an empty solver name");
  if (choice.name.find_first_of("}, \t") != std::string::npos) {
    reject(flag, text, "a solver name holds no spaces, commas or braces");
  }
  if (brace == std::string::npos) return choice;
  choice.with_options = true;
  if (text.back() != '}') reject(flag, text, "the options must end with '}'");
  YAML::Node options;
  try {
    options = YAML::Load(text.substr(brace));
  } catch (const YAML::Exception& e) {
    reject(flag, text, "the options are not a YAML flow map (" + e.msg + ")");
  }
  if (!options.IsMap()) reject(flag, text, "the options are not a YAML flow map");
  for (const auto& entry : options) {
    if (!entry.first.IsScalar() || !entry.second.IsScalar()) {
      reject(flag, text, "each option takes one value, written 'option: value'");
    }
    const std::string key = entry.first.Scalar();
    if (!choice.options.emplace(key, entry.second.Scalar()).second) {
      reject(flag, text, "option '" + key + "' is given twice");
    }
  }
  return choice;
}

std::vector<std::string> split_solver_choices(const std::string& list, const std::string& flag) {
  std::vector<std::string> out;
  std::string current;
  int depth = 0;
  const auto finish = [&] {
    if (current.empty()) {
      throw InputError(flag + " " + quote_input(list) +
                       ": an empty solver entry; give comma-separated solvers (see 'skein "
                       "solvers'), each alone or with options as in de{crossover_rate: 0.9}");
    }
    out.push_back(current);
    current.clear();
  };
  for (const char c : list) {
    if (c == ',' && depth == 0) {
      finish();
      continue;
    }
    if (c == '{') ++depth;
    if (c == '}' && depth > 0) --depth;
    current += c;
  }
  finish();
  return out;
}

std::string solver_choice_override(const SolverChoice& choice) {
  if (!choice.with_options) return "solver=" + single_quoted(choice.name);
  std::string options;
  for (const auto& [key, value] : choice.options) {
    options += (options.empty() ? "" : ", ") + single_quoted(key) + ": " + single_quoted(value);
  }
  return "solver={name: " + single_quoted(choice.name) + ", options: {" + options + "}}";
}

}  // namespace skein
