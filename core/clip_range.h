// ClipRange: a half-open frame range [first, end) of a take, the unit every annotator emits.
#pragma once

#include <cstdint>

namespace mogra {

struct ClipRange {
  uint32_t first = 0;  // first frame of the range
  uint32_t end = 0;    // one past the last frame; end >= first
  uint32_t frames() const { return end - first; }
  bool contains(uint32_t frame) const { return frame >= first && frame < end; }
  friend bool operator==(const ClipRange&, const ClipRange&) = default;
};

}  // namespace mogra
