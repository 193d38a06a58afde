#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "skein/framework/error.hpp"
#include "skein/experiment/recorder.hpp"
#include "outcome_support.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;
using testing::small_outcome;

TEST(Recorder, FilesParseBackToWhatWasRecorded) {
  testing::TempDir dir;
  const auto run = dir / "run";
  const RunOutcome outcome = small_outcome();
  write_run_directory(run, outcome, "skein run tiny.yaml");

  const auto trajectories = testing::read_csv(run / "trajectories.csv");
  EXPECT_EQ(trajectories.header,
            (std::vector<std::string>{"time_s", "agent", "name", "x_m", "v_mps"}));
  ASSERT_EQ(trajectories.rows.size(), 4u);
  for (const auto& row : trajectories.rows) {
    if (row[1] != "0") continue;
    const int tick = std::stod(row[0]) > 0.05 ? 1 : 0;
    // Shortest round-trip formatting: the numbers come back exactly.
    EXPECT_EQ(std::stod(row[3]), outcome.record.states[0][tick][0]);
    EXPECT_EQ(std::stod(row[4]), outcome.record.states[0][tick][1]);
  }
  const auto controls = testing::read_csv(run / "controls.csv");
  EXPECT_EQ(controls.header.back(), "a_mps2");
  EXPECT_EQ(std::stod(controls.rows[1][3]), -0.2);
  EXPECT_EQ(controls.rows[1][2], "b, the second");

  const auto stats = testing::read_csv(run / "solver_stats.csv");
  ASSERT_EQ(stats.rows.size(), 1u);
  EXPECT_EQ(stats.rows[0][stats.column("status")], "stalled");
  EXPECT_EQ(std::stod(stats.rows[0][stats.column("cost")]), 12.25);
  EXPECT_EQ(stats.rows[0][stats.column("iterations_to_best")], "31");
  EXPECT_EQ(stats.rows[0][stats.column("evaluations")], "328");
  EXPECT_EQ(stats.rows[0][stats.column("constraint_violation")], "0");

  const auto events = testing::read_csv(run / "events.csv");
  EXPECT_EQ(events.header, (std::vector<std::string>{"time_s", "agent", "name", "event"}));
  ASSERT_EQ(events.rows.size(), 2u);
  EXPECT_EQ(events.rows[0][2], "b, the second");
  EXPECT_EQ(events.rows[0][3], "phase: reconfiguration");
  EXPECT_EQ(events.rows[1][3], "orbit_left");

  const auto summary = nlohmann::json::parse(testing::read_text(run / "summary.json"));
  EXPECT_EQ(summary["scenario"], "tiny");
  EXPECT_EQ(summary["seed"], 5);
  EXPECT_EQ(summary["command"], "skein run tiny.yaml");
  EXPECT_EQ(summary["solver_options"]["population"], "8");
  EXPECT_DOUBLE_EQ(summary["metrics"]["score_m"].get<double>(), 1.5);
  EXPECT_TRUE(summary["metrics"]["never_s"].is_null());
  EXPECT_DOUBLE_EQ(summary["min_separation"]["distance_m"].get<double>(), 4.9);
  EXPECT_EQ(summary["decisions"]["solves"], 1);
  EXPECT_EQ(summary["final_states"][1]["name"], "b, the second");
  EXPECT_EQ(testing::read_text(run / "scenario.yaml"), "name: tiny\n");
  // The file is streamed; it is the text summary_json() gives, byte for byte.
  EXPECT_EQ(testing::read_text(run / "summary.json"), summary_json(outcome, "skein run tiny.yaml"));
}

TEST(Recorder, QuotesNamesThatContainCommas) {
  testing::TempDir dir;
  write_run_directory(dir / "run", small_outcome(), "");
  EXPECT_THAT(testing::read_text(dir / "run" / "trajectories.csv"),
              HasSubstr(",\"b, the second\","));
}

TEST(Recorder, ReplacesAPreviousRunAndLeavesNoStagingBehind) {
  testing::TempDir dir;
  const auto run = dir / "run";
  write_run_directory(run, small_outcome(), "first");
  write_run_directory(run, small_outcome(), "second");
  const auto summary = nlohmann::json::parse(testing::read_text(run / "summary.json"));
  EXPECT_EQ(summary["command"], "second");
  int entries = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    ++entries;
    EXPECT_EQ(entry.path().filename(), "run");
  }
  EXPECT_EQ(entries, 1);
}

TEST(Recorder, RefusesToReplaceADirectoryThatIsNotARun) {
  testing::TempDir dir;
  const auto precious = dir / "precious";
  std::filesystem::create_directories(precious);
  testing::write_text(precious / "notes.txt", "keep me");
  try {
    write_run_directory(precious, small_outcome(), "");
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("is not a skein output directory (no summary.json)"));
  }
  EXPECT_EQ(testing::read_text(precious / "notes.txt"), "keep me");
  EXPECT_FALSE(std::filesystem::exists(precious / "summary.json"));
}

TEST(RunRecord, SpreadUsesNearestRank) {
  const Spread s =
      spread_of({5, 1, 4, 2, 3, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20});
  EXPECT_DOUBLE_EQ(s.median, 10.0);
  EXPECT_DOUBLE_EQ(s.p95, 19.0);
  EXPECT_DOUBLE_EQ(s.max, 20.0);
  EXPECT_DOUBLE_EQ(spread_of({}).max, 0.0);
}

TEST(RunRecord, MinSeparationFindsTheClosestPairAndTick) {
  RunOutcome outcome = small_outcome();
  const SeparationSummary s = min_separation(outcome.record);
  EXPECT_DOUBLE_EQ(s.min_distance_m, 4.9);
  EXPECT_DOUBLE_EQ(s.time_s, 0.0);
  EXPECT_EQ(ticks_closer_than(outcome.record, 5.0), 1);
}

TEST(Recorder, OutputDirectoryIsCheckedBeforeAnyWork) {
  testing::TempDir dir;
  EXPECT_NO_THROW(check_run_directory_target(dir / "new" / "run"));
  EXPECT_FALSE(std::filesystem::exists(dir / "new")) << "the check writes nothing";
  try {
    check_run_directory_target("/proc/skein-cannot-write-here");
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("cannot be written"));
  }
  // A name that fits alone but not with the staging directory's ".NAME.tmp-PID-N".
  try {
    check_run_directory_target(dir / std::string(240, 'r'));
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("staging directory"));
  }
  EXPECT_THROW(check_run_directory_target(dir / std::string(300, 'r')), InputError);
  testing::write_text(dir / "file", "x");
  EXPECT_THROW(check_run_directory_target(dir / "file" / "run"), InputError);
  EXPECT_NO_THROW(check_run_directory_target((dir / "run").string() + "/"));  // runs/x/
  const auto leftovers = std::distance(std::filesystem::directory_iterator(dir.path()),
                                       std::filesystem::directory_iterator());
  EXPECT_EQ(leftovers, 1) << "no probe directory is left behind";
}

TEST(Recorder, StaleStagingDirectoriesOfDeadProcessesAreRemoved) {
  testing::TempDir dir;
  // pid 2^22 + 1 is above Linux's largest pid, so no process has it; pid 1 always runs.
  const auto dead = dir / ".run.tmp-4194305-1";
  const auto alive = dir / ".run.tmp-1-1";
  const auto retired = dir / ".other.old-4194305-3";
  // Named like staging, without skein's marker: a user's directory, never touched.
  const auto unmarked = dir / ".run.tmp-4194305-2";
  const auto lookalike = dir / ".run.tmp-4194305-2x";
  for (const auto& path : {dead, alive, retired, unmarked, lookalike}) {
    std::filesystem::create_directories(path);
  }
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  testing::write_text(dead / ".skein-staging", "4194305 " + std::string(host) + "\n");
  testing::write_text(alive / ".skein-staging", "1 " + std::string(host) + "\n");
  testing::write_text(lookalike / ".skein-staging", "4194305 " + std::string(host) + "\n");
  testing::write_text(retired / "summary.json", "{}");
  write_directory_atomically(dir / "run", "summary.json", [](const std::filesystem::path& staging) {
    testing::write_text(staging / "summary.json", "{}");
  });
  EXPECT_FALSE(std::filesystem::exists(dead));
  EXPECT_TRUE(std::filesystem::exists(alive)) << "another skein may still be writing it";
  EXPECT_TRUE(std::filesystem::exists(unmarked));
  EXPECT_TRUE(std::filesystem::exists(lookalike));
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "summary.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / ".skein-staging"));
  // A retired directory of another name is that name's business.
  EXPECT_TRUE(std::filesystem::exists(retired));
  write_directory_atomically(dir / "other", "summary.json", [](const std::filesystem::path& s) {
    testing::write_text(s / "summary.json", "{\"new\": 1}");
  });
  EXPECT_FALSE(std::filesystem::exists(retired));
  EXPECT_EQ(testing::read_text(dir / "other" / "summary.json"), "{\"new\": 1}");
}

TEST(Recorder, AFailedWriteLeavesNothingUnderTheFinalName) {
  testing::TempDir dir;
  EXPECT_THROW(write_directory_atomically(dir / "run", "summary.json",
                                          [](const std::filesystem::path& staging) {
                                            testing::write_text(staging / "half.csv", "1,2");
                                            throw Error("disk full");
                                          }),
               Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace skein
