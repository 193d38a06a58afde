// A run's headline (headline.hpp) as people read it: values rounded to their digits with
// units, undefined values in words; summary.json keeping every number exact; report.html
// leading with the results, then every metric in the plugin's order.
#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "skein/experiment/recorder.hpp"
#include "skein/experiment/result_text.hpp"
#include "skein/experiment/headline.hpp"
#include "outcome_support.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

TEST(ResultText, HeadlineValuesRoundToTheirDigitsWithTheirUnit) {
  EXPECT_EQ(headline_value_text({.label = "stable at", .value = 31.900000000000002, .unit = "s"}),
            "31.9 s");
  EXPECT_EQ(headline_value_text({.label = "d", .value = 1026.024, .unit = "m", .digits = 0}),
            "1026 m");
  EXPECT_EQ(headline_value_text({.label = "e", .value = 4.86535, .unit = "m"}), "4.9 m");
  // The degree sign sits on its number; a tiny negative does not read "-0.0".
  EXPECT_EQ(headline_value_text({.label = "h", .value = -0.0018, .unit = "°"}), "0.0°");
  EXPECT_EQ(headline_value_text({.label = "n", .value = 3.0, .digits = 0}), "3");
}

TEST(ResultText, AnUndefinedHeadlineValueReadsAsItsWords) {
  EXPECT_EQ(headline_value_text({.label = "stable at", .unit = "s"}), "never");
  EXPECT_EQ(headline_value_text({.label = "leader at the destination",
                                 .value = kNan,
                                 .unit = "s",
                                 .if_null = "not reached in the run's 85 s, 815 m to go"}),
            "not reached in the run's 85 s, 815 m to go");
}

TEST(ResultText, MetricValuesReadWithoutBinaryNoise) {
  EXPECT_EQ(metric_value_text(31.900000000000002), "31.9");
  EXPECT_EQ(metric_value_text(78.80000000000001), "78.8");
  EXPECT_EQ(metric_value_text(424.26406871192853), "424.264");
  EXPECT_EQ(metric_value_text(0.0033317), "0.0033317");
  EXPECT_EQ(metric_value_text(12.0), "12");  // counts in full
  EXPECT_EQ(metric_value_text(-0.0), "0");
  EXPECT_EQ(metric_value_text(2345678.9), "2345679");  // no exponent
  EXPECT_EQ(metric_value_text(kNan), "null");          // as summary.json writes it
  EXPECT_EQ(metric_value_text(std::numeric_limits<double>::infinity()), "inf");
}

RunRecord two_agents_closest_at(double distance_m, double time_s) {
  RunRecord r;
  r.agents = {{0, "a", "leader", name_list({"x_m"}), name_list({"u"})},
              {1, "b", "wing", name_list({"x_m"}), name_list({"u"})}};
  r.times_s = {0.0, time_s};
  r.states = {{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)},
              {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)}};
  r.controls = r.states;
  r.positions_m = {{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0)},
                   {Eigen::Vector3d(50, 0, 0), Eigen::Vector3d(distance_m, 0, 0)}};
  return r;
}

TEST(GenericHeadline, IsTheClosestApproachOfAnyTwoAgents) {
  const auto headline = generic_headline(two_agents_closest_at(3.14159, 2.5));
  ASSERT_EQ(headline.size(), 1u);
  EXPECT_EQ(headline[0].label, "closest approach of any two agents");
  EXPECT_EQ(headline[0].value, 3.14159);  // exact; the digits round it for reading
  EXPECT_EQ(headline_value_text(headline[0]), "3.14 m");
  EXPECT_EQ(headline[0].note, "a and b at t = 2.5 s");
  EXPECT_EQ(headline_value_text(generic_headline(two_agents_closest_at(42.26, 1.0))[0]), "42.3 m");
  RunRecord one = two_agents_closest_at(1.0, 1.0);
  one.agents.pop_back();
  one.positions_m.pop_back();
  EXPECT_TRUE(generic_headline(one).empty());
}

// Metrics in an order no sort would give, with values binary floating point cannot hold.
RunOutcome outcome_with_a_headline() {
  RunOutcome outcome = testing::small_outcome();
  outcome.metrics = {{"stable_time_s", 31.900000000000002, "when it became stable"},
                     {"formation_time_s", 78.80000000000001, "when it formed"},
                     {"arrival_time_s", kNan, "first time at the goal (null: never)"},
                     {"a_count", 7.0, "how many"}};
  outcome.headline = {
      {.label = "formation stable at",
       .value = 31.900000000000002,
       .unit = "s",
       .note = "every wing within 5 m of its slot for 5 s",
       .metric = "stable_time_s"},
      {.label = "at the goal",
       .value = kNan,
       .unit = "s",
       .if_null = "not reached in the run's 2.5 s",
       .metric = "arrival_time_s"},
  };
  return outcome;
}

TEST(Report, SummaryJsonKeepsExactValuesAndTheHeadline) {
  testing::TempDir dir;
  const RunOutcome outcome = outcome_with_a_headline();
  write_run_directory(dir / "run", outcome, "skein run tiny.yaml");
  const auto summary = nlohmann::json::parse(testing::read_text(dir / "run" / "summary.json"));
  EXPECT_EQ(summary["metrics"]["stable_time_s"].get<double>(), 31.900000000000002);
  EXPECT_EQ(summary["metrics"]["formation_time_s"].get<double>(), 78.80000000000001);
  EXPECT_TRUE(summary["metrics"]["arrival_time_s"].is_null());
  EXPECT_EQ(summary["metric_meanings"]["a_count"], "how many");
  const auto& headline = summary["headline"];
  ASSERT_EQ(headline.size(), 2u);
  EXPECT_EQ(headline[0]["label"], "formation stable at");
  EXPECT_EQ(headline[0]["value"].get<double>(), 31.900000000000002);
  EXPECT_EQ(headline[0]["unit"], "s");
  EXPECT_EQ(headline[0]["digits"], 1);
  EXPECT_EQ(headline[0]["metric"], "stable_time_s");
  EXPECT_TRUE(headline[1]["value"].is_null());
  EXPECT_EQ(headline[1]["if_null"], "not reached in the run's 2.5 s");
}

TEST(Report, LeadsWithTheResultsThenEveryMetricInThePluginsOrder) {
  testing::TempDir dir;
  write_run_directory(dir / "run", outcome_with_a_headline(), "skein run tiny.yaml");
  const std::string html = testing::read_text(dir / "run" / "report.html");
  EXPECT_TRUE(
      testing::appear_in_order(html, {"<h2>Results</h2>", "<h2>All metrics</h2>", "<h2>Run</h2>"}));
  // The headline in words, rounded, with the metric it reports.
  EXPECT_THAT(html, HasSubstr("<th>formation stable at</th><td class=\"value\">31.9 s</td>"
                              "<td>every wing within 5 m of its slot for 5 s</td>"
                              "<td><code class=\"metric\">stable_time_s</code></td>"));
  EXPECT_THAT(html, HasSubstr("<td class=\"value\">not reached in the run's 2.5 s</td>"));
  // Every metric, as the plugin ordered them (not alphabetically), rounded, with its meaning.
  EXPECT_TRUE(testing::appear_in_order(
      html, {"<h2>All metrics</h2>", "<code>stable_time_s</code>", "<code>formation_time_s</code>",
             "<code>arrival_time_s</code>", "<code>a_count</code>"}));
  EXPECT_THAT(html, HasSubstr("<td class=\"value\">78.8</td><td>when it formed</td>"));
  EXPECT_THAT(html, HasSubstr("<td class=\"value\">null</td><td>first time at the goal (null: "
                              "never)</td>"));
  EXPECT_THAT(html, HasSubstr("<td class=\"value\">7</td>"));
  EXPECT_THAT(html, Not(HasSubstr("31.900000000000002")));
  EXPECT_THAT(html, Not(HasSubstr("78.80000000000001")));
  EXPECT_THAT(html, Not(HasSubstr("n/a")));
}

// A metric a plugin repeats keeps its first place and takes its last value, as a keyed
// assignment would; summary.json holds each name once.
TEST(Report, ARepeatedMetricKeepsItsPlaceAndTakesTheLastValue) {
  testing::TempDir dir;
  RunOutcome outcome = outcome_with_a_headline();
  outcome.metrics.push_back({"stable_time_s", 2.5, "restated"});
  write_run_directory(dir / "run", outcome, "");
  const auto summary =
      nlohmann::ordered_json::parse(testing::read_text(dir / "run" / "summary.json"));
  ASSERT_EQ(summary["metrics"].size(), 4u);
  EXPECT_EQ(summary["metrics"].begin().key(), "stable_time_s");
  EXPECT_EQ(summary["metrics"]["stable_time_s"].get<double>(), 2.5);
  EXPECT_EQ(summary["metric_meanings"]["stable_time_s"], "restated");
}

// A fleet's per-agent metrics (a path length for each of 100 000 vehicles) are written and
// read back in a time linear in their number, in the plugin's order: an ordered object's
// keyed lookup scans, and made this take minutes.
TEST(Report, PerAgentMetricsOfALargeFleetKeepThePluginsOrder) {
  testing::TempDir dir;
  RunOutcome outcome = outcome_with_a_headline();
  for (int i = 30000; i > 0; --i) {
    outcome.metrics.push_back({"path_length_m.uav" + std::to_string(i), i * 0.5, "its path"});
  }
  write_run_directory(dir / "run", outcome, "");
  const auto summary =
      nlohmann::ordered_json::parse(testing::read_text(dir / "run" / "summary.json"));
  EXPECT_EQ(summary["metrics"].size(), 30004u);
  EXPECT_EQ(summary["metrics"].back().get<double>(), 0.5);
  const std::string html = testing::read_text(dir / "run" / "report.html");
  EXPECT_TRUE(testing::appear_in_order(
      html, {"<code>a_count</code>", "<code>path_length_m.uav30000</code>",
             "<code>path_length_m.uav2</code>", "<code>path_length_m.uav1</code>"}));
  EXPECT_THAT(html, HasSubstr("<code>path_length_m.uav1</code></th><td class=\"value\">0.5</td>"
                              "<td>its path</td>"));
}

TEST(Report, ASummaryWithoutAHeadlineHasNoResultsSection) {
  testing::TempDir dir;
  RunOutcome outcome = outcome_with_a_headline();
  outcome.headline.clear();
  write_run_directory(dir / "run", outcome, "");
  const std::string html = testing::read_text(dir / "run" / "report.html");
  EXPECT_THAT(html, Not(HasSubstr("<h2>Results</h2>")));
  EXPECT_THAT(html, HasSubstr("<h2>All metrics</h2>"));
}

}  // namespace
}  // namespace skein
