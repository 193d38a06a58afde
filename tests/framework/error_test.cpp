// The text of error messages (error.hpp): numbers short, user text escaped and cut.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "skein/framework/error.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;

TEST(ErrorText, NumbersInMessagesAreShort) {
  EXPECT_EQ(number_text(1e300), "1e+300");
  EXPECT_EQ(number_text(0.1), "0.1");
  EXPECT_EQ(number_text(942.4777960769379), "942.478");
  EXPECT_EQ(number_text(std::numeric_limits<double>::infinity()), "inf");
}

TEST(ErrorText, UserTextInMessagesIsEscapedAndCut) {
  EXPECT_EQ(quote_input("de"), "'de'");
  EXPECT_EQ(quote_input(std::string("a\x01\xff", 3)), "'a\\x01\\xFF'");
  const std::string blob(500, 'x');
  const std::string quoted = quote_input(blob);
  EXPECT_LT(quoted.size(), 120u);
  EXPECT_THAT(quoted, HasSubstr("(500 bytes)"));
}

}  // namespace
}  // namespace skein
