// Solver choices on the command line: "NAME" or "NAME{option: value, ...}", split at the
// commas outside braces, and put into a scenario without any text injecting YAML.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "framework_support.hpp"
#include "skein/framework/error.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/scenario/solver_choice.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;

TEST(SolverChoice, ANameAloneOrWithOptions) {
  const SolverChoice plain = parse_solver_choice("nlopt:slsqp", "--solvers");
  EXPECT_EQ(plain.name, "nlopt:slsqp");
  EXPECT_FALSE(plain.with_options);
  const SolverChoice tuned =
      parse_solver_choice("de{crossover_rate: 0.9, population: 40}", "--solvers");
  EXPECT_EQ(tuned.name, "de");
  EXPECT_TRUE(tuned.with_options);
  EXPECT_EQ(tuned.options, (OptionMap{{"crossover_rate", "0.9"}, {"population", "40"}}));
  const SolverChoice defaults = parse_solver_choice("de{}", "--solvers");
  EXPECT_TRUE(defaults.with_options);
  EXPECT_TRUE(defaults.options.empty());
}

TEST(SolverChoice, BadTextNamesTheFlagTheTextAndTheForm) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "an empty solver name"},
      {"{population: 3}", "an empty solver name"},
      {"de {population: 3}", "holds no spaces, commas or braces"},
      {"de{population: 3", "must end with '}'"},
      {"de{population 3}", "each option takes one value, written 'option: value'"},
      {"de{population: [3, 4]}", "each option takes one value"},
      {"de{population: 3, population: 4}", "option 'population' is given twice"},
      {"de{[}", "not a YAML flow map"},
      {"de{a.b: 1}", "option 'a.b' is no option name"},
  };
  for (const auto& [text, why] : cases) {
    try {
      parse_solver_choice(text, "--solver");
      ADD_FAILURE() << "accepted " << text;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("--solver '" + text + "': ")) << text;
      EXPECT_THAT(e.what(), HasSubstr(why)) << text;
      EXPECT_THAT(e.what(), HasSubstr("as in de{crossover_rate: 0.9, population: 40}")) << text;
    }
  }
}

TEST(SolverChoice, ListsSplitAtTheCommasOutsideBraces) {
  EXPECT_EQ(split_solver_choices("de{crossover_rate: 0.9, population: 40},shade,nlopt:slsqp",
                                 "--solvers"),
            (std::vector<std::string>{"de{crossover_rate: 0.9, population: 40}", "shade",
                                      "nlopt:slsqp"}));
  for (const char* list : {"de,,pso", ",de", "de,", ""}) {
    EXPECT_THROW(split_solver_choices(list, "--solvers"), InputError) << list;
  }
}

// A name alone keeps the scenario's options when it names the scenario's backend, and
// braces set options over that; quotes keep any text a name or a value.
TEST(SolverChoice, OverridesKeepReplaceAndQuote) {
  testing::TempDir dir;
  testing::write_text(dir / "s.yaml", R"(name: choice
plugin: rendezvous
duration_s: 2
horizon: {steps: 4, dt_s: 0.5}
solver:
  name: de
  options: {population: 12}
problem:
  goal: {shape: point, center_m: [0, 0]}
)");
  const auto load = [&](const std::string& text, const std::string& file = "s.yaml") {
    return load_scenario(dir / file,
                         solver_choice_overrides(parse_solver_choice(text, "--solver")));
  };
  EXPECT_EQ(load("de").solver_options, (OptionMap{{"population", "12"}}));
  EXPECT_EQ(load("de{}").solver_options, (OptionMap{{"population", "12"}}));
  EXPECT_EQ(load("de{crossover_rate: 0.9}").solver_options,
            (OptionMap{{"crossover_rate", "0.9"}, {"population", "12"}}));
  EXPECT_EQ(load("de{population: 40}").solver_options, (OptionMap{{"population", "40"}}));
  EXPECT_EQ(load("pso").solver, "pso");
  EXPECT_TRUE(load("pso").solver_options.empty());
  EXPECT_EQ(load("pso{max_iterations: 7}").solver_options, (OptionMap{{"max_iterations", "7"}}));
  // --set solver=NAME means the same as a name alone.
  EXPECT_EQ(load_scenario(dir / "s.yaml", {"solver=de"}).solver_options,
            (OptionMap{{"population", "12"}}));
  // A scenario that names its backend alone (`solver: de`) takes options in braces too.
  std::string scalar = testing::read_text(dir / "s.yaml");
  scalar.replace(scalar.find("solver:\n  name: de\n  options: {population: 12}"),
                 std::string("solver:\n  name: de\n  options: {population: 12}").size(),
                 "solver: de");
  testing::write_text(dir / "scalar.yaml", scalar);
  EXPECT_EQ(load("de{crossover_rate: 0.9}", "scalar.yaml").solver_options,
            (OptionMap{{"crossover_rate", "0.9"}}));
  const SolverChoice hostile{"a'}, x: {", {{"k", "v'}, y: {"}}, true};
  EXPECT_EQ(solver_choice_overrides(hostile),
            (std::vector<std::string>{"solver='a''}, x: {'", "solver.options.k='v''}, y: {'"}));
}

}  // namespace
}  // namespace skein
