// Label proposal rules: a symbol and a confidence for each clip, from the pelvis' travel on the
// ground, the body's facing, the foot contact pattern, the body's size and the speeds of the
// session the clip was captured in.
//
// Two steps. MeasureClips measures each clip [first, end):
//   speed   = pelvis ground displacement from first to end (last frame if end is the take's end)
//             over that time, m/s. Net displacement, so swaying in place does not count.
//   froude_speed = speed / sqrt(g · leg length): the dimensionless speed of dynamic similarity
//             (its square is the Froude number). Bodies of different sizes walk and run alike at
//             equal Froude numbers (Alexander 1989): people switch from walking to running near
//             Fr = 0.5, froude_speed 0.7, whatever their height.
//   flight  = fraction of the clip's frames in which neither foot is in contact, and the same
//             over the stride around it (the clip with the clips touching it).
//   direction = travel relative to the clip's mean facing; heading = travel relative to the
//             capture's +Z.
// Then LabelSession (annotate/session_gaits.h) decides every clip of a session together, with
// thresholds in froude_speed set by the session's own distribution; ProposeLabels is both steps
// for the clips of one take, taken as its own session.
//
// The decision, per clip, given the session (SessionGaits):
//   froude_speed < idle_froude_speed                          → idle
//   run-like (stride flight >= min_flight_fraction, or the session's walk/run split, or the prior
//   run_froude_speed when the session has no flight to compare with):
//     the session's run/dash split when its run-like clips form two groups; else one gait
//     named by the prior bands (clear_run_froude_speed, clear_dash_froude_speed), or the
//     undecided label "run/dash?" (core/label_choice.h) with confidence `undecided_confidence`
//     when the group's speed lies between them.
//   otherwise a walk, named by the travel direction relative to the body:
//     within forward_degrees of the facing → a forward walk; of its opposite → walk-back;
//     else walk-left / walk-right (side steps, towards the body's left or right).
//     With DirectionReference::kCaptureZ a forward walk is named by its heading instead: within
//     forward_degrees of +Z or of −Z it is a walk (going either way along the capture's depth),
//     else walk-left (towards +X) or walk-right (towards −X). Walking backwards is always
//     walk-back, whichever way the body faces: a walk away from +Z, facing the way it goes, is
//     a walk.
// Confidence is the smallest margin of the decisions taken, each mapped to [0.5, 1]: 0.5 on a
// threshold, 1 at `margin_fraction` of the threshold (or 30° for angles) away from it; an
// undecided label has less than 0.5.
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

inline constexpr float kGravity = 9.81f;  // m/s²
// Thigh plus shin of an adult (metres): the leg length assumed when a skeleton's cannot be
// measured, so that speeds still normalise to something sensible.
inline constexpr float kReferenceLegLength = 0.86f;

struct RuleOptions {
  // Speeds are froude_speed = v / sqrt(g L), L the leg length (thigh + shin, MeanLegLength);
  // the m/s in the comments are for L = 0.86 m (sqrt(g L) = 2.9 m/s).
  // Standing sway and weight shifts stay below 0.2 m/s, a slow walk (Bandai "sad", "old")
  // travels at 0.4 m/s or more: 0.09 is 0.26 m/s.
  float idle_froude_speed = 0.09f;
  // A gait without measured flight is a run from here when the session has no flight to compare
  // with: Fr 0.56, 2.2 m/s; the walk-to-run switch of people is near Fr 0.5.
  float run_froude_speed = 0.75f;
  // One group of run-like clips (the session cannot split them in two) is a run when its median
  // is below clear_run_froude_speed (2.3 m/s), a dash above clear_dash_froude_speed (4 m/s),
  // and "run/dash?" between: Bandai Namco dataset 1's runs go 1.6–3.5 m/s and its dashes
  // 2.5–4.2 m/s, so one speed alone cannot tell them apart there.
  float clear_run_froude_speed = 0.8f;
  float clear_dash_froude_speed = 1.38f;
  // A session's run-like clips are two gaits when Otsu's split of their log speeds leaves the
  // faster group min_speed_ratio times as fast as the slower (annotate/session_gaits.h), and
  // the smaller group has min_group_clips and min_group_fraction of the clips (so that a few
  // accelerating first strides of a run are not a gait of their own).
  float min_speed_ratio = 1.2f;
  uint32_t min_group_clips = 3;
  float min_group_fraction = 0.25f;
  // Fraction of a half cycle with neither foot down. Walks show at most 0.08 (contact-detection
  // misses at 30 fps), runs 0.2–0.7; slow jogs without flight are found by the session split.
  float min_flight_fraction = 0.08f;
  float forward_degrees = 45.0f;
  // What names a forward walk. kFacing (the default): the body's facing, as the paper's root
  // frame; every forward walk is a walk. kCaptureZ: its heading in the capture frame, for
  // corpora whose labels are world directions: Bandai Namco dataset 1's walk-left/right are
  // forward walks towards ±X.
  DirectionReference reference = DirectionReference::kFacing;
  float margin_fraction = 0.25f;
  float undecided_confidence = 0.25f;  // of an undecided label; below any sensible --above
};

// Ground-plane tracks of a take: pelvis position (x, z) and facing (unit, x, z) per frame.
struct BodyTrack {
  std::vector<glm::vec2> pelvis;  // metres
  std::vector<glm::vec2> facing;
  double frame_time = 0.0;
  float leg_length = 0.0f;  // metres, MeanLegLength of the skeleton; 0: not known
};

Result<BodyTrack> ComputeBodyTrack(const Take& take, const FootJoints& feet);

// What the rules measure of a clip: the session decision reads these only.
struct ClipMeasures {
  ClipRange range;
  float speed = 0.0f;         // m/s
  float leg_length = 0.0f;    // metres, as used (kReferenceLegLength when the track had none)
  float froude_speed = 0.0f;  // speed / sqrt(g · leg_length)
  float flight_fraction = 0.0f;
  // Flight over the clip and the clips touching it (a stride of half cycles): what tells a
  // gait, since one half cycle of a 30 fps jog can miss its flight and one of a fast walk can
  // show a frame of it.
  float stride_flight_fraction = 0.0f;
  float direction_degrees = 0.0f;  // travel relative to facing: 0 forward, +90 left, ±180 back
  float heading_degrees = 0.0f;    // travel relative to the capture's +Z, + towards +X
  float turn_degrees_per_second = 0.0f;  // facing turn rate over one stride, + to the left
};

// One measure per range, in order; ranges outside the track or the contacts are skipped.
std::vector<ClipMeasures> MeasureClips(const BodyTrack& track, const Contacts& contacts,
                                       std::span<const ClipRange> ranges);

struct LabelProposal {
  ClipRange range;
  // idle, walk, walk-back, walk-left, walk-right, run, dash, or an undecided label ("run/dash?")
  std::string symbol;
  float confidence = 0.0f;  // [0, 1]; below 0.5 for an undecided label
  ClipMeasures measures;    // the measurements behind the decision, for people and for tuning
};

// MeasureClips, then LabelSession with the take's clips as the session.
std::vector<LabelProposal> ProposeLabels(const BodyTrack& track, const Contacts& contacts,
                                         std::span<const ClipRange> ranges,
                                         const RuleOptions& options = {});

}  // namespace mogra
