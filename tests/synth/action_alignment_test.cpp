// AlignActions: a longest common subsequence, and the same pairs whichever string comes first
// (Q_S's Hastings ratio relies on that symmetry).
#include <gtest/gtest.h>

#include <random>

#include "synth/action_alignment.h"

namespace mogra {
namespace {

TEST(AlignActions, PairsALongestCommonSubsequence) {
  const std::vector<SymbolId> a{4, 1, 1, 1, 2, 3}, b{0, 0, 2, 3, 5};
  std::vector<int32_t> a_to_b, b_to_a;
  std::vector<uint16_t> table;
  EXPECT_EQ(AlignActions(a, b, a_to_b, b_to_a, table), 2u);
  EXPECT_EQ(a_to_b, (std::vector<int32_t>{-1, -1, -1, -1, 2, 3}));
  EXPECT_EQ(b_to_a, (std::vector<int32_t>{-1, -1, 4, 5, -1}));
}

TEST(AlignActions, EmptyAndEqualStrings) {
  std::vector<int32_t> a_to_b, b_to_a;
  std::vector<uint16_t> table;
  const std::vector<SymbolId> empty, x{3, 3, 1};
  EXPECT_EQ(AlignActions(empty, x, a_to_b, b_to_a, table), 0u);
  EXPECT_TRUE(a_to_b.empty());
  EXPECT_EQ(b_to_a, (std::vector<int32_t>{-1, -1, -1}));
  EXPECT_EQ(AlignActions(x, x, a_to_b, b_to_a, table), 3u);
  EXPECT_EQ(a_to_b, (std::vector<int32_t>{0, 1, 2}));
}

// Random strings over a small alphabet have many optimal alignments: the tie-breaking must not
// depend on the argument order, and every pair must match equal symbols in increasing order.
TEST(AlignActions, SymmetricAndMonotoneOnRandomStrings) {
  std::mt19937_64 rng(7);
  std::vector<int32_t> ab, ba, ab2, ba2;
  std::vector<uint16_t> table;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<SymbolId> a(rng() % 9), b(rng() % 9);
    for (SymbolId& s : a) s = static_cast<SymbolId>(rng() % 3);
    for (SymbolId& s : b) s = static_cast<SymbolId>(rng() % 3);
    const uint32_t forward = AlignActions(a, b, ab, ba, table);
    const uint32_t backward = AlignActions(b, a, ba2, ab2, table);
    ASSERT_EQ(forward, backward);
    ASSERT_EQ(ab, ab2) << "trial " << trial;
    ASSERT_EQ(ba, ba2) << "trial " << trial;
    int32_t last = -1;
    uint32_t pairs = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      if (ab[i] < 0) continue;
      ASSERT_GT(ab[i], last);
      ASSERT_EQ(a[i], b[static_cast<size_t>(ab[i])]);
      ASSERT_EQ(ba[static_cast<size_t>(ab[i])], static_cast<int32_t>(i));
      last = ab[i];
      ++pairs;
    }
    ASSERT_EQ(pairs, forward);
  }
}

}  // namespace
}  // namespace mogra
