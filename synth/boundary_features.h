// Boundary features: what a clip looks like where it starts and where it ends (issue 5).
//
// Synthesis splices clips: clip A's end meets clip B's start. The transition cost (g_smooth,
// transition_cost.h) compares A's end feature with B's start feature. A boundary feature is
// kBoundaryDimension floats, computed at one boundary frame b and over a short window of W
// frames next to it (W = round(window_seconds / frame_time), at least 1):
//
//   block           dims  content (lateral positive to the body's left, up = +Y, forward)
//   pose            15    left foot, right foot, left hand, right hand, head minus the pelvis,
//                         metres, at frame b, in the facing frame at b
//   joint_velocity  15    velocity of the same joints relative to the pelvis, m/s, over the
//                         window, in the facing frame at b
//   root_velocity   3     the pelvis' velocity (lateral, vertical, forward), m/s, over the window,
//                         in the facing frame at b (the planar part is the root's ground velocity)
//   turning         1     turning rate, rad/s, positive to the left: the signed angle from the
//                         facing at the window's first frame to the facing at its last frame,
//                         divided by the window's duration
//
// Boundary frames and windows, for a clip [first, end) of a take with F frames:
//   start  b = first
//   end    b = end, the frame that follows the clip: what the next clip should begin with
//          (Lee et al. 2002 compare A's last frame with the frame before B's first: the same
//          criterion shifted by one frame). When the clip ends the take (end == F), b = F - 1.
// The window is centred on b: frames [b - h, b + h] with h = ceil(W / 2), clamped to the take,
// and velocities are (x(b + h) - x(b - h)) / (window duration): the state of the motion at the
// seam frame, as Kovar et al. 2002 compare windows rather than single frames. Centred, because
// a boundary is usually a heel strike, where the striking foot stops within two frames: a
// backward window (inside A) against a forward one (inside B) would charge the capture's own
// continuation for that deceleration (measured: with one-sided windows only 68% of consecutive
// clip pairs of the corpus ranked in the top 1%). The window reaches h frames beyond the clip
// into its take, which is the motion the clip was cut from. So for clips A = [a, b) and
// B = [b, c) of one take, A's end and B's start are the same state and cost 0.
//
// Key joints are found by role, not by name, through body's FindBodyJoints (body/body_joints.h:
// any skeleton of a known dialect, or whose names or hierarchy say which joint is which);
// "pelvis" is FootJoints::pelvis, not the BVH root. The facing at a frame is body's
// FacingDirection (perpendicular to the hip line). Everything is relative to the pelvis and
// rotated into its facing frame (InFacingFrame, body/facing.h), so features do not change when a
// take is moved or turned about the vertical. Forward kinematics here runs in double precision
// (core/fk.h), so that a take moved kilometres away still gives the same features to float
// rounding.
//
// Features are raw, in physical units; TransitionNormaliser (transition_cost.h) weighs them.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "body/body_joints.h"
#include "core/clip_range.h"
#include "core/result.h"
#include "core/skeleton.h"
#include "core/take.h"

namespace mogra {

inline constexpr uint32_t kBoundaryJointCount = 5;  // feet, hands, head
inline constexpr uint32_t kBoundaryDimension = 3 * kBoundaryJointCount * 2 + 3 + 1;  // 34

// The blocks of a boundary feature, in order. Sizes add up to kBoundaryDimension.
enum class BoundaryBlock : uint8_t { kPose, kJointVelocity, kRootVelocity, kTurning };
inline constexpr uint32_t kBoundaryBlockCount = 4;
struct BoundaryBlockInfo {
  std::string_view name;  // "pose", "joint_velocity", "root_velocity", "turning"
  uint32_t offset = 0;
  uint32_t size = 0;
};
BoundaryBlockInfo BoundaryBlockOf(BoundaryBlock block);

struct BoundaryFeatureOptions {
  // Velocity window, seconds (centred on the boundary frame): 0.1 s is 3 frames at 30 fps (h = 2)
  // and 12 at 120 fps (h = 6); long enough to average out marker jitter, short enough to be a
  // boundary's velocity rather than the clip's.
  double window_seconds = 0.1;
};

// The window length in frames for a take's frame time (>= 1).
uint32_t BoundaryWindowFrames(double frame_time, const BoundaryFeatureOptions& options);

// Start and end features of every range, row-major: `starts` and `ends` must each hold
// ranges.size() * kBoundaryDimension floats. Fails (kInvalidInput) for an empty range or one
// outside the take (nothing is written then); a take of one frame gives zero velocities.
// Allocates two frames of FK buffers per call, nothing per range.
// `joints` are the take skeleton's (FindBodyJoints), found once per skeleton.
Status ComputeBoundaryFeatures(const Take& take, const BodyJoints& joints,
                               std::span<const ClipRange> ranges,
                               const BoundaryFeatureOptions& options, std::span<float> starts,
                               std::span<float> ends);

}  // namespace mogra
