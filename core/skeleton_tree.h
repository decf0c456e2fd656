// Hierarchy queries on a built Skeleton: subtrees, common ancestors, children, rest positions.
//
// Every function relies on the Skeleton's invariant that parents precede children (a joint's
// parent has a smaller index), so each is a flat loop or a walk up the parent chain: no
// recursion, whatever the depth. Joint arguments are indices into the skeleton; -1 stands for
// "no joint" where a signature says so.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "core/skeleton.h"

namespace mogra {

// Whether `joint` is `subtree_root` or lies below it. False when either is -1.
bool IsInSubtree(const Skeleton& skeleton, int32_t joint, int32_t subtree_root);

// The lowest joint that has both `a` and `b` in its subtree (a itself when b is below a), or -1
// when either is -1.
int32_t CommonAncestor(const Skeleton& skeleton, int32_t a, int32_t b);

// The child joints of every joint, in index order, stored flat (one array for the whole
// skeleton). End sites are not joints and are not listed.
class JointChildren {
 public:
  explicit JointChildren(const Skeleton& skeleton);
  std::span<const uint32_t> of(uint32_t joint) const {
    return {children_.data() + first_[joint], first_[joint + 1] - first_[joint]};
  }

 private:
  std::vector<uint32_t> first_;     // joint_count + 1 offsets into children_
  std::vector<uint32_t> children_;  // grouped by parent, each group in index order
};

// Global joint positions of the rest pose (every rotation zero, position channels ignored):
// offsets summed down the hierarchy, in metres for a built take. Instantiated for float and
// double; the double form keeps far-from-origin offsets exact to float rounding of the offsets.
template <typename Real>
std::vector<glm::vec<3, Real>> RestPositions(const Skeleton& skeleton);
extern template std::vector<glm::vec<3, float>> RestPositions<float>(const Skeleton&);
extern template std::vector<glm::vec<3, double>> RestPositions<double>(const Skeleton&);

}  // namespace mogra
