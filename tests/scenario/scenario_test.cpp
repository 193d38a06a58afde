#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "skein/framework/error.hpp"
#include "skein/scenario/scenario.hpp"
#include "framework_support.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const char* const kValid = R"(name: demo
plugin: rendezvous
seed: 3
duration_s: 2
horizon:
  steps: 4
  dt_s: 0.5
solver:
  name: de
  options: {population: 12}
network: {type: range, range_m: 30}
costs:
  rendezvous.effort: 2
  rendezvous.tracking: {enabled: false}
  rendezvous:
    collision: {weight: 50}
problem:
  goal: {shape: point, center_m: [0, 0]}
)";

// Writes `text` to a scenario file and returns the InputError message loading it gives.
std::string load_error(const std::string& text, const std::vector<std::string>& sets = {}) {
  testing::TempDir dir;
  const auto file = dir / "scenario.yaml";
  testing::write_text(file, text);
  try {
    load_scenario(file, sets);
  } catch (const InputError& error) {
    const std::string message = error.what();
    // Report relative to the file name so the expectations stay readable.
    const auto at = message.find(file.string());
    return at == std::string::npos ? message
                                   : "scenario.yaml" + message.substr(at + file.string().size());
  }
  return "no error";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(Scenario, ReadsTheCommonKeys) {
  testing::TempDir dir;
  testing::write_text(dir / "s.yaml", kValid);
  const Scenario s = load_scenario(dir / "s.yaml");
  EXPECT_EQ(s.name, "demo");
  EXPECT_EQ(s.plugin, "rendezvous");
  EXPECT_EQ(s.seed, 3u);
  EXPECT_DOUBLE_EQ(s.duration_s, 2.0);
  EXPECT_DOUBLE_EQ(s.base_period_s, 0.1);
  EXPECT_EQ(s.horizon.steps, 4);
  EXPECT_DOUBLE_EQ(s.horizon.dt_s, 0.5);
  EXPECT_EQ(s.solver, "de");
  EXPECT_EQ(s.solver_options.at("population"), "12");
  EXPECT_EQ(s.network.type, "range");
  EXPECT_DOUBLE_EQ(s.network.range_m, 30.0);
  ASSERT_EQ(s.costs.size(), 3u);
  EXPECT_EQ(s.costs[0].term, "rendezvous.effort");
  EXPECT_DOUBLE_EQ(*s.costs[0].weight, 2.0);
  EXPECT_EQ(s.costs[1].term, "rendezvous.tracking");
  EXPECT_FALSE(*s.costs[1].enabled);
  EXPECT_EQ(s.costs[2].term, "rendezvous.collision");  // nested form, same name
  EXPECT_DOUBLE_EQ(*s.costs[2].weight, 50.0);
  ASSERT_TRUE(s.problem.has_value());
}

TEST(Scenario, ErrorsNameTheLineAndTheKey) {
  EXPECT_EQ(load_error(replace(kValid, "steps: 4", "steps: four")),
            "scenario.yaml:6: key 'horizon.steps': expected an integer, got 'four'");
  EXPECT_EQ(load_error(replace(kValid, "dt_s: 0.5", "dt_s: -0.5")),
            "scenario.yaml:7: key 'horizon.dt_s': must be > 0 (got -0.5)");
  EXPECT_EQ(load_error(replace(kValid, "dt_s: 0.5", "dt_s: 0.25")),
            "scenario.yaml:7: key 'horizon.dt_s': must be a whole multiple of base_period_s "
            "(0.1 s)");
  EXPECT_EQ(load_error(replace(kValid, "seed: 3", "seed: -3")),
            "scenario.yaml:3: key 'seed': expected a non-negative integer, got '-3'");
}

TEST(Scenario, UnknownKeysListTheValidOnes) {
  const std::string message = load_error(replace(kValid, "seed: 3", "sead: 3"));
  EXPECT_THAT(message, HasSubstr("scenario.yaml:3: key 'sead': unknown key; valid keys: name, "
                                 "description, plugin, plugins, seed"));
  EXPECT_THAT(
      load_error(replace(kValid, "  dt_s: 0.5", "  dt_s: 0.5\n  dt: 1")),
      HasSubstr("scenario.yaml:8: key 'horizon.dt': unknown key; valid keys here: steps, dt_s"));
}

TEST(Scenario, MissingKeysAreNamed) {
  EXPECT_EQ(load_error(replace(kValid, "plugin: rendezvous\n", "")),
            "scenario.yaml:1: missing required key 'plugin'");
  EXPECT_THAT(load_error(replace(kValid, "  steps: 4\n", "")),
              HasSubstr("key 'horizon': missing required key 'steps'"));
}

TEST(Scenario, BadNetworkTypeListsTheValidOnes) {
  EXPECT_EQ(load_error(replace(kValid, "type: range, range_m: 30", "type: mesh")),
            "scenario.yaml:11: key 'network.type': unknown network type 'mesh'; valid types: "
            "all-to-all, range");
}

// How often a shared run redoes its partition: 5 s by default, 0 for never, otherwise a
// whole multiple of the base period.
TEST(Scenario, ReadsHowOftenTheProcessesRepartition) {
  testing::TempDir dir;
  const auto file = dir / "scenario.yaml";
  testing::write_text(file, kValid);
  EXPECT_EQ(load_scenario(file).processes.repartition_every_s, 5.0);
  EXPECT_EQ(load_scenario(file, {"processes.repartition_every_s=0"}).processes.repartition_every_s, 0.0);
  EXPECT_EQ(load_scenario(file, {"processes.repartition_every_s=1.5"}).processes.repartition_every_s, 1.5);
  EXPECT_THAT(load_error(replace(kValid, "network:", "processes: {repartition_every_s: 0.25}\nnetwork:")),
              HasSubstr("key 'processes.repartition_every_s': must be a whole multiple of "
                        "base_period_s (0.1 s), or 0 for never"));
  EXPECT_THAT(load_error(replace(kValid, "network:", "processes: {repartition_every_s: -1}\nnetwork:")),
              HasSubstr("key 'processes.repartition_every_s'"));
  EXPECT_THAT(load_error(replace(kValid, "network:", "processes: {every_s: 1}\nnetwork:")),
              HasSubstr("key 'processes.every_s': unknown key; valid keys here: repartition_every_s"));
}

TEST(Scenario, ReadsTheSafetySchemeAsANameOrAMap) {
  testing::TempDir dir;
  const auto file = dir / "scenario.yaml";
  testing::write_text(file, replace(kValid, "network:", "safety: verified\nnetwork:"));
  EXPECT_EQ(load_scenario(file).safety.scheme, "verified");
  EXPECT_FALSE(load_scenario(file).safety.separation_m.has_value());
  testing::write_text(file, replace(kValid, "network:",
                                    "safety: {scheme: verified, separation_m: 2, floor_m: -1, "
                                    "margin_m: 0.5}\nnetwork:"));
  const Scenario s = load_scenario(file);
  EXPECT_EQ(s.safety.separation_m, 2.0);
  EXPECT_EQ(s.safety.floor_m, -1.0);
  EXPECT_EQ(s.safety.margin_m, 0.5);
  EXPECT_EQ(load_scenario(file, {"safety=none"}).safety.scheme, "none");
}

TEST(Scenario, BadSafetySettingsNameTheLineAndTheValidOnes) {
  EXPECT_EQ(load_error(replace(kValid, "network:", "safety: sometimes\nnetwork:")),
            "scenario.yaml:11: key 'safety': unknown safety scheme 'sometimes'; valid schemes: "
            "none, verified");
  EXPECT_EQ(load_error(replace(kValid, "network:",
                               "safety: {scheme: verified, separation_m: 0}\nnetwork:")),
            "scenario.yaml:11: key 'safety.separation_m': must be > 0 (got 0)");
  EXPECT_THAT(load_error(replace(kValid, "network:", "safety: {scheme: verified, gap: 1}\nnetwork:")),
              HasSubstr("key 'safety.gap': unknown key"));
}

TEST(Scenario, NegativeCostWeightIsRejectedWithItsLine) {
  EXPECT_EQ(load_error(replace(kValid, "rendezvous.effort: 2", "rendezvous.effort: -2")),
            "scenario.yaml:13: key 'costs.rendezvous.effort': must be >= 0 (got -2)");
}

TEST(Scenario, YamlSyntaxErrorsGiveTheLine) {
  EXPECT_THAT(
      load_error(replace(kValid, "  options: {population: 12}", "  options: {population: 12")),
      HasSubstr("scenario.yaml:11: YAML syntax error"));
}

TEST(Scenario, SetOverridesValuesAndCreatesKeys) {
  testing::TempDir dir;
  testing::write_text(dir / "s.yaml", kValid);
  const Scenario s =
      load_scenario(dir / "s.yaml", {"horizon.steps=6", "solver.options.max_generations=50",
                                     "seed=11", "costs.rendezvous.terminal=4"});
  EXPECT_EQ(s.horizon.steps, 6);
  EXPECT_EQ(s.seed, 11u);
  EXPECT_EQ(s.solver_options.at("max_generations"), "50");
  EXPECT_EQ(s.solver_options.at("population"), "12");
  EXPECT_EQ(s.costs.back().term, "rendezvous.terminal");
  EXPECT_DOUBLE_EQ(*s.costs.back().weight, 4.0);
}

TEST(Scenario, ErrorsInSetValuesPointAtTheCommandLine) {
  EXPECT_EQ(load_error(kValid, {"horizon.steps=lots"}),
            "scenario.yaml (--set on the command line): key 'horizon.steps': expected an "
            "integer, got 'lots'");
  EXPECT_THAT(load_error(kValid, {"horizon"}), HasSubstr("--set expects key=value"));
  EXPECT_THAT(load_error(kValid, {"seed.x=1"}), HasSubstr("'seed' is not a map of keys"));
}

TEST(Scenario, AnUnreadableFileIsAnInputError) {
  EXPECT_THROW(load_scenario("/nonexistent/scenario.yaml"), InputError);
}

TEST(ScenarioNode, ReadsListsWithTheirSize) {
  const auto root = ScenarioNode::parse_text("a: [1, 2, 3]\nb: [1, x]\n", "t.yaml");
  EXPECT_EQ(root["a"].as_doubles(3), (std::vector<double>{1, 2, 3}));
  try {
    root["a"].as_doubles(2);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "t.yaml:1: key 'a': expected a list of 2 numbers, got 3");
  }
  try {
    root["b"].as_doubles();
    FAIL();
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "t.yaml:2: key 'b[1]': expected a real number, got 'x'");
  }
}

Scenario rendezvous_with(const std::vector<std::string>& overrides) {
  return load_scenario(testing::source_path("scenarios/rendezvous-4.yaml"), overrides);
}

std::string input_error_of(const std::vector<std::string>& overrides) {
  try {
    rendezvous_with(overrides);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(Scenario, RefusesNumbersBeyondThePhysicalScale) {
  const std::string far = input_error_of({"problem.goal.center_m=[1e308, 0]"});
  EXPECT_THAT(far, HasSubstr("key 'problem.goal.center_m[0]'"));
  EXPECT_THAT(far, HasSubstr("<= 1e+07 for a key in m)"));
  const std::string listed = input_error_of(
      {"problem.agents=[{name: r1, position_m: [-1e300, 0]}, {name: r2, position_m: [1, 1]}]"});
  EXPECT_THAT(listed, HasSubstr("key 'problem.agents[0].position_m[0]'"));
  EXPECT_THAT(input_error_of({"problem.arrival_tolerance_m=-1e300"}), HasSubstr("-1e+300"));
  const std::string huge_length = input_error_of({"problem.max_speed_mps=1e300"});
  EXPECT_THAT(huge_length, HasSubstr("key 'problem.max_speed_mps'"));
  EXPECT_THAT(huge_length, HasSubstr("1e+300 is beyond skein's physical scale"));
  EXPECT_THAT(huge_length, HasSubstr("<= 100000 for a key in m/s"));
  EXPECT_THAT(huge_length, Not(HasSubstr("000000000000")));
  EXPECT_THAT(input_error_of({"duration_s=1e300"}), HasSubstr("for a key in s"));
  EXPECT_THAT(input_error_of({"horizon.dt_s=1e300"}), HasSubstr("key 'horizon.dt_s'"));
  // At the limits themselves, accepted.
  EXPECT_EQ(input_error_of({"problem.max_speed_mps=100000"}), "");
}

TEST(Scenario, RefusesAbsurdWeightsAndTickCounts) {
  const std::string weight = input_error_of({"costs.rendezvous.effort=1e308"});
  EXPECT_THAT(weight, HasSubstr("key 'costs.rendezvous.effort'"));
  EXPECT_THAT(weight, HasSubstr("a weight must be in [0, 1e12]"));
  const std::string ticks = input_error_of({"duration_s=1e8", "base_period_s=0.5"});
  EXPECT_THAT(ticks, HasSubstr("key 'duration_s'"));
  EXPECT_THAT(ticks, HasSubstr("at most 100000000 ticks"));
  EXPECT_THAT(input_error_of({"horizon.steps=1001"}), HasSubstr("must be in [1, 1000]"));
}

TEST(Scenario, SolverOverridesQuoteTheName) {
  EXPECT_EQ(solver_override("de"), "solver={name: 'de'}");
  EXPECT_EQ(solver_override("a'}, x: {"), "solver={name: 'a''}, x: {'}");
  const Scenario scenario = rendezvous_with({solver_override("it's}")});
  EXPECT_EQ(scenario.solver, "it's}");
}

const char* const kScenario = R"(name: demo
plugin: rendezvous
duration_s: 2
horizon: {steps: 4, dt_s: 0.5}
solver:
  name: de
  options: {population: 12}
problem:
  goal: {shape: point, center_m: [0, 0]}
)";

TEST(SolverOverride, SetSolverNameMeansWhatSolverFlagMeans) {
  testing::TempDir dir;
  testing::write_text(dir / "s.yaml", kScenario);
  for (const std::string& form : {std::string("solver=pso"), solver_override("pso")}) {
    const Scenario s = load_scenario(dir / "s.yaml", {form, "solver.options.max_iterations=7"});
    EXPECT_EQ(s.solver, "pso") << form;
    // The old backend's options went with it; later --set adds options for the new one.
    EXPECT_EQ(s.solver_options.size(), 1u) << form;
    EXPECT_EQ(s.solver_options.at("max_iterations"), "7") << form;
  }
  // A quoted name, and a name with a colon, are names too.
  EXPECT_EQ(load_scenario(dir / "s.yaml", {"solver='nlopt:slsqp'"}).solver, "nlopt:slsqp");
  EXPECT_EQ(load_scenario(dir / "s.yaml", {"solver=nlopt:slsqp"}).solver, "nlopt:slsqp");
  // The map form still replaces the whole key.
  const Scenario map = load_scenario(dir / "s.yaml", {"solver={name: ga}"});
  EXPECT_EQ(map.solver, "ga");
  EXPECT_TRUE(map.solver_options.empty());
}

// compare.solvers lists what `skein compare` runs, each written as --solvers takes it.
TEST(Scenario, ReadsTheSolversToCompareAsNamesOrMaps) {
  testing::TempDir dir;
  testing::write_text(
      dir / "s.yaml",
      replace(
          kValid, "network:",
          "compare:\n  solvers:\n    - de\n    - {name: de, options: {crossover_rate: 0.9, "
          "bounds: clip}}\n    - {name: nlopt:slsqp}\n    - 'pso{max_iterations: 7}'\nnetwork:"));
  EXPECT_EQ(load_scenario(dir / "s.yaml").compare_solvers,
            (std::vector<std::string>{"de", "de{crossover_rate: 0.9, bounds: clip}", "nlopt:slsqp",
                                      "pso{max_iterations: 7}"}));
  EXPECT_TRUE(load_scenario(dir / "s.yaml", {"compare={}"}).compare_solvers.empty());
}

TEST(Scenario, BadSolversToCompareNameTheLine) {
  const auto with = [](const std::string& compare) {
    return load_error(replace(kValid, "network:", compare + "\nnetwork:"));
  };
  EXPECT_EQ(with("compare: {solvers: de}"),
            "scenario.yaml:11: key 'compare.solvers': expected a list of solvers, each a name or a "
            "map of name and options");
  EXPECT_THAT(with("compare: {solvers: [de, {name: pso, option: {x: 1}}]}"),
              HasSubstr("scenario.yaml:11: key 'compare.solvers[1].option': unknown key"));
  EXPECT_THAT(with("compare: {solvers: [de, de]}"),
              HasSubstr("scenario.yaml:11: key 'compare.solvers[1]': 'de' is listed twice"));
  EXPECT_THAT(with("compare: {solvers: ['de{population 3}']}"),
              HasSubstr("key 'compare.solvers[0]': compare.solvers entry 'de{population 3}': each "
                        "option takes one value"));
  EXPECT_THAT(with("compare: {runs: 3}"),
              HasSubstr("key 'compare.runs': unknown key; valid keys here: solvers"));
}

// A YAML alias inside the node it names makes the document a cycle: an error naming
// the line, never a walk without end (the scenario fuzzer found the first).
TEST(Scenario, AnAliasInsideItsOwnNodeIsAnErrorNotACrash) {
  EXPECT_THAT(load_error(replace(kValid, "duration_s: 2", "duration_s: &d\n  again: {more: *d}")),
              HasSubstr("scenario.yaml:5: key 'duration_s.again.more.again.more."));
  EXPECT_THAT(load_error(replace(kValid, "duration_s: 2", "duration_s: &d\n  again: {more: *d}")),
              HasSubstr("this section nests deeper than 64 levels (a YAML alias inside the node it "
                        "names?)"));
  EXPECT_THAT(load_error(replace(kValid, "costs:\n", "costs: &c\n  loop: *c\n")),
              HasSubstr("nests deeper than 64 levels (a YAML alias inside the node it names?); "
                        "write the terms out"));
}

TEST(Network, MadeFromTheScenarioSetting) {
  EXPECT_EQ(make_network({"all-to-all", 0.0})->describe(), "all-to-all");
  EXPECT_EQ(make_network({"range", 25.0})->describe(), "range-limited (25.000000 m)");
}

}  // namespace
}  // namespace skein
