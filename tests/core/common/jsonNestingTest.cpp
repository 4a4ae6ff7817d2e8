#include <string>

#include <gtest/gtest.h>

#include "core/common/jsonNesting.h"

namespace rigbench {
namespace {

TEST(JsonNesting, TextNestedToTheLimitPassesAndOneLevelMoreIsFoundWhereItOpens) {
  EXPECT_EQ(firstDeeperThan(R"({"a": [1, {"b": 2}]})", 3), std::string_view::npos);
  EXPECT_EQ(firstDeeperThan(R"({"a": [1, {"b": 2}]})", 2), 10u);  // the inner '{'
  EXPECT_EQ(firstDeeperThan("[[[]]]", 2), 2u);
  EXPECT_EQ(firstDeeperThan("", 0), std::string_view::npos);
  EXPECT_EQ(firstDeeperThan("[]", 0), 0u);
}

TEST(JsonNesting, BracketsInsideStringsAndEscapedQuotesDoNotCount) {
  EXPECT_EQ(firstDeeperThan(R"(["[[[[", "\"[[[["])", 1), std::string_view::npos);
  EXPECT_EQ(firstDeeperThan(R"(["\\", [1]])", 1), 7u);  // an escaped backslash ends the string
}

TEST(JsonNesting, EightyThousandLevelsAreFoundInOnePassWithoutRecursion) {
  const std::string deep(80000, '[');
  EXPECT_EQ(firstDeeperThan(deep, 32), 32u);
}

}  // namespace
}  // namespace rigbench
