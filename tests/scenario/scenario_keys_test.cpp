// Scenario keys declared once: the same visit list fills the struct and documents it;
// every reading error names file:line, the key and what would be valid.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework_support.hpp"

#include <optional>
#include <string>
#include <vector>

#include "skein/framework/error.hpp"
#include "skein/scenario/scenario_keys.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;

struct OrbitKeys {
  std::array<double, 2> centre_m{0.0, 0.0};
  double radius_m = 100.0;
  std::string direction = "ccw";
  template <class V>
  void visit(V& v) {
    v("centre_m", centre_m, "[x, y] of the circle, m");
    v("radius_m", radius_m, "R of the circle, m", KeyRules::positive());
    v("direction", direction, "sense of travel", KeyRules::one_of({"ccw", "cw"}));
  }
};

struct RobotKeys {
  std::optional<std::string> name;
  std::array<double, 2> position_m{};
  double mass_kg = 1.0;
  template <class V>
  void visit(V& v) {
    v("name", name, "robot name", KeyRules::defaults_to("r1, r2, ..."));
    v("position_m", position_m, "[x, y] start, m", KeyRules::required_key());
    v("mass_kg", mass_kg, "mass, kg", KeyRules::in(KeyRange::above_to(0.0, 50.0)));
  }
};

struct ProblemKeys {
  double tolerance = 0.01;
  long long count = 3;
  bool aim_ahead = false;
  NameOrReal lambda{"adaptive", std::nullopt};
  Interval band{-1.0, 1.0};
  OrbitKeys orbit;
  std::optional<OrbitKeys> backup;
  std::vector<RobotKeys> robots;
  template <class V>
  void visit(V& v) {
    v("tolerance", tolerance, "a, a fraction of R", KeyRules::in(KeyRange::open(0.0, 1.0)));
    v("count", count, "robots", KeyRules::in(KeyRange::closed(1, 1000)));
    v("aim_ahead", aim_ahead, "aim one step ahead");
    v("lambda", lambda, "lead angle, rad",
      KeyRules::one_of({"adaptive"}).with_range(KeyRange::open(0.0, 3.14159, "(0, pi)")));
    v("band", band, "[min, max] speeds, m/s");
    v.map("orbit", orbit, "the circle");
    v.map("backup", backup, "a second circle");
    v.list("robots", robots, "one entry per robot", KeyRules::entries(1, "robot").as_required());
  }
};

using testing::error_of;

ProblemKeys read(const std::string& text) {
  return read_keys<ProblemKeys>(ScenarioNode::parse_text(text, "p.yaml")["problem"]);
}

std::string read_error(const std::string& text) {
  return error_of([&] { read(text); });
}

TEST(ScenarioKeys, AbsentKeysKeepTheirDefaults) {
  const ProblemKeys keys = read("problem:\n  robots:\n    - {position_m: [1, 2]}\n");
  EXPECT_DOUBLE_EQ(keys.tolerance, 0.01);
  EXPECT_EQ(keys.count, 3);
  EXPECT_FALSE(keys.aim_ahead);
  EXPECT_EQ(keys.lambda.name, "adaptive");
  EXPECT_DOUBLE_EQ(keys.orbit.radius_m, 100.0);
  EXPECT_EQ(keys.orbit.direction, "ccw");
  EXPECT_FALSE(keys.backup.has_value());
  ASSERT_EQ(keys.robots.size(), 1u);
  EXPECT_FALSE(keys.robots[0].name.has_value());
  EXPECT_DOUBLE_EQ(keys.robots[0].position_m[1], 2.0);
  EXPECT_DOUBLE_EQ(keys.robots[0].mass_kg, 1.0);
}

TEST(ScenarioKeys, GivenKeysAreRead) {
  const ProblemKeys keys = read(
      "problem:\n  tolerance: 0.2\n  count: 7\n  aim_ahead: true\n  lambda: 0.5\n"
      "  band: [2, 3]\n  backup: {radius_m: 40, direction: cw}\n"
      "  robots:\n    - {name: a, position_m: [1, 2], mass_kg: 50}\n    - {position_m: [3, 4]}\n");
  EXPECT_DOUBLE_EQ(keys.tolerance, 0.2);
  EXPECT_EQ(keys.count, 7);
  EXPECT_TRUE(keys.aim_ahead);
  ASSERT_TRUE(keys.lambda.number.has_value());
  EXPECT_DOUBLE_EQ(*keys.lambda.number, 0.5);
  EXPECT_DOUBLE_EQ(keys.band.max, 3.0);
  ASSERT_TRUE(keys.backup.has_value());
  EXPECT_DOUBLE_EQ(keys.backup->radius_m, 40.0);
  EXPECT_EQ(keys.backup->direction, "cw");
  ASSERT_EQ(keys.robots.size(), 2u);
  EXPECT_EQ(*keys.robots[0].name, "a");
  EXPECT_DOUBLE_EQ(keys.robots[0].mass_kg, 50.0);
  EXPECT_DOUBLE_EQ(keys.robots[1].position_m[0], 3.0);
}

TEST(ScenarioKeys, AnOutOfRangeValueNamesFileLineKeyAndRange) {
  EXPECT_THAT(read_error("problem:\n  robots: [{position_m: [0, 0]}]\n  tolerance: 1\n"),
              HasSubstr("p.yaml:3: key 'problem.tolerance': must be in (0, 1) (got 1)"));
  EXPECT_THAT(read_error("problem:\n  robots: [{position_m: [0, 0]}]\n  count: 0\n"),
              HasSubstr("p.yaml:3: key 'problem.count': must be in [1, 1000] (got 0)"));
  EXPECT_THAT(read_error("problem:\n  robots: [{position_m: [0, 0]}]\n  orbit: {radius_m: -2}\n"),
              HasSubstr("p.yaml:3: key 'problem.orbit.radius_m': must be > 0 (got -2)"));
  EXPECT_THAT(read_error("problem:\n  robots: [{position_m: [0, 0]}]\n  lambda: 4\n"),
              HasSubstr("key 'problem.lambda': must be in (0, pi) (got 4)"));
  EXPECT_THAT(read_error("problem:\n  robots: [{position_m: [0, 0]}]\n  lambda: fast\n"),
              HasSubstr("key 'problem.lambda': expected 'adaptive' or a real number in (0, pi), "
                        "got 'fast'"));
  EXPECT_THAT(read_error("problem:\n  robots: [{position_m: [0, 0]}]\n  band: [3, 2]\n"),
              HasSubstr("p.yaml:3: key 'problem.band': expected [min, max] with min <= max"));
}

TEST(ScenarioKeys, AnUnknownKeyIsRejectedListingTheValidOnes) {
  EXPECT_THAT(read_error("problem:\n  robots: [{position_m: [0, 0]}]\n  tolerence: 0.1\n"),
              HasSubstr("p.yaml:3: key 'problem.tolerence': unknown key; valid keys here: "
                        "tolerance, count, aim_ahead, lambda, band, orbit, backup, robots"));
  EXPECT_THAT(read_error("problem:\n  robots: [{position_m: [0, 0]}]\n  orbit: {radius: 5}\n"),
              HasSubstr("key 'problem.orbit.radius': unknown key; valid keys here: centre_m, "
                        "radius_m, direction"));
}

TEST(ScenarioKeys, UnknownKeysAreReportedBeforeBadValues) {
  EXPECT_THAT(read_error("problem:\n  robots: [{position_m: [0, 0]}]\n  tolerance: 5\n  x: 1\n"),
              HasSubstr("key 'problem.x': unknown key"));
}

TEST(ScenarioKeys, AStringOutsideItsValidSetListsTheValidValues) {
  EXPECT_THAT(
      read_error("problem:\n  robots: [{position_m: [0, 0]}]\n  orbit: {direction: up}\n"),
      HasSubstr("p.yaml:3: key 'problem.orbit.direction': unknown direction 'up'; valid: ccw, cw"));
}

TEST(ScenarioKeys, AListEntryErrorNamesTheEntryIndex) {
  const std::string two_robots = "problem:\n  robots:\n    - {position_m: [0, 0]}\n";
  EXPECT_THAT(read_error(two_robots + "    - {position_m: [0, 0], mass_kg: 60}\n"),
              HasSubstr("p.yaml:4: key 'problem.robots[1].mass_kg': must be in (0, 50] (got 60)"));
  EXPECT_THAT(read_error(two_robots + "    - {position_m: [0, 0], speed: 1}\n"),
              HasSubstr("key 'problem.robots[1].speed': unknown key; valid keys here: name, "
                        "position_m, mass_kg"));
  EXPECT_THAT(read_error(two_robots + "    - {name: b}\n"),
              HasSubstr("key 'problem.robots[1]': missing required key 'position_m'"));
  EXPECT_THAT(read_error("problem:\n  robots: []\n"),
              HasSubstr("key 'problem.robots': needs at least one robot"));
  EXPECT_THAT(read_error("problem:\n  tolerance: 0.1\n"),
              HasSubstr("key 'problem': missing required key 'robots'"));
}

TEST(ScenarioKeys, DescribeListsEveryKeyWithDefaultRangeAndMeaning) {
  const auto keys = describe_keys<ProblemKeys>();
  const auto find = [&](const std::string& name) {
    for (const auto& key : keys) {
      if (key.key == name) return key;
    }
    ADD_FAILURE() << "no key " << name;
    return ScenarioKey{};
  };
  std::vector<std::string> names;
  for (const auto& key : keys) names.push_back(key.key);
  EXPECT_THAT(names, ::testing::ElementsAre(
                         "tolerance", "count", "aim_ahead", "lambda", "band", "orbit",
                         "orbit.centre_m", "orbit.radius_m", "orbit.direction", "backup",
                         "backup.centre_m", "backup.radius_m", "backup.direction", "robots",
                         "robots[].name", "robots[].position_m", "robots[].mass_kg"));
  const ScenarioKey tolerance = find("tolerance");
  EXPECT_EQ(tolerance.type, "real");
  EXPECT_EQ(tolerance.default_value, "0.01");
  EXPECT_EQ(tolerance.valid, "in (0, 1)");
  EXPECT_EQ(tolerance.meaning, "a, a fraction of R");
  EXPECT_EQ(find("count").valid, "in [1, 1000]");
  EXPECT_EQ(find("lambda").default_value, "adaptive");
  EXPECT_EQ(find("lambda").valid, "adaptive, or a real in (0, pi)");
  EXPECT_EQ(find("band").default_value, "[-1, 1]");
  EXPECT_EQ(find("orbit.direction").valid, "ccw, cw");
  EXPECT_EQ(find("orbit.centre_m").type, "[2 reals]");
  EXPECT_EQ(find("robots").type, "list");
  EXPECT_EQ(find("robots").default_value, "required");
  EXPECT_EQ(find("robots").valid, "at least 1");
  EXPECT_EQ(find("robots[].name").default_value, "r1, r2, ...");
  EXPECT_EQ(find("robots[].position_m").default_value, "required");
  EXPECT_EQ(find("robots[].mass_kg").valid, "in (0, 50]");
}

struct SpeedEntry {
  double speed_mps = 1.0;
  template <class V>
  void visit(V& v) {
    v("speed_mps", speed_mps, "speed");
  }
};
struct DefaultsAndEntries {
  SpeedEntry defaults;
  std::vector<SpeedEntry> entries;
  template <class V>
  void visit(V& v) {
    v.map("defaults", defaults, "every entry's defaults");
    v.list("entries", entries, "entries", KeyRules::none(), defaults);
  }
};

TEST(ScenarioKeys, AListEntryStartsFromItsPrototype) {
  const auto node = ScenarioNode::parse_text(
      "defaults: {speed_mps: 7}\nentries: [{}, {speed_mps: 2}]\n", "p.yaml");
  const auto keys = read_keys<DefaultsAndEntries>(node);
  ASSERT_EQ(keys.entries.size(), 2u);
  EXPECT_DOUBLE_EQ(keys.entries[0].speed_mps, 7.0);
  EXPECT_DOUBLE_EQ(keys.entries[1].speed_mps, 2.0);
}

}  // namespace
}  // namespace skein
