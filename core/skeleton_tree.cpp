#include "core/skeleton_tree.h"

namespace mogra {

bool IsInSubtree(const Skeleton& skeleton, int32_t joint, int32_t subtree_root) {
  if (subtree_root < 0) return false;
  // Parents precede children: the walk up can stop once it passes below the root's index.
  for (int32_t j = joint; j >= subtree_root; j = skeleton.parent(static_cast<uint32_t>(j))) {
    if (j == subtree_root) return true;
  }
  return false;
}

int32_t CommonAncestor(const Skeleton& skeleton, int32_t a, int32_t b) {
  // Parents precede children, so stepping the larger index up converges on the ancestor.
  while (a != b && a >= 0 && b >= 0) {
    if (a > b) {
      a = skeleton.parent(static_cast<uint32_t>(a));
    } else {
      b = skeleton.parent(static_cast<uint32_t>(b));
    }
  }
  return a == b ? a : -1;
}

JointChildren::JointChildren(const Skeleton& skeleton) {
  const uint32_t n = skeleton.joint_count();
  first_.assign(n + 1, 0);
  for (uint32_t j = 0; j < n; ++j) {
    if (skeleton.parent(j) >= 0) ++first_[static_cast<uint32_t>(skeleton.parent(j)) + 1];
  }
  for (uint32_t j = 0; j < n; ++j) first_[j + 1] += first_[j];
  children_.resize(first_[n]);
  std::vector<uint32_t> next(first_.begin(), first_.end() - 1);
  for (uint32_t j = 0; j < n; ++j) {
    if (skeleton.parent(j) >= 0) children_[next[static_cast<uint32_t>(skeleton.parent(j))]++] = j;
  }
}

template <typename Real>
std::vector<glm::vec<3, Real>> RestPositions(const Skeleton& skeleton) {
  using Vec = glm::vec<3, Real>;
  std::vector<Vec> rest(skeleton.joint_count());
  for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
    const int32_t parent = skeleton.parent(j);
    rest[j] = (parent < 0 ? Vec(0) : rest[static_cast<uint32_t>(parent)]) + Vec(skeleton.offset(j));
  }
  return rest;
}

template std::vector<glm::vec<3, float>> RestPositions<float>(const Skeleton&);
template std::vector<glm::vec<3, double>> RestPositions<double>(const Skeleton&);

}  // namespace mogra
