// The scenario's `faults:` map (read_faults, skein/scenario/fault_keys.hpp): every key read, and
// errors that name the file, line, key and range.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "skein/framework/error.hpp"
#include "skein/framework/loop/fault_model.hpp"
#include "skein/scenario/fault_keys.hpp"
#include "skein/scenario/scenario_node.hpp"
#include "framework_support.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;
using testing::error_of;

const std::vector<std::string> kNames{"uav1", "uav2", "uav3", "uav4"};
const std::vector<std::string> kRoles{"leader", "wing", "wing", "wing"};

FaultModel model(FaultSettings settings, std::uint64_t seed = 7) {
  return FaultModel(std::move(settings), seed, kNames, kRoles);
}

FaultSettings faults_of(const std::string& text) {
  return read_faults(ScenarioNode::parse_text(text, "f.yaml")["faults"]);
}

std::string faults_error(const std::string& text) {
  return error_of([&] { faults_of(text); });
}

TEST(FaultKeys, AFullFaultsMapIsRead) {
  const FaultSettings settings = faults_of(
      "faults:\n"
      "  message_loss_probability: 0.3\n"
      "  delay_steps: 1\n"
      "  dropouts: [{agent: uav3, time_s: 20}]\n"
      "  leader_loss_s: 30\n"
      "  solver_failure_probability: 0.1\n");
  EXPECT_DOUBLE_EQ(settings.message_loss_probability, 0.3);
  EXPECT_EQ(settings.delay_steps, 1);
  ASSERT_EQ(settings.dropouts.size(), 1u);
  EXPECT_EQ(settings.dropouts[0].agent, "uav3");
  EXPECT_DOUBLE_EQ(settings.dropouts[0].time_s, 20.0);
  ASSERT_TRUE(settings.leader_loss_s.has_value());
  EXPECT_DOUBLE_EQ(*settings.leader_loss_s, 30.0);
  EXPECT_DOUBLE_EQ(settings.solver_failure_probability, 0.1);
  EXPECT_EQ(describe(settings),
            "30 % message loss, 1-step delay, uav3 drops out at 20 s, leader lost at 30 s, "
            "10 % of solves fail");
}

TEST(FaultKeys, AnEmptyMapIsNoFault) {
  const FaultSettings settings = faults_of("faults: {}\n");
  EXPECT_FALSE(model(settings).any());
  EXPECT_EQ(describe(settings), "no faults");
  EXPECT_EQ(faults_of("faults: {dropouts: []}\n").dropouts.size(), 0u);
}

TEST(FaultKeys, AnUnknownAgentInAScenarioNamesItsFileAndLine) {
  const FaultSettings settings = faults_of(
      "faults:\n"
      "  dropouts:\n"
      "    - {agent: uav2, time_s: 3}\n"
      "    - {agent: uav7, time_s: 4}\n");
  EXPECT_EQ(error_of([&] { model(settings); }),
            "f.yaml:4: key 'faults.dropouts[1].agent': unknown agent 'uav7'; valid: uav1, uav2, "
            "uav3, uav4");
  const FaultSettings leaderless = faults_of("faults:\n  leader_loss_s: 5\n");
  EXPECT_THAT(error_of([&] { FaultModel(leaderless, 1, {"r1"}, {"robot"}); }),
              HasSubstr("f.yaml:2: key 'faults.leader_loss_s': a leader loss needs exactly one"));
}

TEST(FaultKeys, OutOfRangeValuesNameFileLineKeyAndRange) {
  EXPECT_THAT(faults_error("faults:\n  message_loss_probability: 1.5\n"),
              HasSubstr("f.yaml:2: key 'faults.message_loss_probability': must be in [0, 1] "
                        "(got 1.5)"));
  EXPECT_THAT(faults_error("faults:\n  solver_failure_probability: -0.1\n"),
              HasSubstr("f.yaml:2: key 'faults.solver_failure_probability': must be in [0, 1] "
                        "(got -0.1)"));
  EXPECT_THAT(faults_error("faults:\n  delay_steps: 21\n"),
              HasSubstr("f.yaml:2: key 'faults.delay_steps': must be in [0, 20] (got 21)"));
  EXPECT_THAT(faults_error("faults:\n  delay_steps: -1\n"),
              HasSubstr("key 'faults.delay_steps': must be in [0, 20] (got -1)"));
  EXPECT_THAT(faults_error("faults:\n  delay_steps: 1.5\n"),
              HasSubstr("f.yaml:2: key 'faults.delay_steps': expected an integer"));
  EXPECT_THAT(faults_error("faults:\n  leader_loss_s: -3\n"),
              HasSubstr("f.yaml:2: key 'faults.leader_loss_s': must be >= 0 (got -3)"));
  EXPECT_THAT(faults_error("faults:\n  leader_loss_s: .inf\n"),
              HasSubstr("f.yaml:2: key 'faults.leader_loss_s'"));
  EXPECT_THAT(faults_error("faults:\n  dropouts:\n    - {agent: uav1, time_s: -1}\n"),
              HasSubstr("f.yaml:3: key 'faults.dropouts[0].time_s': must be >= 0 (got -1)"));
  EXPECT_THAT(faults_error("faults:\n  dropouts:\n    - {agent: uav1, time_s: nan}\n"),
              HasSubstr("f.yaml:3: key 'faults.dropouts[0].time_s'"));
}

TEST(FaultKeys, MissingAndUnknownKeysAreNamed) {
  EXPECT_THAT(faults_error("faults:\n  dropouts:\n    - {agent: uav1}\n"),
              HasSubstr("key 'faults.dropouts[0]': missing required key 'time_s'"));
  EXPECT_THAT(faults_error("faults:\n  dropouts:\n    - {time_s: 4}\n"),
              HasSubstr("key 'faults.dropouts[0]': missing required key 'agent'"));
  EXPECT_THAT(faults_error("faults:\n  dropouts:\n    - {agent: uav1, time: 4}\n"),
              HasSubstr("f.yaml:3: key 'faults.dropouts[0].time': unknown key; valid keys here: "
                        "agent, time_s"));
  EXPECT_THAT(faults_error("faults:\n  loss_probability: 0.3\n"),
              HasSubstr("f.yaml:2: key 'faults.loss_probability': unknown key; valid keys here: "
                        "message_loss_probability, delay_steps, dropouts, leader_loss_s, "
                        "solver_failure_probability"));
  EXPECT_THAT(faults_error("faults: 0.3\n"), HasSubstr("key 'faults': expected a map of keys"));
  EXPECT_THAT(faults_error("faults:\n  dropouts: {agent: uav1, time_s: 4}\n"),
              HasSubstr("f.yaml:2: key 'faults.dropouts': expected a list"));
}

TEST(FaultKeys, DescribeListsFaultsAndEveryKeyUnderIt) {
  const auto keys = fault_keys();
  std::vector<std::string> names;
  for (const auto& key : keys) names.push_back(key.key);
  EXPECT_THAT(names, ::testing::ElementsAre(
                         "faults", "faults.message_loss_probability", "faults.delay_steps",
                         "faults.dropouts", "faults.dropouts[].agent", "faults.dropouts[].time_s",
                         "faults.leader_loss_s", "faults.solver_failure_probability"));
  const auto find = [&](const std::string& name) {
    for (const auto& key : keys) {
      if (key.key == name) return key;
    }
    ADD_FAILURE() << "no key " << name;
    return ScenarioKey{};
  };
  EXPECT_EQ(find("faults").type, "map");
  EXPECT_EQ(find("faults").default_value, "none");
  EXPECT_EQ(find("faults.message_loss_probability").valid, "in [0, 1]");
  EXPECT_EQ(find("faults.message_loss_probability").default_value, "0");
  EXPECT_EQ(find("faults.delay_steps").type, "integer");
  EXPECT_EQ(find("faults.delay_steps").valid, "in [0, 20]");
  EXPECT_EQ(find("faults.dropouts").type, "list");
  EXPECT_EQ(find("faults.dropouts[].agent").default_value, "required");
  EXPECT_EQ(find("faults.dropouts[].time_s").valid, ">= 0");
  EXPECT_EQ(find("faults.leader_loss_s").default_value, "none");
}

TEST(FaultKeys, DescribeWritesEachFaultInWords) {
  FaultSettings settings;
  settings.message_loss_probability = 0.05;
  EXPECT_EQ(describe(settings), "5 % message loss");
  settings.delay_steps = 2;
  settings.dropouts = {{"uav3", 20.0, ""}, {"uav4", 12.5, ""}};
  EXPECT_EQ(describe(settings),
            "5 % message loss, 2-step delay, uav3 drops out at 20 s, uav4 drops out at 12.5 s");
}

}  // namespace
}  // namespace skein
