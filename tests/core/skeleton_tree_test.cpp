// Hierarchy queries: subtrees, common ancestors, children and rest positions on a hand-built
// skeleton, and a 10,000-deep chain (flat loops, no recursion).
#include "core/skeleton_tree.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace mogra {
namespace {

//   0 root ─┬─ 1 a ─┬─ 2 b
//           │       └─ 3 c
//           └─ 4 d ─── 5 e
Skeleton Tree() {
  RawSkeleton raw;
  const int32_t parents[] = {-1, 0, 1, 1, 0, 4};
  const glm::dvec3 offsets[] = {{1, 2, 3}, {0.5, 0, 0},  {0, -1, 0},
                                {0, 0, 2}, {-0.5, 0, 0}, {0, 0.25, 0}};
  for (int j = 0; j < 6; ++j) {
    raw.joints.push_back({"j" + std::to_string(j), parents[j], offsets[j], {}, {}});
  }
  auto skeleton = Skeleton::Build(raw);
  EXPECT_TRUE(skeleton.ok());
  return std::move(*skeleton);
}

TEST(SkeletonTree, Subtrees) {
  const Skeleton s = Tree();
  EXPECT_TRUE(IsInSubtree(s, 2, 1));
  EXPECT_TRUE(IsInSubtree(s, 2, 0));
  EXPECT_TRUE(IsInSubtree(s, 1, 1));  // a joint is in its own subtree
  EXPECT_FALSE(IsInSubtree(s, 1, 2));
  EXPECT_FALSE(IsInSubtree(s, 5, 1));
  EXPECT_FALSE(IsInSubtree(s, -1, 0));
  EXPECT_FALSE(IsInSubtree(s, 2, -1));
}

TEST(SkeletonTree, CommonAncestors) {
  const Skeleton s = Tree();
  EXPECT_EQ(CommonAncestor(s, 2, 3), 1);
  EXPECT_EQ(CommonAncestor(s, 3, 2), 1);
  EXPECT_EQ(CommonAncestor(s, 2, 5), 0);
  EXPECT_EQ(CommonAncestor(s, 2, 1), 1);
  EXPECT_EQ(CommonAncestor(s, 3, 3), 3);
  EXPECT_EQ(CommonAncestor(s, 1, -1), -1);
}

TEST(SkeletonTree, ChildrenInIndexOrder) {
  const Skeleton s = Tree();
  const JointChildren children(s);
  const auto list = [&](uint32_t j) {
    return std::vector<uint32_t>(children.of(j).begin(), children.of(j).end());
  };
  EXPECT_EQ(list(0), (std::vector<uint32_t>{1, 4}));
  EXPECT_EQ(list(1), (std::vector<uint32_t>{2, 3}));
  EXPECT_TRUE(list(2).empty());
  EXPECT_TRUE(list(3).empty());
  EXPECT_EQ(list(4), (std::vector<uint32_t>{5}));
  EXPECT_TRUE(list(5).empty());
}

TEST(SkeletonTree, RestPositionsSumOffsets) {
  const Skeleton s = Tree();
  const std::vector<glm::vec3> rest = RestPositions<float>(s);
  const std::vector<glm::dvec3> rest_d = RestPositions<double>(s);
  const std::vector<glm::dvec3> expected = {{1, 2, 3},   {1.5, 2, 3}, {1.5, 1, 3},
                                            {1.5, 2, 5}, {0.5, 2, 3}, {0.5, 2.25, 3}};
  ASSERT_EQ(rest.size(), expected.size());
  for (size_t j = 0; j < expected.size(); ++j) {
    EXPECT_EQ(glm::dvec3(rest[j]), expected[j]) << j;  // exact in binary
    EXPECT_EQ(rest_d[j], expected[j]) << j;
  }
}

TEST(SkeletonTree, DeepChainIsFlat) {
  RawSkeleton raw;
  constexpr int kDepth = 10000;
  for (int j = 0; j < kDepth; ++j)
    raw.joints.push_back({"j" + std::to_string(j), j - 1, {0, 1, 0}, {}, {}});
  auto s = Skeleton::Build(raw);
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(IsInSubtree(*s, kDepth - 1, 0));
  EXPECT_EQ(CommonAncestor(*s, kDepth - 1, 17), 17);
  EXPECT_EQ(RestPositions<double>(*s).back().y, kDepth);
  EXPECT_EQ(JointChildren(*s).of(kDepth - 2).front(), uint32_t{kDepth - 1});
}

}  // namespace
}  // namespace mogra
