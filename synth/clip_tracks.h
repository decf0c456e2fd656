// Root tracks of library clips: what splicing needs from each clip, precomputed once.
//
// For clip c and frame f in [0, frames] (frame `frames` is one past the clip, extrapolated from
// its last two frames, so that the next clip starts where this one would have continued):
//   position(c, f)  the pelvis projected on the ground, metres, in the clip's own capture frame
//   heading(c, f)   the body's facing (radians, 0 = +z, positive towards +x), unwrapped
// and the key frame of the clip: its first event when it has one (release, catch), else its
// middle frame; semantic rules are evaluated there.
//
// Splicing (paper §2) places clip k with a planar rigid transform G_k (yaw θ_k, translation τ_k)
// chosen so that its frame 0 lands on the previous clip's frame `frames` in position and facing.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include <glm/vec3.hpp>

#include "core/result.h"
#include "synth/body_capsules.h"
#include "synth/clip_library.h"

namespace mogra {

struct ClipTracks {
  std::vector<uint32_t> offset;  // per clip, into position/heading (frames + 1 entries each)
  std::vector<glm::vec2> position;
  std::vector<float> heading;
  std::vector<uint32_t> key_frame;  // per clip
  // The body (body_capsules.h) at each of those frames, so that collisions need no FK: per
  // frame, `body_points` points relative to the pelvis on the ground (x − pelvis.x, y,
  // z − pelvis.z) in the clip's capture frame, and the body's horizontal reach (HorizontalReach).
  // A placement moves them rigidly: world = placed pelvis + R(yaw)·(x, z), y unchanged.
  BodyModel body;
  BodyModel collision_body;  // CoarseBodyModel(body): what the sampler tests
  uint32_t body_points = 0;
  std::vector<glm::vec3> body_relative;  // position.size() × body_points
  std::vector<GroupBound> group_bounds;  // of collision_body: position.size() × kBodyGroups
  std::vector<float> reach;              // per entry of `position`
};

// Fails (kUnsupported) when the character skeleton has no legs (no pelvis, no facing) or no upper
// body (BuildBodyModel).
Result<ClipTracks> ComputeClipTracks(const ClipLibrary& library);

// A planar similarity: p' = scale · R(yaw) p + translation, with R(θ) mapping +z to (sin θ, cos θ).
// `scale` is the stride warp (1: rigid): it lengthens or shortens a clip's ground travel, never
// its height or timing.
struct PlanarTransform {
  float yaw = 0.0f;
  float scale = 1.0f;
  glm::vec2 translation{0.0f};
  // scale·cos(yaw) and scale·sin(yaw), cached: Apply runs in the sampler's inner loop.
  float scaled_cos = 1.0f, scaled_sin = 0.0f;
  float cos_yaw = 1.0f, sin_yaw = 0.0f;  // unscaled: for the body around the pelvis
  void Set(float yaw_radians, float stride_scale);
  glm::vec2 Apply(glm::vec2 p) const {
    return {p.x * scaled_cos + p.y * scaled_sin + translation.x,
            -p.x * scaled_sin + p.y * scaled_cos + translation.y};
  }
  float ApplyHeading(float heading) const { return heading + yaw; }
  // A body point relative to the pelvis (ClipTracks::body_relative) placed around `pelvis`.
  glm::vec3 ApplyRelative(const glm::vec3& r, glm::vec2 pelvis) const {
    return {pelvis.x + r.x * cos_yaw + r.z * sin_yaw, r.y,
            pelvis.y - r.x * sin_yaw + r.z * cos_yaw};
  }
};

glm::vec2 RotatePlanar(glm::vec2 p, float yaw);

// The transform that puts `clip`'s frame 0 at `position` facing `heading`, its ground travel
// scaled by `stride_scale`.
PlanarTransform PlaceClip(const ClipTracks& tracks, uint32_t clip, glm::vec2 position,
                          float heading, float stride_scale = 1.0f);

}  // namespace mogra
