#pragma once
// A solver as a command line chooses it, for `skein run --solver` and `skein compare
// --solvers`: a backend's name alone, or with options in YAML flow style:
//   de
//   de{crossover_rate: 0.9, population: 40}
// A name alone keeps the scenario's options where the scenario names the same backend,
// and runs the backend's defaults otherwise. Options in braces then apply over that,
// exactly as `--set solver.options.NAME=VALUE` would, in the order given.
#include <string>
#include <vector>

#include "skein/framework/optimization/options.hpp"

namespace skein {

struct SolverChoice {
  std::string name;
  OptionMap options;
  bool with_options = false;  // braces given, even empty
};

// The choice `text` names. InputError, naming `flag` and the text, for an empty name or
// options that are not a flow map of scalars.
SolverChoice parse_solver_choice(const std::string& text, const std::string& flag);

// "a,b{x: 1, y: 2},c" as its choices' texts, split at the commas outside braces. An
// empty entry is an InputError naming `flag`.
std::vector<std::string> split_solver_choices(const std::string& list, const std::string& flag);

// The --set assignments that put `choice` into a scenario: "solver='NAME'" (which
// load_scenario reads as "this backend, with the scenario's options if it names the
// same one"), then "solver.options.KEY='VALUE'" for each option in braces. Names and
// values are quoted, so no text can inject YAML.
std::vector<std::string> solver_choice_overrides(const SolverChoice& choice);

}  // namespace skein
