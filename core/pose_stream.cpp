#include "core/pose_stream.h"

#include <algorithm>
#include <cassert>

#include "core/fk.h"

namespace mogra {

PoseStream::PoseStream(const Skeleton& skeleton, const Motion& motion, uint32_t chunk_frames)
    : skeleton_(skeleton),
      motion_(motion),
      chunk_(std::max<uint32_t>(
          1, std::min(chunk_frames, std::max<uint32_t>(1, motion.frame_count())))),
      positions_(static_cast<size_t>(chunk_) * skeleton.joint_count()),
      rotations_(positions_.size()),
      sites_(static_cast<size_t>(chunk_) * skeleton.end_sites().size()) {}

uint32_t PoseStream::Compute(uint32_t first) {
  assert(first < motion_.frame_count());
  const uint32_t end = std::min(motion_.frame_count(), first + chunk_);
  const size_t n = skeleton_.joint_count(), sites = skeleton_.end_sites().size();
  first_ = first;
  count_ = end - first;
  ComputeGlobalPoses(skeleton_, motion_, first, end, std::span(positions_).first(count_ * n),
                     std::span(rotations_).first(count_ * n));
  for (uint32_t i = 0; i < count_; ++i) {
    ComputeEndSitePositions(skeleton_, std::span(positions_).subspan(i * n, n),
                            std::span(rotations_).subspan(i * n, n),
                            std::span(sites_).subspan(i * sites, sites));
  }
  return count_;
}

std::span<const glm::vec3> PoseStream::positions(uint32_t f) const {
  assert(f >= first_ && f < first_ + count_);
  const size_t n = skeleton_.joint_count();
  return std::span<const glm::vec3>(positions_).subspan((f - first_) * n, n);
}

std::span<const glm::vec3> PoseStream::end_sites(uint32_t f) const {
  assert(f >= first_ && f < first_ + count_);
  const size_t sites = skeleton_.end_sites().size();
  return std::span<const glm::vec3>(sites_).subspan((f - first_) * sites, sites);
}

}  // namespace mogra
