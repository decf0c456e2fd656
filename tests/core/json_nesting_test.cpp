// The JSON nesting bound every reader applies (core/json_nesting.h).
#include "core/json_nesting.h"

#include <gtest/gtest.h>

#include <string>

namespace mogra {
namespace {

std::string Nested(size_t depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

TEST(JsonNesting, CountsArraysAndObjectsOutsideStrings) {
  EXPECT_EQ(FindJsonNestingBeyond(Nested(64)), std::string_view::npos);
  EXPECT_EQ(FindJsonNestingBeyond(Nested(65)), 64u);
  EXPECT_EQ(FindJsonNestingBeyond("{\"a\": [{\"b\": [1]}]}", 4), std::string_view::npos);
  EXPECT_EQ(FindJsonNestingBeyond("{\"a\": [{\"b\": [1]}]}", 3), 13u);
  // Brackets inside strings, escaped quotes included, do not count.
  EXPECT_EQ(FindJsonNestingBeyond("[\"[[[[\\\"[[[[\", 1]", 1), std::string_view::npos);
  // Siblings do not add up.
  EXPECT_EQ(FindJsonNestingBeyond("[[1],[2],[3],[4]]", 2), std::string_view::npos);
  // Unbalanced or unterminated text is for the parser to refuse; the scan stays in bounds.
  EXPECT_EQ(FindJsonNestingBeyond("]]]][", 1), std::string_view::npos);
  EXPECT_EQ(FindJsonNestingBeyond("[\"unterminated", 1), std::string_view::npos);
  EXPECT_EQ(FindJsonNestingBeyond("\"\\", 1), std::string_view::npos);
}

TEST(JsonNesting, ErrorNamesTheLineAndColumn) {
  const Status ok = CheckJsonNesting(Nested(10), "x.json");
  EXPECT_TRUE(ok.ok());
  const Status deep = CheckJsonNesting("{\n  \"é\": " + Nested(100000), "x.json");
  ASSERT_FALSE(deep.ok());
  EXPECT_EQ(deep.error().code, ErrorCode::kInvalidInput);
  EXPECT_EQ(deep.error().message,
            "x.json:2:71: JSON nested deeper than 64 levels of arrays and objects (expected at "
            "most 64, found more)");
}

TEST(JsonNesting, LineColumnCountsCharacters) {
  EXPECT_EQ(TextLineColumn("ab\ncé d", 7), "2:4");
  EXPECT_EQ(TextLineColumn("abc", 100), "1:4");
}

}  // namespace
}  // namespace mogra
