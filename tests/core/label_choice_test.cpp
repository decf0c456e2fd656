// Undecided labels ("run/dash?"): the one syntax every module reads (core/label_choice.h).
#include "core/label_choice.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace mogra {
namespace {

TEST(LabelChoice, UndecidedLabelsRoundTrip) {
  const std::vector<std::string> pair = {"run", "dash"};
  EXPECT_EQ(UndecidedLabel(pair), "run/dash?");
  EXPECT_EQ(LabelCandidates("run/dash?"), pair);
  const std::vector<std::string> three = {"walk", "walk-left", "walk-back"};
  EXPECT_EQ(UndecidedLabel(three), "walk/walk-left/walk-back?");
  EXPECT_EQ(LabelCandidates(UndecidedLabel(three)), three);
  EXPECT_EQ(UndecidedLabel(std::vector<std::string>{"run"}), "run");
  EXPECT_EQ(UndecidedLabel(std::vector<std::string>{}), "");
}

TEST(LabelChoice, OnlyTheFullFormIsUndecided) {
  EXPECT_TRUE(IsUndecidedLabel("run/dash?"));
  EXPECT_TRUE(IsUndecidedLabel("a/b?"));
  for (const char* decided :
       {"run", "walk-back", "run?", "run/dash", "/run?", "run/?", "run//dash?", "?", "/?", ""}) {
    EXPECT_FALSE(IsUndecidedLabel(decided)) << decided;
    EXPECT_EQ(LabelCandidates(decided), (std::vector<std::string>{decided})) << decided;
  }
}

}  // namespace
}  // namespace mogra
