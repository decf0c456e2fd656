// PoseStream: forward kinematics of a whole take in fixed-size chunks of frames.
//
// Contacts, segmenters and label rules need global positions of every frame, but a long take at
// 120 fps would need tens of megabytes at once. A PoseStream sizes its buffers once (chunk ×
// joints) and refills them chunk by chunk, so passes over a take allocate nothing per frame.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "core/motion.h"
#include "core/skeleton.h"

namespace mogra {

class PoseStream {
 public:
  // Borrows `skeleton` and `motion`, which must outlive the stream. `chunk_frames` >= 1.
  PoseStream(const Skeleton& skeleton, const Motion& motion, uint32_t chunk_frames = 256);

  // Computes frames [first, first + chunk) (clipped to the take) and returns their count.
  // `first` < motion.frame_count().
  uint32_t Compute(uint32_t first);

  uint32_t first() const { return first_; }
  uint32_t count() const { return count_; }
  // Global joint positions in metres of frame `f` (first() <= f < first() + count()).
  std::span<const glm::vec3> positions(uint32_t f) const;
  // Global position of every end site of frame `f`, in skeleton.end_sites() order.
  std::span<const glm::vec3> end_sites(uint32_t f) const;

 private:
  const Skeleton& skeleton_;
  const Motion& motion_;
  uint32_t chunk_;
  uint32_t first_ = 0;
  uint32_t count_ = 0;
  std::vector<glm::vec3> positions_;  // chunk × joints
  std::vector<glm::quat> rotations_;  // chunk × joints
  std::vector<glm::vec3> sites_;      // chunk × end sites
};

}  // namespace mogra
