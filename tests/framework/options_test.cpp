#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "skein/framework/error.hpp"
#include "skein/framework/optimization/options.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;

struct SampleOptions {
  int count = 3;
  long long budget = 0;
  double rate = 0.5;
  bool verbose = false;
  std::string mode = "fast";

  template <class Visitor>
  void visit(Visitor& v) {
    v("count", count, "how many");
    v("budget", budget, "how much");
    v("rate", rate, "how fast");
    v("verbose", verbose, "talk more");
    v("mode", mode, "fast or slow");
  }
  void validate() const {
    if (count < 1) reject_option("sample", "count", ">= 1", std::to_string(count));
  }
};

TEST(Options, ParsesEveryTypeFromTheMap) {
  const auto options = parse_options<SampleOptions>({{"count", "7"},
                                                     {"budget", "123456789012"},
                                                     {"rate", "-inf"},
                                                     {"verbose", "true"},
                                                     {"mode", "slow"}},
                                                    "sample");
  EXPECT_EQ(options.count, 7);
  EXPECT_EQ(options.budget, 123456789012LL);
  EXPECT_TRUE(std::isinf(options.rate) && options.rate < 0);
  EXPECT_TRUE(options.verbose);
  EXPECT_EQ(options.mode, "slow");
}

TEST(Options, KeepsDefaultsForAbsentKeys) {
  const auto options = parse_options<SampleOptions>({}, "sample");
  EXPECT_EQ(options.count, 3);
  EXPECT_DOUBLE_EQ(options.rate, 0.5);
}

TEST(Options, UnknownOptionListsTheValidOnes) {
  try {
    parse_options<SampleOptions>({{"cuont", "2"}}, "solver 'x'");
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("unknown option 'cuont' for solver 'x'"));
    EXPECT_THAT(error.what(), HasSubstr("count, budget, rate, verbose, mode"));
  }
}

TEST(Options, BadValuesNameTheOptionAndTheExpectedType) {
  EXPECT_THROW(
      {
        try {
          parse_options<SampleOptions>({{"count", "2.5"}}, "sample");
        } catch (const InputError& error) {
          EXPECT_THAT(error.what(),
                      HasSubstr("option 'count' of sample: expected an integer, got '2.5'"));
          throw;
        }
      },
      InputError);
  EXPECT_THROW(parse_options<SampleOptions>({{"rate", "fast"}}, "sample"), InputError);
  EXPECT_THROW(parse_options<SampleOptions>({{"verbose", "maybe"}}, "sample"), InputError);
  EXPECT_THROW(parse_options<SampleOptions>({{"rate", "nan"}}, "sample"), InputError);
}

TEST(Options, ValidateRunsAfterParsing) {
  try {
    parse_options<SampleOptions>({{"count", "0"}}, "sample");
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "option 'count' of sample must be >= 1 (got 0)");
  }
}

TEST(Options, DescribeListsTypesAndDefaults) {
  const auto infos = describe_options<SampleOptions>();
  ASSERT_EQ(infos.size(), 5u);
  EXPECT_EQ(infos[0].name, "count");
  EXPECT_EQ(infos[0].type, "int");
  EXPECT_EQ(infos[0].default_value, "3");
  EXPECT_EQ(infos[2].type, "real");
  EXPECT_EQ(infos[2].default_value, "0.5");
  EXPECT_EQ(infos[3].default_value, "false");
  EXPECT_EQ(infos[4].default_value, "fast");
  EXPECT_EQ(infos[4].description, "fast or slow");
}

}  // namespace
}  // namespace skein
