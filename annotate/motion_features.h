// Per-frame body features of a take: what segmentation by example (annotate/example_search.h)
// compares, frame against frame.
//
// A take's feature track has one row per `stride` take frames (stride = round(1 / (rate_hz ·
// frame_time)), at least 1: every frame of a 30 fps take, every 4th of a 120 fps one), so takes
// captured at different rates compare row for row. Row r describes take frame r · stride:
//
//   dims  content
//   15    left foot, right foot, left hand, right hand and head (lateral, up, forward), the feet
//         and head minus the pelvis, the hands minus the chest (where the arms branch: the
//         lowest common ancestor of both hands), in the body frame at that frame (body/facing.h),
//         in leg lengths. The hands from the chest, so a bow's lean does not read as the hands
//         reaching forward: on mogra_bench_examples' Bandai gestures F1 0.591 -> 0.638
//   15    the velocities of those five relative positions, in that frame, in leg lengths
//         per second × velocity_seconds (so a velocity reads as the displacement over that time)
//   3     the pelvis velocity (lateral, up, forward), scaled the same way
//   1     the pelvis height above the lower ankle, in leg lengths (a crouch, a bow's bend)
//   1     the facing's turn rate, radians per second × velocity_seconds, positive to the left
//
// The joints are FindKeyJoints' (body/body_joints.h), the pelvis FootJoints::pelvis. The body
// frame's facing is FacingDirection smoothed over `facing_smoothing_seconds`, so marker jitter
// in the hip line does not rotate every other feature. A leg length is the mean over the take
// of hip → knee → ankle (the bone lengths of the chain from the hip to the ankle, measured on
// the animated skeleton, since some dialects carry their bone lengths in position channels and
// not in OFFSETs), averaged over both legs: dividing by it lets a child's bow match an adult's.
// Everything is relative to the pelvis and in the body's own frame, so the features do not
// change when a take is moved, or turned about the vertical.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "body/body_joints.h"
#include "core/result.h"
#include "core/take.h"

namespace mogra {

struct MotionFeatureOptions {
  // Feature rows per second. 30 Hz resolves a fast gesture (a punch lasts ~0.3 s: 9 rows) and
  // keeps the matcher's cost (rows × rows) low on 120 fps captures.
  double rate_hz = 30.0;
  // Velocities are multiplied by this, seconds: 0.3 s makes a hand moving at 1 leg length per
  // second weigh as much as a 0.3 leg-length offset of its position. Gestures differ more in how
  // the hands move than in where they are (a performer's stance and arm carriage are their
  // own); on mogra_bench_examples 0.3 beats 0.1 (docs/benchmarks.md).
  float velocity_seconds = 0.3f;
  double facing_smoothing_seconds = 0.2;
};

inline constexpr uint32_t kMotionFeatureDimension = 35;

struct FeatureTrack {
  uint32_t stride = 1;        // take frames per row
  uint32_t take_frames = 0;   // frames of the take the track was computed from
  double frame_time = 0.0;    // seconds per take frame
  float leg_length = 0.0f;    // metres, the body size the features are divided by
  std::vector<float> values;  // rows() × kMotionFeatureDimension, row-major

  uint32_t rows() const { return static_cast<uint32_t>(values.size() / kMotionFeatureDimension); }
  std::span<const float> row(uint32_t r) const {
    return std::span(values).subspan(size_t{r} * kMotionFeatureDimension, kMotionFeatureDimension);
  }
  // The row of take frame `frame` (rounded to the nearest row, clamped to the track).
  uint32_t RowOf(uint32_t frame) const;
  // The take frame of row `r`.
  uint32_t FrameOf(uint32_t r) const { return r * stride; }
};

// The feature track of a whole take (FK in chunks with a PoseStream; buffers sized once). Fails
// (kInvalidInput) for options out of range (rate_hz <= 0, negative times) or a take without
// frames, (kUnsupported) when the legs have no length.
Result<FeatureTrack> ComputeFeatureTrack(const Take& take, const BodyJoints& body,
                                         const MotionFeatureOptions& options = {});

}  // namespace mogra
