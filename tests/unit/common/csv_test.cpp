// The CSV field rules eval's and analytics' readers share.
#include "common/csv.h"

#include <gtest/gtest.h>

#include <cmath>

namespace laflector::csv {
namespace {

TEST(Csv, SplitsTrimsAndUnquotes) {
  EXPECT_EQ(splitLine("t,track_id,x,y"), (std::vector<std::string>{"t", "track_id", "x", "y"}));
  EXPECT_EQ(splitLine(" 1.5 ,\t\"7\" , -2,3\r"), (std::vector<std::string>{"1.5", "7", "-2", "3"}));
  EXPECT_EQ(splitLine(""), (std::vector<std::string>{""}));
  EXPECT_EQ(splitLine("a,,b,"), (std::vector<std::string>{"a", "", "b", ""}));
  EXPECT_EQ(trimField("\"\""), "");
  EXPECT_EQ(trimField("\"a"), "\"a");  // an unmatched quote stays
}

TEST(Csv, BlankAndCommentLines) {
  EXPECT_TRUE(isBlankOrComment(""));
  EXPECT_TRUE(isBlankOrComment(" \t\r"));
  EXPECT_TRUE(isBlankOrComment("  # a comment"));
  EXPECT_FALSE(isBlankOrComment("1,2#"));
}

TEST(Csv, NumbersAreWholeFields) {
  EXPECT_EQ(parseNumber("1.25"), 1.25);
  EXPECT_EQ(parseNumber("-3e2"), -300.0);
  EXPECT_TRUE(std::isnan(*parseNumber("nan")));
  EXPECT_TRUE(std::isinf(*parseNumber("inf")));
  EXPECT_FALSE(parseNumber(""));
  EXPECT_FALSE(parseNumber("1.5x"));
  EXPECT_FALSE(parseNumber("x"));
  EXPECT_EQ(parseNumber(" 1"), 1.0);  // strtod skips leading blanks (as both readers did)
  EXPECT_FALSE(parseNumber("1 "));
}

}  // namespace
}  // namespace laflector::csv
