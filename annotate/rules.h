// Label proposal rules: a symbol and a confidence for each clip, from the pelvis' travel on the
// ground, the body's facing and the foot contact pattern.
//
// The decision, per clip [first, end):
//   speed   = pelvis ground displacement from first to end (last frame if end is the take's end)
//             over that time, m/s. Net displacement, so swaying in place does not count.
//   flight  = fraction of the clip's frames in which neither foot is in contact.
//   speed < idle_speed                                   → idle
//   flight >= min_flight_fraction or speed >= run_speed  → dash if speed >= dash_speed, else run
//   otherwise a walk, named by the travel direction relative to the mean facing (FacingDirection,
//   or +Z with DirectionReference::kCaptureZ):
//     within forward_degrees of the facing → walk, within forward_degrees of its opposite →
//     walk-back, else walk-left or walk-right (the side of the facing the pelvis moved to).
// Confidence is the smallest margin of the decisions taken, each mapped to [0.5, 1]: 0.5 on a
// threshold, 1 at `margin_fraction` of the threshold (or 30° for angles) away from it.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "body/body_joints.h"
#include "body/contacts.h"
#include "core/clip_range.h"
#include "core/result.h"
#include "core/take.h"

namespace mogra {

enum class DirectionReference : uint8_t { kFacing, kCaptureZ };

struct RuleOptions {
  // m/s. A slow walk (Bandai "sad", "old") travels at 0.4 m/s or more; standing sway and weight
  // shifts stay below 0.2 m/s.
  float idle_speed = 0.25f;
  // A gait without measured flight is still a run at this speed: people switch from walking to
  // running near 2 m/s (the fastest Bandai Namco walk half cycle is 2.05 m/s), and slow jogs
  // (Bandai "sad", "tired" runs at 1.5–1.9 m/s) can have no flight at 30 fps.
  float run_speed = 2.2f;
  // Dash versus run is a speed threshold only, since both have flight phases. Measured on Bandai
  // Namco dataset 1 (tests/annotate/rules_test.cpp): per style a dash is always faster than the
  // run, but across styles they overlap (runs 1.6–3.5 m/s, dashes 2.5–4.2 m/s per file); 2.4
  // m/s is the best single threshold there (85% of run/dash half cycles). Captures of athletes
  // will want a higher one.
  float dash_speed = 2.4f;
  // Fraction of a half cycle with neither foot down. Walks show at most 0.08 (contact-detection
  // misses at 30 fps), runs 0.2–0.7; slow jogs without flight fall to run_speed.
  float min_flight_fraction = 0.08f;
  float forward_degrees = 45.0f;
  // What "forward" is for the walk direction. kFacing (the default) is the body's facing, as
  // the paper's root frame: a walk towards the capture volume's left is a walk. kCaptureZ is the
  // capture frame's +Z (the BVH rest-pose facing), for corpora whose labels are world
  // directions: Bandai Namco dataset 1's walk-left/right are forward walks towards ±X.
  DirectionReference reference = DirectionReference::kFacing;
  float margin_fraction = 0.25f;
};

// Ground-plane tracks of a take: pelvis position (x, z) and facing (unit, x, z) per frame.
struct BodyTrack {
  std::vector<glm::vec2> pelvis;  // metres
  std::vector<glm::vec2> facing;
  double frame_time = 0.0;
};

Result<BodyTrack> ComputeBodyTrack(const Take& take, const FootJoints& feet);

struct LabelProposal {
  ClipRange range;
  std::string symbol;       // idle, walk, walk-back, walk-left, walk-right, run, dash
  float confidence = 0.0f;  // [0, 1]
  // The measurements behind the decision, for people and for tuning.
  float speed = 0.0f;  // m/s
  float flight_fraction = 0.0f;
  float direction_degrees = 0.0f;  // travel relative to facing: 0 forward, +90 left, ±180 back
  float turn_degrees_per_second = 0.0f;  // facing turn rate over one stride, + to the left
};

// One proposal per range, in order. Ranges must lie within the track and the contacts.
std::vector<LabelProposal> ProposeLabels(const BodyTrack& track, const Contacts& contacts,
                                         std::span<const ClipRange> ranges,
                                         const RuleOptions& options = {});

}  // namespace mogra
