#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "framework_support.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::run_skein;

const std::string kScenario = testing::source_path("scenarios/rendezvous-4.yaml");

TEST(Cli, RunWritesTheRunDirectoryAndPrintsASummary) {
  testing::TempDir dir;
  const auto out = dir / "run";
  const auto result = run_skein(kScenario + " --set duration_s=3 --out " + out.string());
  // `run` is the subcommand; the scenario path follows it.
  ASSERT_EQ(result.status, 2) << "a scenario path is not a command";
  const auto run = run_skein("run " + kScenario + " --set duration_s=3 --out " + out.string());
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("scenario    rendezvous-4 (plugin rendezvous)"));
  EXPECT_THAT(run.out, HasSubstr("outputs     " + out.string()));
  EXPECT_EQ(run.err, "");
  for (const char* file :
       {"trajectories.csv", "controls.csv", "solver_stats.csv", "summary.json", "scenario.yaml"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
  const auto summary = nlohmann::json::parse(testing::read_text(out / "summary.json"));
  EXPECT_DOUBLE_EQ(summary["duration_s"].get<double>(), 3.0);
  EXPECT_EQ(summary["ticks"], 31);
  EXPECT_THAT(summary["command"].get<std::string>(), HasSubstr("--set duration_s=3"));
}

TEST(Cli, RunSummarySaysTheSafetySchemeAndTheFaults) {
  testing::TempDir dir;
  const auto out = dir / "run";
  const auto run = run_skein("run " + testing::source_path("scenarios/crossing-wings.yaml") +
                             " --solver nlopt:slsqp --set duration_s=6 --set safety=verified"
                             " --set faults.message_loss_probability=0.2 --out " +
                             out.string());
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("safety      verified: separation 5 m, floor 20 m, margin 5 m; "));
  EXPECT_THAT(run.out, HasSubstr("faults      20 % message loss; "));
  const auto summary = nlohmann::json::parse(testing::read_text(out / "summary.json"));
  EXPECT_EQ(summary["safety"], "verified: separation 5 m, floor 20 m, margin 5 m");
  EXPECT_EQ(summary["faults"], "20 % message loss");
  EXPECT_GT(summary["messages"]["lost"].get<long long>(), 0);
  EXPECT_GT(summary["decisions"]["refused_by_safety"].get<long long>(), 0)
      << "with a fifth of the broadcasts lost some proposal meets a widened tube";
  EXPECT_GE(summary["min_separation"]["distance_m"].get<double>(), 5.0);
}

// A fleet has a metric and a warning for each of its vehicles: the terminal lists the
// first of each and says how many more the files hold; summary.json keeps them all.
TEST(Cli, ALargeFleetsTerminalSummaryListsTheFirstMetricsAndWarnings) {
  testing::TempDir dir;
  const auto out = dir / "run";
  const auto run = run_skein("run " + testing::source_path("scenarios/fleet-100.yaml") +
                             " --set problem.random_start.count=300 --set duration_s=0.1" +
                             " --set 'network={type: range, range_m: 40}' --out " + out.string());
  ASSERT_EQ(run.status, 0) << run.err;
  const auto summary = nlohmann::json::parse(testing::read_text(out / "summary.json"));
  const auto metrics = summary["metrics"].size();
  const auto warnings = summary["warnings"].size();
  ASSERT_GT(metrics, 200u);
  ASSERT_GT(warnings, 20u);
  EXPECT_THAT(run.out, HasSubstr("  ... and " + std::to_string(metrics - 200) +
                                 " more (summary.json and report.html list every metric)\n"));
  EXPECT_THAT(run.out, HasSubstr("warning     ... and " + std::to_string(warnings - 20) +
                                 " more (summary.json lists every warning)\n"));
  std::size_t warning_lines = 0;
  for (std::size_t at = run.out.find("\nwarning     "); at != std::string::npos;
       at = run.out.find("\nwarning     ", at + 1)) {
    ++warning_lines;
  }
  EXPECT_EQ(warning_lines, 21u);
}

TEST(Cli, AWingThatNeverHeardItsLeaderIsWarnedOf) {
  testing::TempDir dir;
  const std::string paper_sim2 = testing::source_path("scenarios/paper-sim2.yaml");
  const auto out = dir / "range";
  const auto run = run_skein("run " + paper_sim2 + " --solver nlopt:slsqp --set duration_s=10" +
                             " --set 'network={type: range, range_m: 120}' --out " + out.string());
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("warning     wing 'uav4' never heard the leader 'uav1'"));
  EXPECT_THAT(run.out, HasSubstr("warning     wing 'uav5' never heard the leader 'uav1'"));
  const auto summary = nlohmann::json::parse(testing::read_text(out / "summary.json"));
  // In 10 s none of the wings comes within 120 m of the leader.
  ASSERT_EQ(summary["warnings"].size(), 4u);
  EXPECT_THAT(summary["warnings"][0].get<std::string>(),
              HasSubstr("it had no slot to fly to, flew for the destination"));
  const auto all = run_skein("run " + paper_sim2 + " --solver nlopt:slsqp --set duration_s=10 --out " +
                             (dir / "all").string());
  ASSERT_EQ(all.status, 0) << all.err;
  EXPECT_THAT(all.out, Not(HasSubstr("warning")));
}

TEST(Cli, SolverAndSeedFlagsOverrideTheScenario) {
  testing::TempDir dir;
  // The scenario runs de with population 30 and max_generations 200.
  const auto run = run_skein("run " + kScenario +
                             " --solver de --set solver.options.population=10 --seed 42 "
                             "--set duration_s=1 --out " +
                             (dir / "r").string());
  ASSERT_EQ(run.status, 0) << run.err;
  const auto summary = nlohmann::json::parse(testing::read_text(dir / "r" / "summary.json"));
  EXPECT_EQ(summary["seed"], 42);
  EXPECT_EQ(summary["solver_options"]["population"], "10");
  // --solver de names the scenario's own backend: its options stay.
  EXPECT_EQ(summary["solver_options"]["max_generations"], "200");

  // Options in braces set options over the scenario's; another backend starts from its
  // defaults.
  const auto braces = run_skein("run " + kScenario +
                                " --solver 'de{crossover_rate: 0.9}' --set duration_s=1 --out " +
                                (dir / "b").string());
  ASSERT_EQ(braces.status, 0) << braces.err;
  const auto tuned = nlohmann::json::parse(testing::read_text(dir / "b" / "summary.json"));
  EXPECT_EQ(tuned["solver_options"],
            nlohmann::json(
                {{"crossover_rate", "0.9"}, {"max_generations", "200"}, {"population", "30"}}));
  EXPECT_THAT(tuned["command"].get<std::string>(), HasSubstr("--solver 'de{crossover_rate: 0.9}'"));
  const auto other = run_skein("run " + kScenario + " --solver pso --set duration_s=1 --out " +
                               (dir / "p").string());
  ASSERT_EQ(other.status, 0) << other.err;
  const auto pso = nlohmann::json::parse(testing::read_text(dir / "p" / "summary.json"));
  EXPECT_TRUE(pso["solver_options"].empty());
}

TEST(Cli, BadSolverOptionsExitTwoNamingTheFlagAndTheForm) {
  testing::TempDir dir;
  const auto malformed = run_skein(
      "run " + kScenario + " --solver 'de{crossover_rate 0.9}' --out " + (dir / "r").string());
  EXPECT_EQ(malformed.status, 2);
  EXPECT_THAT(malformed.err, HasSubstr("--solver 'de{crossover_rate 0.9}': each option takes one "
                                       "value, written 'option: value'"));
  const auto unknown =
      run_skein("run " + kScenario + " --solver 'de{bogus: 1}' --out " + (dir / "r").string());
  EXPECT_EQ(unknown.status, 2);
  EXPECT_THAT(unknown.err, HasSubstr("unknown option 'bogus' for solver 'de'; valid options: "));
  EXPECT_FALSE(std::filesystem::exists(dir / "r"));
}

TEST(Cli, AMalformedScenarioExitsTwoNamingItsLine) {
  testing::TempDir dir;
  std::string text = testing::read_text(kScenario);
  text.replace(text.find("steps: 5"), 8, "steps: five");
  testing::write_text(dir / "bad.yaml", text);
  const auto result =
      run_skein("run " + (dir / "bad.yaml").string() + " --out " + (dir / "r").string());
  EXPECT_EQ(result.status, 2);
  EXPECT_THAT(result.err,
              HasSubstr("bad.yaml:10: key 'horizon.steps': expected an integer, got 'five'"));
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  EXPECT_EQ(result.out, "");
  EXPECT_FALSE(std::filesystem::exists(dir / "r"));
}

TEST(Cli, BrokenYamlExitsTwoNamingItsLine) {
  testing::TempDir dir;
  testing::write_text(dir / "broken.yaml", "name: x\nplugin: [rendezvous\n");
  const auto result = run_skein("run " + (dir / "broken.yaml").string());
  EXPECT_EQ(result.status, 2);
  EXPECT_THAT(result.err, HasSubstr("broken.yaml:"));
  EXPECT_THAT(result.err, HasSubstr("YAML syntax error"));
}

TEST(Cli, UnknownSolverExitsTwoListingTheValidOnes) {
  const auto result = run_skein("run " + kScenario + " --solver simplex --out /tmp/never");
  EXPECT_EQ(result.status, 2);
  EXPECT_THAT(result.err, HasSubstr("unknown solver 'simplex'; valid solvers: de"));
}

TEST(Cli, MissingFileAndBadFlagsExitTwo) {
  EXPECT_EQ(run_skein("run /nonexistent.yaml").status, 2);
  EXPECT_EQ(run_skein("run").status, 2);
  EXPECT_EQ(run_skein("frobnicate").status, 2);
  EXPECT_EQ(run_skein("run " + kScenario + " --seed -1").status, 2);
}

TEST(Cli, RefusesToOverwriteADirectoryThatIsNotARun) {
  testing::TempDir dir;
  testing::write_text(dir / "keep.txt", "mine");
  const auto result = run_skein("run " + kScenario + " --out " + dir.path().string());
  EXPECT_EQ(result.status, 2);
  EXPECT_THAT(result.err, HasSubstr("not a skein output directory (no summary.json)"));
  EXPECT_EQ(testing::read_text(dir / "keep.txt"), "mine");
}

TEST(Cli, SolversListsEveryBackendWithOptionsAndDefaults) {
  const auto result = run_skein("solvers");
  ASSERT_EQ(result.status, 0);
  EXPECT_THAT(result.out, HasSubstr("de — classic differential evolution"));
  EXPECT_THAT(result.out, ::testing::ContainsRegex("population +int +30 +individuals"));
  EXPECT_THAT(result.out, ::testing::ContainsRegex("max_generations +int +300"));
  // What each backend takes, so that a constrained problem's solver can be chosen.
  EXPECT_THAT(result.out,
              HasSubstr("takes inequality constraints; stochastic (seeded); starts afresh"));
  EXPECT_THAT(result.out,
              HasSubstr("needs exact gradients; takes inequality and equality constraints; "
                        "warm start: previous plan"));
  EXPECT_THAT(result.out,
              HasSubstr("needs exact gradients; takes inequality constraints; warm start"));
}

TEST(Cli, PluginsListsEveryProblemWithItsKeys) {
  const auto result = run_skein("plugins");
  ASSERT_EQ(result.status, 0);
  EXPECT_THAT(result.out, HasSubstr("rendezvous — planar double integrators"));
  EXPECT_THAT(result.out, HasSubstr("goal.shape"));
  EXPECT_THAT(result.out, HasSubstr("rendezvous.collision"));
  EXPECT_THAT(result.out, HasSubstr("formation — fixed-wing UAVs"));
  EXPECT_THAT(result.out, ::testing::ContainsRegex("formation.slot_tracking +100 "));
  // Each key with its type, default, valid values and meaning.
  EXPECT_THAT(result.out,
              ::testing::ContainsRegex("\n +collision_radius_m +real +5 +> 0 +D of eq. 3-9"));
  EXPECT_THAT(result.out, ::testing::ContainsRegex(
                              "\n +vehicles\\[\\]\\.max_speed_mps +real +80 +> 0 +V_max_i"));
  EXPECT_THAT(result.out,
              ::testing::ContainsRegex(
                  "\n +mission.assembly +string +circle +circle, line +circle \\(CTFAP"));
  EXPECT_THAT(result.out,
              ::testing::ContainsRegex("\n +agents\\[\\]\\.position_m +\\[2 reals\\] +required"));
  // The keys every scenario has, from the same declaration read_scenario checks against.
  EXPECT_THAT(result.out, HasSubstr("Scenario keys common to every plugin"));
  EXPECT_THAT(result.out,
              ::testing::ContainsRegex("\n +base_period_s +real +0.1 +> 0 +simulation"));
  EXPECT_THAT(result.out,
              ::testing::ContainsRegex("\n +horizon.steps +integer +required +\\[1, 1000\\]"));
  EXPECT_THAT(result.out,
              ::testing::ContainsRegex("\n +network.type +string +all-to-all +all-to-all, range"));
  EXPECT_THAT(result.out, ::testing::ContainsRegex("\n +plugins +list of paths +none"));
}

TEST(Cli, HelpAndVersionExitZero) {
  EXPECT_EQ(run_skein("--help").status, 0);
  EXPECT_THAT(run_skein("--version").out, HasSubstr("skein 0.2.0"));
  EXPECT_THAT(run_skein("--version").out, HasSubstr("batch evaluation: "));
}

}  // namespace
}  // namespace skein
