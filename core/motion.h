// Motion: the channel values of a take, frames × channels in one contiguous float array.
//
// Row-major: frame f's values are values()[f * channel_count() .. (f+1) * channel_count()), in the
// skeleton's column order. Position channels are in metres; rotation channels are Euler angles in
// degrees, exactly as the BVH file's channels (only the unit of positions changes on import).
#pragma once

#include <cassert>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace mogra {

class Motion {
 public:
  Motion() = default;
  // `values.size()` must be frames * channels.
  Motion(uint32_t frames, uint32_t channels, double frame_time, std::vector<float> values)
      : values_(std::move(values)), frames_(frames), channels_(channels), frame_time_(frame_time) {
    assert(values_.size() == static_cast<size_t>(frames) * channels);
  }

  uint32_t frame_count() const { return frames_; }
  uint32_t channel_count() const { return channels_; }
  double frame_time() const { return frame_time_; }  // seconds per frame
  double duration() const { return frames_ * frame_time_; }

  std::span<const float> values() const { return values_; }
  // Moves the channel array out, leaving an empty motion.
  std::vector<float> ReleaseValues() && {
    frames_ = 0;
    return std::move(values_);
  }
  std::span<float> values() { return values_; }
  std::span<const float> frame(uint32_t f) const {
    return {values_.data() + static_cast<size_t>(f) * channels_, channels_};
  }
  std::span<float> frame(uint32_t f) {
    return {values_.data() + static_cast<size_t>(f) * channels_, channels_};
  }
  float at(uint32_t f, uint32_t c) const { return values_[static_cast<size_t>(f) * channels_ + c]; }

 private:
  std::vector<float> values_;
  uint32_t frames_ = 0;
  uint32_t channels_ = 0;
  double frame_time_ = 0.0;
};

}  // namespace mogra
