#include "skein/scenario/solver_choice.hpp"

#include <algorithm>
#include <cctype>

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
    // An option name goes into a --set path: letters, digits and underscores only.
    const bool plain = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
    if (!plain) reject(flag, text, "option " + quote_input(key) + " is no option name");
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

std::vector<std::string> solver_choice_overrides(const SolverChoice& choice) {
  std::vector<std::string> sets{"solver=" + single_quoted(choice.name)};
  for (const auto& [key, value] : choice.options) {
    sets.push_back("solver.options." + key + "=" + single_quoted(value));
  }
  return sets;
}

}  // namespace skein
