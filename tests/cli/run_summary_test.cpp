// The README's first run, `skein run scenarios/paper-sim3.yaml`: its summary and
// report.html lead with the mission's results in words, rounded, with units; every metric
// follows, exact in summary.json. The expected lines are paper-sim3's with seed 1 as
// skein flies it today: a change to the mission or the solver that moves them shows here.
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "framework_support.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::run_skein;

std::vector<std::string> lines_between(const std::string& text, const std::string& first,
                                       const std::string& last) {
  std::vector<std::string> out;
  bool inside = false;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line == last) break;
    if (inside) out.push_back(line);
    inside = inside || line == first;
  }
  return out;
}

class PaperSim3 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    directory_ = new testing::TempDir;
    const auto result = run_skein("run " + testing::source_path("scenarios/paper-sim3.yaml") +
                                  " --out " + (*directory_ / "run").string() + " --quiet");
    status_ = result.status;
    out_ = result.out;
    err_ = result.err;
  }
  static void TearDownTestSuite() {
    delete directory_;
    directory_ = nullptr;
  }
  static std::filesystem::path run() { return *directory_ / "run"; }

  static inline testing::TempDir* directory_ = nullptr;
  static inline int status_ = -1;
  static inline std::string out_;
  static inline std::string err_;
};

// The results block README.md quotes for its first run, as printed (its four-space
// indent off).
std::vector<std::string> readme_results() {
  std::vector<std::string> out;
  bool inside = false;
  std::istringstream in(testing::read_text(testing::source_path("README.md")));
  for (std::string line; std::getline(in, line);) {
    if (inside && line.rfind("      ", 0) != 0) break;
    if (inside) out.push_back(line.substr(4));
    inside = inside || line == "    results";
  }
  return out;
}

TEST_F(PaperSim3, TheSummaryLeadsWithTheResultsInWords) {
  ASSERT_EQ(status_, 0) << err_;
  const std::string all = "all metrics (rounded; exact in summary.json)";
  const std::vector<std::string> results = lines_between(out_, "results", all);
  EXPECT_EQ(
      results,
      (std::vector<std::string>{
          "  formation left the orbit at           19.5 s  (together; DMPC then flies the "
          "wings to their slots)",
          "  formation stable at                   30.6 s  (every wing within 5 m of its "
          "slot for 5 s)",
          "  leader's distance from take-off then  1026 m",
          "  largest wing error after that         4.9 m   (it held: every wing within 5 m "
          "to the end)",
          "  closest airborne pair                 22.0 m  (never closer than the collision "
          "radius D, 5 m)",
          "  leader at the destination             not reached in the run's 85 s, 815 m to go",
          "  leader's heading at the end           0.0°    (off the bearing to the "
          "destination)",
      }));
  // README.md shows the newcomer exactly this.
  EXPECT_EQ(readme_results(), results);
  // The framework's closest pair of any two vehicles (0 m on the runway at t = 0) is gone.
  EXPECT_THAT(out_, Not(HasSubstr("\nclosest ")));
  EXPECT_THAT(out_, Not(HasSubstr("n/a")));
  EXPECT_THAT(out_, Not(HasSubstr("nan")));
  // Every metric follows, in the plugin's order, rounded for reading.
  const auto metrics = lines_between(out_, all, "");
  ASSERT_GT(metrics.size(), 30u);
  EXPECT_EQ(metrics.front(), "  initial_summed_error_m               424.264");
  EXPECT_THAT(out_, HasSubstr("\n  stable_time_s                        30.6\n"));
  EXPECT_THAT(out_, HasSubstr("\n  leader_arrival_time_s                null\n"));
}

TEST_F(PaperSim3, SummaryJsonKeepsTheExactValuesTheHeadlineRounds) {
  ASSERT_EQ(status_, 0) << err_;
  const auto summary = nlohmann::json::parse(testing::read_text(run() / "summary.json"));
  const auto& headline = summary["headline"];
  ASSERT_EQ(headline.size(), 7u);
  for (const auto& result : headline) {
    const std::string metric = result["metric"];
    ASSERT_TRUE(summary["metrics"].contains(metric)) << metric;
    EXPECT_EQ(result["value"], summary["metrics"][metric]) << metric;
  }
  EXPECT_EQ(headline[2]["metric"], "stable_distance_m");
  EXPECT_NEAR(headline[2]["value"].get<double>(), 1026.0, 0.5);
  EXPECT_NE(headline[2]["value"].get<double>(), 1026.0);  // exact, not the rounded text
  EXPECT_TRUE(summary["metrics"]["leader_arrival_time_s"].is_null());
}

TEST_F(PaperSim3, TheReportLeadsWithTheResults) {
  ASSERT_EQ(status_, 0) << err_;
  const std::string html = testing::read_text(run() / "report.html");
  EXPECT_THAT(html, HasSubstr("<th>formation stable at</th><td class=\"value\">30.6 s</td>"));
  EXPECT_THAT(html,
              HasSubstr("<td class=\"value\">not reached in the run's 85 s, 815 m to go</td>"));
  // The results first, then the metrics in the plugin's order (not alphabetical).
  EXPECT_TRUE(testing::appear_in_order(
      html, {"<h2>Results</h2>", "<h2>All metrics</h2>", "<code>initial_summed_error_m</code>",
             "<code>formation_time_s</code>", "<code>assembly_end_time_s</code>"}));
}

}  // namespace
}  // namespace skein
