// The skein tool on input that once hung, crashed, ran for hours or exited 0 with
// nonsense. Every command runs under a wall-clock bound: a hang fails the test instead
// of the suite.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <filesystem>

#include "framework_support.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

struct Bounded {
  int status = -1;  // exit status; -1 for a signal, 124 for the time bound
  std::string out;
  std::string err;
};

// `arguments` are shell words; the tool is killed after `bound_s` seconds.
Bounded skein(const std::string& arguments, int bound_s = 60) {
  testing::TempDir capture;
  const std::string command = "timeout -s KILL " + std::to_string(bound_s) + " " +
                              std::string(SKEIN_CLI_PATH) + " " + arguments + " >" +
                              (capture / "out").string() + " 2>" + (capture / "err").string();
  const int raw = std::system(command.c_str());
  Bounded result;
  result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  if (result.status == 137) result.status = 124;  // killed by the bound
  result.out = testing::read_text(capture / "out");
  result.err = testing::read_text(capture / "err");
  return result;
}

std::string scenario(const std::string& name) {
  return testing::source_path("scenarios/" + name + ".yaml");
}

// One line on stderr, starting "skein: error:", nothing on stdout, exit 2.
void expect_input_error(const Bounded& result, const std::string& fragment) {
  EXPECT_EQ(result.status, 2) << result.err;
  EXPECT_THAT(result.err, ::testing::StartsWith("skein: error: "));
  EXPECT_THAT(result.err, HasSubstr(fragment));
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  EXPECT_EQ(result.out, "");
}

TEST(CliHardening, HugeFiniteValuesAreRefusedNotHung) {
  testing::TempDir dir;
  const std::string out = " --out " + (dir / "run").string();
  expect_input_error(
      skein("run " + scenario("table7-5") + " --set 'problem.random_start.y_m=[-350,1e200]'" + out),
      "key 'problem.random_start.y_m[1]': 1e+200 is beyond skein's physical scale");
  expect_input_error(
      skein("run " + scenario("table7-5") + " --set problem.formation.spacing_m=1e200" + out),
      "key 'problem.formation.spacing_m'");
  expect_input_error(skein("run " + scenario("paper-sim3") +
                           " --set 'problem.vehicles=[{start_m: [0, 0, -1e300]}, {start_m: [0, "
                           "50, 0]}]'" +
                           out),
                     "-1e+300");
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
}

TEST(CliHardening, TickCountsPastTheLimitAreRefused) {
  testing::TempDir dir;
  const auto result = skein("run " + scenario("paper-sim2") + " --set duration_s=1e9 --out " +
                            (dir / "r").string());
  expect_input_error(result, "ticks");
  EXPECT_THAT(result.err, HasSubstr("at most 100000000 ticks"));
  EXPECT_THAT(result.err, Not(HasSubstr("-1 ticks")));
  EXPECT_FALSE(std::filesystem::exists(dir / "r"));
}

TEST(CliHardening, ARunLargerThanMemoryIsRefusedBeforeItStarts) {
  testing::TempDir dir;
  // 1e8 ticks of 5 vehicles: tens of GiB of record.
  const auto result = skein(
      "run " + scenario("paper-sim2") + " --set duration_s=1e7 --out " + (dir / "r").string(), 30);
  expect_input_error(result, "in memory");
}

TEST(CliHardening, OptionsThatFailEverySolveAreRefusedUpFront) {
  testing::TempDir dir;
  const std::string out = " --set duration_s=2 --out " + (dir / "r").string();
  expect_input_error(
      skein("run " + scenario("paper-sim2") + " --set solver.options.population=2000000000" + out),
      "option 'population' of solver 'de' must be in [4, 100000] (got 2000000000)");
  expect_input_error(skein("run " + scenario("paper-sim2") +
                           " --solver pso --set solver.options.population=1" + out),
                     "option 'population' of solver 'pso' must be in [2, 100000]");
  expect_input_error(skein("run " + scenario("paper-sim2") +
                           " --solver ipopt --set 'solver.options.extra=linear_solver=ma27'" + out),
                     "Ipopt cannot solve with 'linear_solver=ma27'");
  EXPECT_FALSE(std::filesystem::exists(dir / "r"));
}

// The one exit status 1 a user meets most: a run that completed but whose solves mostly
// failed. Its directory is written for diagnosis; the status says it is no result.
TEST(CliHardening, ARunWhoseSolvesAllFailExitsOne) {
  testing::TempDir dir;
  const auto result = skein("run " + scenario("paper-sim2") +
                            " --solver nlopt:crs2 --set solver.options.population=1 --set "
                            "duration_s=2 --quiet --out " +
                            (dir / "r").string());
  EXPECT_EQ(result.status, 1) << result.err;
  EXPECT_THAT(result.err, HasSubstr("skein: failed: 20 of 20 solves failed"));
  EXPECT_THAT(result.err, HasSubstr("INVALID_ARGS"));
  EXPECT_TRUE(std::filesystem::exists(dir / "r" / "summary.json"));
  EXPECT_THAT(result.out, HasSubstr("fell back 20"));

  const auto compare = skein("compare " + scenario("paper-sim2") +
                             " --solvers de,nlopt:crs2 --set solver.options.population=1 --set "
                             "duration_s=1 --quiet --out " +
                             (dir / "c").string());
  // --set applies to both solvers: de refuses population 1 before anything runs.
  EXPECT_EQ(compare.status, 2) << compare.err;
  const auto crs2 = skein("compare " + scenario("paper-sim2") +
                          " --solvers nlopt:crs2 --set solver.options.population=1 --set "
                          "duration_s=1 --quiet --out " +
                          (dir / "c").string());
  EXPECT_EQ(crs2.status, 1) << crs2.err;
  EXPECT_THAT(crs2.err, HasSubstr("skein: failed: nlopt:crs2 seed 1: 10 of 10 solves failed"));
  EXPECT_TRUE(std::filesystem::exists(dir / "c" / "compare.csv"));
}

TEST(CliHardening, ARunWithSomeFailuresStillSucceeds) {
  testing::TempDir dir;
  const auto result =
      skein("run " + scenario("paper-sim2") + " --solver de --set duration_s=2 --quiet --out " +
            (dir / "r").string());
  EXPECT_EQ(result.status, 0) << result.err;
  EXPECT_EQ(result.err, "");
}

TEST(CliHardening, TheOutputDirectoryIsCheckedBeforeTheRun) {
  testing::TempDir dir;
  // A long run: were the directory checked after it, this would time out.
  const std::string long_run = "run " + scenario("paper-sim2") + " --set duration_s=100000";
  const auto proc = skein(long_run + " --out /proc/skein-run", 20);
  expect_input_error(proc, "cannot be written");
  // A path is shown whole up to 200 characters (quote_path) and cut past that.
  const auto long_name = skein(long_run + " --out " + (dir / std::string(250, 'x')).string(), 20);
  expect_input_error(long_name, "staging directory");
  EXPECT_THAT(long_name.err, Not(HasSubstr(std::string(220, 'x'))))
      << "a long name is cut in the message";
  testing::write_text(dir / "file", "");
  expect_input_error(skein(long_run + " --out " + (dir / "file").string(), 20),
                     "exists and is not a directory");
  EXPECT_TRUE(std::filesystem::is_empty(dir / "file"));
}

TEST(CliHardening, UnclearInputGetsAClearMessage) {
  testing::TempDir dir;
  const std::string out = " --set duration_s=1 --out " + (dir / "r").string();
  expect_input_error(skein("run " + scenario("paper-sim2") + " --solver ''" + out),
                     "--solver was given an empty value");
  expect_input_error(skein("run " + scenario("paper-sim2") + " --set duration_s=1 --out ''"),
                     "--out was given an empty value");
  expect_input_error(skein("compare " + scenario("paper-sim2") + " --solvers de --seed ''" + out),
                     "--seed was given an empty value");
  expect_input_error(skein("compare " + scenario("paper-sim2") + " --solvers de,de" + out),
                     "--solvers lists 'de' twice");
  expect_input_error(skein("compare " + scenario("paper-sim2") + " --solvers de," + out),
                     "--solvers 'de,': an empty solver entry");
  expect_input_error(skein("compare " + scenario("paper-sim2") +
                           " --solvers de --runs 2 --seed 18446744073709551615" + out),
                     "would pass the largest seed");
  expect_input_error(skein("compare " + scenario("paper-sim2") +
                           " --solvers de --seed 99999999999999999999" + out),
                     "--seed '99999999999999999999': expected an integer");
  // A one-vehicle fleet has no wings: the scenario's wing weights name no agent.
  expect_input_error(
      skein("run " + scenario("table7-5") + " --set problem.random_start.count=1" + out),
      "no agent of this problem carries cost term 'formation.slot_tracking' (1 "
      "agent;");
  // Bytes that would drive a terminal are shown escaped.
  const auto escape =
      skein("run " + scenario("paper-sim2") + " --solver \"$(printf '\\033[31mred')\"" + out);
  expect_input_error(escape, "byte \\x1B");
  EXPECT_EQ(escape.err.find('\x1b'), std::string::npos);
  const auto range = skein("run " + scenario("paper-sim2") + " --set horizon.dt_s=1e300" + out);
  expect_input_error(range, "1e+300");
  EXPECT_LT(range.err.size(), 400u) << "no 300-digit numbers";
  // CLI11's own range checks once printed DBL_MAX in full.
  const auto threads = skein("run " + scenario("paper-sim2") + " --threads -1" + out);
  EXPECT_EQ(threads.status, 2);
  EXPECT_LT(threads.err.size(), 200u) << threads.err;
}

}  // namespace
}  // namespace skein
