// The run-time plugin loader, in C++ and through the `skein` tool: a plugin's problem
// types and solvers run by name; a plugin built against another skein, one that throws
// while registering, one that takes a name that exists, and files that are no plugin
// are refused with messages that say which and why, leaving the registries unchanged.
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "skein/framework/error.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "skein/framework/version.hpp"
#include "skein/plugins/plugin_loader.hpp"
#include "test_support.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

fs::path plugin_file(const std::string& variant) {
  return fs::path(SKEIN_TEST_PLUGIN_DIR) / ("libskein_test_plugin" + variant + ".so");
}

std::string message_of(const fs::path& path, Registries& registries) {
  try {
    plugins::load_plugin(path, registries);
  } catch (const InputError& error) {
    return error.what();
  }
  return "(loaded)";
}

// A short rendezvous run under the plugin's problem type.
const char* kScenario = R"(name: plugin-rendezvous
plugin: test-rendezvous
seed: 3
duration_s: 2
horizon: {steps: 4, dt_s: 0.5}
solver: {name: test-hold}
problem:
  goal: {shape: polygon, center_m: [0, 0], radius_m: 6.0}
  agents:
    - {name: r1, position_m: [10, 0], slot: 0}
    - {name: r2, position_m: [-10, 0], slot: 1}
)";

TEST(PluginLoader, AddsTheProblemTypesAndSolversItRegisters) {
  Registries registries = plugins::builtin_registries();
  const auto builtin_solvers = registries.solvers.names().size();
  const plugins::LoadedPlugin loaded = plugins::load_plugin(plugin_file(""), registries);
  EXPECT_EQ(loaded.problems, std::vector<std::string>{"test-rendezvous"});
  EXPECT_EQ(loaded.solvers, std::vector<std::string>{"test-hold"});
  EXPECT_EQ(loaded.path, fs::canonical(plugin_file("")));
  EXPECT_EQ(registries.solvers.names().size(), builtin_solvers + 1);
  EXPECT_EQ(registries.solvers.info("test-hold").options.at(0).name, "scale");

  testing::TempDir dir;
  testing::write_text(dir / "s.yaml", kScenario);
  ScenarioRun run(load_scenario(dir / "s.yaml"), registries.problems, registries.solvers, 1);
  const RunOutcome outcome = run.run();
  EXPECT_EQ(outcome.solver, "test-hold");
  EXPECT_EQ(outcome.plugin, "test-rendezvous");
  EXPECT_GT(outcome.record.decisions.size(), 0u);
  for (const auto& d : outcome.record.decisions) {
    if (d.solve) {
      EXPECT_EQ(d.solve->evaluations, 1);
    }
  }
}

TEST(PluginLoader, RefusesAPluginBuiltAgainstAnotherSkeinNamingBothVersions) {
  Registries registries = plugins::builtin_registries();
  const std::string message = message_of(plugin_file("_old"), registries);
  EXPECT_THAT(message, HasSubstr("libskein_test_plugin_old.so"));
  EXPECT_THAT(message, HasSubstr("was built against skein 0.0.1"));
  EXPECT_THAT(message, HasSubstr(std::string("this is skein ") + library_version()));
  EXPECT_THAT(message, HasSubstr("rebuild the plugin against this skein"));
  EXPECT_FALSE(registries.problems.names().empty());
  EXPECT_FALSE(registries.solvers.contains("test-hold"));
}

TEST(PluginLoader, RefusesARegistrationThatThrowsAndKeepsTheRegistries) {
  Registries registries = plugins::builtin_registries();
  const auto before = registries.problems.names();
  EXPECT_THAT(message_of(plugin_file("_throws"), registries),
              HasSubstr("its registration failed: test plugin: its configuration is bad"));
  EXPECT_EQ(registries.problems.names(), before);
}

TEST(PluginLoader, RefusesANameThatIsTakenAndRegistersNothingOfThePlugin) {
  Registries registries = plugins::builtin_registries();
  const std::string message = message_of(plugin_file("_clash"), registries);
  EXPECT_THAT(message, HasSubstr("solver 'de' registered twice"));
  // The problem type it registered before the clash is not kept either.
  EXPECT_THAT(registries.problems.names(), ::testing::Not(::testing::Contains("test-rendezvous")));
  // Loading the same plugin twice into one registries clashes with itself.
  Registries again = plugins::builtin_registries();
  plugins::load_plugin(plugin_file(""), again);
  EXPECT_THAT(message_of(plugin_file(""), again), HasSubstr("registered twice"));
  // ... which load_plugins avoids for a file listed twice.
  Registries twice = plugins::builtin_registries();
  EXPECT_EQ(plugins::load_plugins({plugin_file(""), plugin_file("")}, twice).size(), 1u);
}

TEST(PluginLoader, RefusesFilesThatAreNoPlugin) {
  Registries registries = plugins::builtin_registries();
  EXPECT_THAT(message_of(plugin_file("_no_entry"), registries),
              HasSubstr("is not a skein plugin: it does not define skein_plugin_abi"));
  EXPECT_THAT(message_of("/nonexistent/libmine.so", registries), HasSubstr("no such file"));
  testing::TempDir dir;
  EXPECT_THAT(message_of(dir.path(), registries), HasSubstr("not a regular file"));
  testing::write_text(dir / "text.so", "not a library\n");
  EXPECT_THAT(message_of(dir / "text.so", registries),
              HasSubstr("cannot be loaded as a shared library"));
}

TEST(PluginCommandLine, RunsAScenarioWithThePluginsProblemAndSolverByName) {
  testing::TempDir dir;
  testing::write_text(dir / "s.yaml", kScenario);
  const auto result = testing::run_skein("run " + (dir / "s.yaml").string() + " --plugin " +
                                         plugin_file("").string() + " --quiet --out " +
                                         (dir / "out").string());
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("plugin test-rendezvous"));
  EXPECT_THAT(testing::read_text(dir / "out" / "summary.json"),
              HasSubstr("--plugin " + plugin_file("").string()));
  // The same plugin from the scenario's plugins: key, relative to the scenario file, and
  // given by --plugin as well: loaded once.
  fs::copy_file(plugin_file(""), dir / "libmine.so");
  testing::write_text(dir / "t.yaml", std::string(kScenario) + "plugins: [libmine.so]\n");
  const auto keyed = testing::run_skein("run " + (dir / "t.yaml").string() + " --plugin " +
                                        (dir / "libmine.so").string() + " --quiet --out " +
                                        (dir / "out2").string());
  EXPECT_EQ(keyed.status, 0) << keyed.err;
}

TEST(PluginCommandLine, ListsAndRefusesThroughTheTool) {
  const auto solvers = testing::run_skein("solvers --plugin " + plugin_file("").string());
  ASSERT_EQ(solvers.status, 0) << solvers.err;
  EXPECT_THAT(solvers.out, HasSubstr("test-hold — holds its start"));
  const auto problems = testing::run_skein("plugins --plugin " + plugin_file("").string());
  ASSERT_EQ(problems.status, 0) << problems.err;
  EXPECT_THAT(problems.out, HasSubstr("test-rendezvous — rendezvous, loaded from a plugin"));

  const auto old = testing::run_skein("plugins --plugin " + plugin_file("_old").string());
  EXPECT_EQ(old.status, 2);
  EXPECT_THAT(old.err, HasSubstr("was built against skein 0.0.1"));
  EXPECT_THAT(old.err, HasSubstr(std::string("this is skein ") + library_version()));

  // Without the plugin the problem type is unknown, and the scenario's bad entry is
  // named by file and line.
  testing::TempDir dir;
  testing::write_text(dir / "s.yaml", std::string(kScenario) + "plugins: [missing.so]\n");
  const auto missing = testing::run_skein("run " + (dir / "s.yaml").string() + " --quiet");
  EXPECT_EQ(missing.status, 2);
  EXPECT_THAT(missing.err, HasSubstr("s.yaml:12: key 'plugins[0]'"));
  EXPECT_THAT(missing.err, HasSubstr("missing.so"));
  EXPECT_THAT(missing.err, HasSubstr("no such file"));
}

}  // namespace
}  // namespace skein
