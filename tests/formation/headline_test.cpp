// The formation plugin's headline (formation_headline.cpp) from given metrics: what it
// says when the formation never became stable, did not hold or the leader arrived; that
// metrics it does not know are ignored and a metric the run lacks leaves its line out.
#include <limits>
#include <stdexcept>
#include <memory>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "skein/experiment/headline.hpp"
#include "skein/experiment/result_text.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "test_support.hpp"

namespace skein::formation {
namespace {

using ::testing::ElementsAre;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The formation instance of a scenario, as the headline source it also is (headline.hpp).
std::shared_ptr<const HeadlineSource> instance_of(const std::string& scenario_file) {
  const Scenario scenario = load_scenario(testing::source_path(scenario_file));
  const PluginContext context{scenario.horizon, scenario.duration_s, scenario.seed};
  std::shared_ptr<const ProblemInstance> instance =
      plugins::builtin_plugins().get(scenario.plugin).build(*scenario.problem, context);
  const auto* source = dynamic_cast<const HeadlineSource*>(instance.get());
  if (!source) throw std::logic_error("the formation instance supplies no headline");
  return {instance, source};
}

// The headline reads only the run's times from the record.
RunRecord ticks_until(double end_s) {
  RunRecord record;
  for (int t = 0; t <= static_cast<int>(end_s * 10.0 + 0.5); ++t)
    record.times_s.push_back(t / 10.0);
  return record;
}

struct Line {
  std::string label;
  std::string value;
  std::string note;
  bool operator==(const Line&) const = default;
};
std::ostream& operator<<(std::ostream& out, const Line& line) {
  return out << "{" << line.label << " | " << line.value << " | " << line.note << "}";
}

std::vector<Line> lines_of(const std::vector<HeadlineResult>& headline) {
  std::vector<Line> out;
  for (const auto& result : headline) {
    out.push_back({result.label, headline_value_text(result), result.note});
  }
  return out;
}

// A mission's metrics as formation_metrics names them, never stable, never arrived, plus
// one it does not know.
std::vector<Metric> unstable_mission() {
  return {{"min_separation_m", kNan, ""},
          {"ticks_below_D", 0.0, ""},
          {"leader_arrival_time_s", kNan, ""},
          {"leader_distance_to_destination_m", 814.937, ""},
          {"leader_heading_error_deg", 12.345, ""},
          {"stable_time_s", kNan, ""},
          {"stable_distance_m", kNan, ""},
          {"max_wing_error_after_stable_m", kNan, ""},
          {"ticks_out_of_tolerance_after_stable", kNan, ""},
          {"assembly_end_time_s", kNan, ""},
          {"exit_phase_time_s", 3.0, "a metric the headline does not know"}};
}

void set(std::vector<Metric>& metrics, const std::string& name, double value) {
  for (auto& metric : metrics) {
    if (metric.name == name) metric.value = value;
  }
}

TEST(FormationHeadline, AMissionThatNeverFormedSaysSoInWords) {
  const auto instance = instance_of("scenarios/paper-sim3.yaml");
  EXPECT_THAT(
      lines_of(instance->headline(ticks_until(85.0), unstable_mission())),
      ElementsAre(
          Line{"formation left the orbit at", "never in the run's 85 s",
               "together; DMPC then flies the wings to their slots"},
          Line{"formation stable at", "never in the run's 85 s",
               "every wing within 5 m of its slot for 5 s"},
          Line{"closest airborne pair", "no two vehicles were airborne together", ""},
          Line{"leader at the destination", "not reached in the run's 85 s, 815 m to go", ""},
          Line{"leader's heading at the end", "12.3°", "off the bearing to the destination"}));
}

TEST(FormationHeadline, SaysWhetherTheFormationHeldAndWhenTheLeaderArrived) {
  const auto instance = instance_of("scenarios/paper-sim3.yaml");
  std::vector<Metric> metrics = unstable_mission();
  set(metrics, "stable_time_s", 30.6);
  set(metrics, "stable_distance_m", 98.76);
  set(metrics, "max_wing_error_after_stable_m", 7.26);
  set(metrics, "ticks_out_of_tolerance_after_stable", 12.0);
  set(metrics, "leader_arrival_time_s", 70.26);
  set(metrics, "leader_distance_to_destination_m", 12.34);
  set(metrics, "min_separation_m", 4.04);
  set(metrics, "ticks_below_D", 3.0);
  const auto lines = lines_of(instance->headline(ticks_until(85.0), metrics));
  ASSERT_EQ(lines.size(), 7u);
  // Under 100 m a distance keeps its tenths.
  EXPECT_EQ(lines[2], (Line{"leader's distance from take-off then", "98.8 m", ""}));
  EXPECT_EQ(lines[3], (Line{"largest wing error after that", "7.3 m",
                            "it did not hold: a wing 5 m or more off at 12 ticks (1.2 s)"}));
  EXPECT_EQ(lines[4], (Line{"closest airborne pair", "4.0 m",
                            "closer than the collision radius D, 5 m, at 3 ticks"}));
  EXPECT_EQ(lines[5], (Line{"leader at the destination", "70.3 s",
                            "within 100 m; 12.3 m from it at the end"}));
}

TEST(FormationHeadline, AMetricTheRunLacksLeavesItsLineOut) {
  const auto instance = instance_of("scenarios/paper-sim3.yaml");
  const std::vector<Metric> metrics{{"stable_time_s", 30.6, ""}, {"something_new_s", 1.0, ""}};
  const auto headline = instance->headline(ticks_until(85.0), metrics);
  ASSERT_EQ(headline.size(), 1u);
  EXPECT_EQ(headline[0].metric, "stable_time_s");
  EXPECT_EQ(headline_value_text(headline[0]), "30.6 s");
}

TEST(FormationHeadline, AReconfigurationSaysWhenItFormedAndHowClose) {
  const auto instance = instance_of("scenarios/paper-sim2.yaml");
  const std::vector<Metric> never{{"formation_time_s", kNan, ""},
                                  {"final_max_wing_error_m", 123.456, ""},
                                  {"min_separation_m", 69.28, ""},
                                  {"ticks_below_D", 0.0, ""}};
  EXPECT_THAT(
      lines_of(instance->headline(ticks_until(40.0), never)),
      ElementsAre(Line{"formation formed at", "never in the run's 40 s",
                       "summed wing error below 30 m from then on"},
                  Line{"largest wing error at the end", "123 m", ""},
                  Line{"closest pair", "69.3 m", "never closer than the collision radius D, 5 m"}));
}

TEST(FormationHeadline, AnAssemblyRunLeavesTheHeadlineToTheFramework) {
  const auto instance = instance_of("scenarios/fig2-fixed-vs-adaptive.yaml");
  EXPECT_TRUE(instance->headline(ticks_until(10.0), {{"min_separation_m", 3.0, ""}}).empty());
}

}  // namespace
}  // namespace skein::formation
