// ScenarioNode on hostile input: duplicate keys, --set paths, binary and huge values,
// numbers past their type's range. Every message keeps "file:line: key 'a.b': what".
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework_support.hpp"

#include <string>

#include "skein/framework/error.hpp"
#include "skein/scenario/scenario_node.hpp"

namespace skein {
namespace {

using ::testing::EndsWith;
using ::testing::HasSubstr;
using ::testing::Not;

using testing::error_of;

std::string parse_error(const std::string& text) {
  return error_of([&] { ScenarioNode::parse_text(text, "x.yaml"); });
}

std::string set_error(const std::string& text, const std::string& assignment) {
  ScenarioNode root = ScenarioNode::parse_text(text, "x.yaml");
  return error_of([&] { root.apply_override(assignment); });
}

// --- duplicate keys ---------------------------------------------------------------

TEST(ScenarioNodeKeys, ADuplicateTopLevelKeyNamesBothLines) {
  EXPECT_EQ(parse_error("seed: 1\nplugin: formation\nseed: 2\n"),
            "x.yaml:3: key 'seed': duplicate key; first given at line 1");
}

TEST(ScenarioNodeKeys, ADuplicateNestedKeyNamesItsPathAndBothLines) {
  EXPECT_EQ(parse_error("name: a\nhorizon:\n  dt_s: 0.5\n  steps: 4\n  x: 1\n  steps: 5\n"),
            "x.yaml:6: key 'horizon.steps': duplicate key; first given at line 4");
  EXPECT_EQ(parse_error("problem:\n  vehicles:\n    - {id: 1, speed: 2}\n    - {id: 1, id: 3}\n"),
            "x.yaml:4: key 'problem.vehicles[1].id': duplicate key; first given at line 4");
  EXPECT_EQ(parse_error("costs: {a: 1,\n  b: 2,\n  a: 3}\n"),
            "x.yaml:3: key 'costs.a': duplicate key; first given at line 1");
}

TEST(ScenarioNodeKeys, EqualKeysInDifferentMapsAreFine) {
  EXPECT_EQ(parse_error("a: {x: 1}\nb: {x: 2}\nc: [{x: 1}, {x: 2}]\n"), "no error");
}

TEST(ScenarioNodeKeys, AKeyMustBeASingleName) {
  EXPECT_EQ(parse_error("horizon:\n  ? [a, b]\n  : 1\n"),
            "x.yaml:2: key 'horizon': a key must be a single name, got a list");
  EXPECT_EQ(parse_error("? {a: 1}\n: 2\n"), "x.yaml:1: a key must be a single name, got a map");
}

TEST(ScenarioNodeKeys, AnAliasBombIsCheckedOnceNotExpanded) {
  // Each level doubles: expanded, the last list would hold 2^40 entries.
  std::string text = "l0: &l0 [{a: 1}, {b: 2}]\n";
  for (int level = 1; level <= 40; ++level) {
    text += "l" + std::to_string(level) + ": &l" + std::to_string(level) + " [*l" +
            std::to_string(level - 1) + ", *l" + std::to_string(level - 1) + "]\n";
  }
  EXPECT_EQ(parse_error(text), "no error");
  EXPECT_EQ(parse_error("base: &b {x: 1, y: 2}\nuse: [*b, *b, {x: 3, x: 4}]\n"),
            "x.yaml:2: key 'use[2].x': duplicate key; first given at line 2");
}

TEST(ScenarioNodeKeys, ADuplicateKeyInASetValueIsAnError) {
  EXPECT_EQ(set_error("a: 1\n", "b={x: 1, x: 2}"),
            "x.yaml (--set on the command line): key 'b.x': duplicate key in the same map");
}

// --- --set paths --------------------------------------------------------------------

const char* const kLists = R"(problem:
  vehicles:
    - {name: a, speed_mps: 1}
    - {name: b, speed_mps: 2}
  grid: [[1, 2], [3, 4]]
  empty: []
  scalar: 5
)";

TEST(ScenarioNodeSet, AnIndexPicksAnEntryOfAnExistingList) {
  ScenarioNode root = ScenarioNode::parse_text(kLists, "x.yaml");
  root.apply_override("problem.vehicles[1].speed_mps=10");
  root.apply_override("problem.grid[1][0]=30");
  root.apply_override("problem.vehicles[0]={name: z, speed_mps: 7}");
  EXPECT_DOUBLE_EQ(root["problem"]["vehicles"].at(1)["speed_mps"].as_double(), 10.0);
  EXPECT_DOUBLE_EQ(root["problem"]["vehicles"].at(0)["speed_mps"].as_double(), 7.0);
  EXPECT_EQ(root["problem"]["vehicles"].at(0)["name"].as_string(), "z");
  EXPECT_EQ(root["problem"]["grid"].at(1).as_doubles(), (std::vector<double>{30, 4}));
  EXPECT_EQ(root["problem"]["vehicles"].size(), 2u);
  // The values set say where they came from; their neighbours keep their lines.
  EXPECT_EQ(error_of([&] { root["problem"]["vehicles"].at(1)["speed_mps"].as_int(); }), "no error");
  EXPECT_EQ(error_of([&] { root["problem"]["vehicles"].at(1)["name"].as_int(); }),
            "x.yaml:4: key 'problem.vehicles[1].name': expected an integer, got 'b'");
  root.apply_override("problem.vehicles[1].speed_mps=fast");
  EXPECT_EQ(error_of([&] { root["problem"]["vehicles"].at(1)["speed_mps"].as_double(); }),
            "x.yaml (--set on the command line): key 'problem.vehicles[1].speed_mps': "
            "expected a real number, got 'fast'");
}

TEST(ScenarioNodeSet, AnIndexOutOfRangeSaysWhichEntriesExist) {
  EXPECT_THAT(set_error(kLists, "problem.vehicles[2].speed_mps=1"),
              HasSubstr("--set 'problem.vehicles[2].speed_mps': 'problem.vehicles' has 2 "
                        "entries, [0] to [1]; there is no [2]"));
  EXPECT_THAT(set_error(kLists, "problem.empty[0]=1"),
              HasSubstr("'problem.empty' has 0 entries; there is no [0]"));
}

TEST(ScenarioNodeSet, AnIndexIntoSomethingElseSaysWhatItIs) {
  EXPECT_THAT(set_error(kLists, "problem.scalar[0]=1"),
              HasSubstr("'problem.scalar' is not a list (it is a single value), so [0] picks "
                        "nothing"));
  EXPECT_THAT(set_error(kLists, "problem[0].x=1"),
              HasSubstr("'problem' is not a list (it is a map), so [0] picks nothing"));
  EXPECT_THAT(set_error(kLists, "problem.missing[0]=1"),
              HasSubstr("'problem.missing' is not in the scenario; [N] picks an entry of an "
                        "existing list"));
  EXPECT_THAT(set_error(kLists, "problem.vehicles.speed_mps=1"),
              HasSubstr("'problem.vehicles' is not a map of keys (it is a list)"));
  EXPECT_THAT(set_error(kLists, "problem.vehicles[0].name.first=1"),
              HasSubstr("'problem.vehicles[0].name' is not a map of keys (it is a single value)"));
}

TEST(ScenarioNodeSet, MalformedPathsSayWhatIsValid) {
  const std::string help =
      "--set takes key.path=value, keys joined by single dots, a list entry "
      "as key[N] (e.g. horizon.steps=8, problem.vehicles[0].speed_mps=10)";
  EXPECT_EQ(set_error(kLists, "problem..x=1"),
            "--set 'problem..x': empty key at character 9; " + help);
  EXPECT_EQ(set_error(kLists, "problem.=1"), "--set 'problem.': the path ends with '.'; " + help);
  EXPECT_EQ(set_error(kLists, ".problem=1"),
            "--set '.problem': the path starts with an empty key; " + help);
  EXPECT_THAT(set_error(kLists, "problem.vehicles[x].a=1"),
              HasSubstr("a list index is a whole number in brackets, like [0], at character 17"));
  EXPECT_THAT(set_error(kLists, "problem.vehicles[-1].a=1"),
              HasSubstr("a list index is a whole number in brackets"));
  EXPECT_THAT(set_error(kLists, "problem.vehicles[0=1"),
              HasSubstr("a list index is a whole number in brackets"));
  EXPECT_THAT(set_error(kLists, "problem.vehicles[0]x=1"),
              HasSubstr("expected '.' or '[' at character 20, got 'x'"));
  EXPECT_THAT(set_error(kLists, "problem.vehicles]=1"),
              HasSubstr("expected '.' or '[' at character 17, got ']'"));
}

TEST(ScenarioNodeSet, AnAssignmentNeedsAKeyAndAnEquals) {
  EXPECT_THAT(set_error(kLists, "horizon"),
              HasSubstr("--set expects key=value (got 'horizon', which has no '=')"));
  EXPECT_THAT(set_error(kLists, "=3"),
              HasSubstr("--set expects key=value (got '=3', with no key before '=')"));
  // Everything after the first '=' is the value.
  ScenarioNode root = ScenarioNode::parse_text(kLists, "x.yaml");
  root.apply_override("name=a=b");
  EXPECT_EQ(root["name"].as_string(), "a=b");
}

TEST(ScenarioNodeSet, AnEmptyMapOnTheWayBecomesAMap) {
  ScenarioNode root = ScenarioNode::parse_text("costs:\nname: x\n", "x.yaml");
  root.apply_override("costs.a.b=2");
  EXPECT_DOUBLE_EQ(root["costs"]["a"]["b"].as_double(), 2.0);
}

TEST(ScenarioNodeSet, ABinaryOrMalformedValueIsRefusedWithoutEchoingItRaw) {
  EXPECT_EQ(set_error(kLists, std::string("name=ab\x01", 8)),
            "--set 'name': the value is not UTF-8 text: byte \\x01 at column 3");
  EXPECT_THAT(set_error(kLists, "name=[1, 2"), HasSubstr("--set 'name': '[1, 2' is not a valid "
                                                         "YAML value: "));
  EXPECT_THAT(set_error(kLists, "problem.scalar.x\x07=1"),
              HasSubstr("--set 'problem.scalar.x\\x07': 'problem.scalar' is not a map of keys"));
}

// --- what messages echo -------------------------------------------------------------

TEST(QuoteInput, EscapesWhatATerminalWouldNotShowAsItself) {
  EXPECT_EQ(quote_input("plain text"), "'plain text'");
  EXPECT_EQ(quote_input(std::string("a\0b\x7f\n\t", 6)), "'a\\x00b\\x7F\\x0A\\x09'");
  EXPECT_EQ(quote_input("\x1b]0;title\x07"), "'\\x1B]0;title\\x07'");
  // Well-formed UTF-8 stays; malformed bytes, C1 controls and direction overrides do not.
  EXPECT_EQ(quote_input("caf\xc3\xa9 \xe2\x86\x92"), "'caf\xc3\xa9 \xe2\x86\x92'");
  EXPECT_EQ(quote_input("\xff\xc3(\xc2\x85"), "'\\xFF\\xC3(\\xC2\\x85'");
  EXPECT_EQ(quote_input("a\xe2\x80\xae"
                        "b"),
            "'a\\xE2\\x80\\xAEb'");
  EXPECT_EQ(quote_input("\xc0\xaf\xed\xa0\x80"),
            "'\\xC0\\xAF\\xED\\xA0\\x80'");  // overlong, surrogate
}

TEST(QuoteInput, CutsLongValuesAndGivesTheirLength) {
  EXPECT_EQ(quote_input(std::string(60, 'a')), "'" + std::string(60, 'a') + "'");
  EXPECT_EQ(quote_input(std::string(5000, 'a')), "'" + std::string(60, 'a') + "...' (5000 bytes)");
  EXPECT_EQ(
      quote_input(std::string(100, '\0')), "'" + [] {
        std::string s;
        for (int i = 0; i < 15; ++i) s += "\\x00";
        return s;
      }() + "...' (100 bytes)");
}

TEST(QuotePath, ShowsPathsOfBuildAndCiTreesWhole) {
  // A path is what the user needs to find the file: one of 150 characters (a CI
  // checkout's build tree) is shown whole, a runaway one is still cut.
  const std::string deep = "/" + std::string(148, 'd') + "/";
  EXPECT_EQ(quote_path(deep), "'" + deep + "'");
  EXPECT_EQ(quote_path(std::string(5000, 'p')), "'" + std::string(200, 'p') + "...' (5000 bytes)");
  EXPECT_EQ(quote_path("a\nb"), "'a\\x0Ab'");
}

TEST(ScenarioNodeMessages, ValuesInMessagesAreQuotedSafely) {
  const auto root = ScenarioNode::parse_text(
      "a: \"\\x1b[2Jgone\"\nb: " + std::string(300, '7') + "x\n" + "c: \"\\0\"\n\"k\\x07ey\": 1\n",
      "x.yaml");
  EXPECT_EQ(error_of([&] { root["a"].as_double(); }),
            "x.yaml:1: key 'a': expected a real number, got '\\x1B[2Jgone'");
  EXPECT_EQ(error_of([&] { root["b"].as_int(); }), "x.yaml:2: key 'b': expected an integer, got '" +
                                                       std::string(60, '7') + "...' (301 bytes)");
  EXPECT_EQ(error_of([&] { root["c"].as_bool(); }),
            "x.yaml:3: key 'c': expected true or false, got '\\x00'");
  EXPECT_EQ(error_of([&] {
              root.expect_only({"a", "b", "c"});
            }),
            "x.yaml:4: key 'k\\x07ey': unknown key; valid keys: a, b, c");
  EXPECT_EQ(error_of([&] { root["c"].keys(); }),
            "x.yaml:3: key 'c': expected a map of keys, got '\\x00'");
  EXPECT_EQ(error_of([&] { root["zz\x01"]; }), "x.yaml:1: missing required key 'zz\\x01'");
}

TEST(ScenarioNodeMessages, ABinaryFileIsNotText) {
  EXPECT_EQ(parse_error(std::string("name: a\nseed: 1\x00\x01\x02", 18)),
            "x.yaml:2: not UTF-8 text: byte \\x00 at column 8; a scenario is a YAML text file "
            "in UTF-8");
  EXPECT_EQ(parse_error("name: caf\xe9\n"),
            "x.yaml:1: not UTF-8 text: byte \\xE9 at column 10; a scenario is a YAML text file "
            "in UTF-8");
  EXPECT_EQ(parse_error(std::string("\xff\xfen\0a\0", 6)),
            "x.yaml:1: not UTF-8 text: byte \\xFF at column 1; a scenario is a YAML text file "
            "in UTF-8");
  // Tabs, CRLF line ends, a UTF-8 byte-order mark and UTF-8 text are fine.
  EXPECT_EQ(parse_error("\xef\xbb\xbfname: caf\xc3\xa9\r\ndescription: \"a\tb\"\r\n"), "no error");
}

TEST(ScenarioNodeMessages, AFileNameIsShownSafely) {
  EXPECT_EQ(error_of([] { ScenarioNode::parse_text("[1]", "bad\x1b[0m.yaml"); }),
            "bad\\x1B[0m.yaml: a scenario must be a YAML map of keys");
}

// --- numbers ------------------------------------------------------------------------

const char* const kNumbers = R"(big: 1e400
small: -1e400
tiny: 1e-400
inf: .inf
nan: .nan
minus_inf: -inf
plus: +2.5
huge_int: 9223372036854775808
low_int: -9223372036854775809
huge_uint: 18446744073709551616
negative: -3
)";

std::string number_error(const char* key, char kind) {
  const auto root = ScenarioNode::parse_text(kNumbers, "n.yaml");
  return error_of([&] {
    if (kind == 'd') root[key].as_double();
    if (kind == 'i') root[key].as_int();
    if (kind == 'u') root[key].as_uint64();
  });
}

TEST(ScenarioNodeNumbers, RealsPastTheRangeOfADoubleSaySo) {
  const std::string range =
      "; magnitudes must be below about 1.8e308 and, unless 0, above about 4.9e-324";
  EXPECT_EQ(number_error("big", 'd'),
            "n.yaml:1: key 'big': out of range for a real number (got '1e400')" + range);
  EXPECT_EQ(number_error("small", 'd'),
            "n.yaml:2: key 'small': out of range for a real number (got '-1e400')" + range);
  EXPECT_EQ(number_error("tiny", 'd'),
            "n.yaml:3: key 'tiny': out of range for a real number (got '1e-400')" + range);
}

TEST(ScenarioNodeNumbers, InfinityAndNanAreNotFiniteReals) {
  EXPECT_EQ(number_error("inf", 'd'),
            "n.yaml:4: key 'inf': expected a finite real number, got '.inf'");
  EXPECT_EQ(number_error("nan", 'd'),
            "n.yaml:5: key 'nan': expected a finite real number, got '.nan'");
  EXPECT_EQ(number_error("minus_inf", 'd'),
            "n.yaml:6: key 'minus_inf': expected a finite real number, got '-inf'");
}

TEST(ScenarioNodeNumbers, APlusSignIsAccepted) {
  const auto root = ScenarioNode::parse_text("a: +2.5\nb: +7\n", "n.yaml");
  EXPECT_DOUBLE_EQ(root["a"].as_double(), 2.5);
  EXPECT_EQ(root["b"].as_int(), 7);
  EXPECT_EQ(root["b"].as_uint64(), 7u);
}

TEST(ScenarioNodeNumbers, IntegersPastTheirRangeSaySo) {
  EXPECT_EQ(number_error("huge_int", 'i'),
            "n.yaml:8: key 'huge_int': out of range for an integer (got '9223372036854775808'); "
            "integers must be in [-9223372036854775808, 9223372036854775807]");
  EXPECT_EQ(number_error("low_int", 'i'),
            "n.yaml:9: key 'low_int': out of range for an integer (got '-9223372036854775809'); "
            "integers must be in [-9223372036854775808, 9223372036854775807]");
  EXPECT_EQ(number_error("huge_uint", 'u'),
            "n.yaml:10: key 'huge_uint': out of range for a non-negative integer (got "
            "'18446744073709551616'); the largest is 18446744073709551615");
  EXPECT_EQ(number_error("negative", 'u'),
            "n.yaml:11: key 'negative': expected a non-negative integer, got '-3'");
  EXPECT_THAT(number_error("plus", 'i'), EndsWith("expected an integer, got '+2.5'"));
  EXPECT_THAT(number_error("big", 'i'), Not(HasSubstr("out of range")));
}

}  // namespace
}  // namespace skein
