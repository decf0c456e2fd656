// Foot contacts: per frame, whether each foot is planted on the ground.
//
// A foot's contact point at a frame is the lowest of its foot (ankle) joint, every joint below it
// (the toe, a Mixamo "ToeEnd") and their end sites; the lowest point is the one touching the
// floor, heel at heel strike and toe tip at push-off. Its height is measured against the take's
// ground estimate rather than y = 0, because some skeletons' lowest modelled point is a toe
// joint centre about 4 cm above the floor (Bandai Namco), and some captures sit a few
// centimetres off the origin plane. Its speed is that same point's own central-difference
// speed, so swapping from heel to toe does not create a jump.
//
// A foot enters contact when both height and speed are below the enter thresholds and leaves
// when either rises above the (larger) exit thresholds: the hysteresis keeps a planted foot
// from flickering with marker noise. Afterwards, gaps shorter than `max_gap_seconds` inside a
// plant are filled and contacts shorter than `min_contact_seconds` are dropped.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

#include "body/body_joints.h"
#include "core/clip_range.h"
#include "core/result.h"
#include "core/take.h"

namespace mogra {

struct ContactOptions {
  // Height above the ground estimate, metres. The swing foot of a walk skims the floor with
  // 1–2 cm of toe clearance, so height alone cannot tell stance from swing; these bounds mainly
  // reject feet lifted in a jump, a kick or a sit. 10 cm is generous because planted feet sit
  // up to 8 cm above the local ground in CMU 131_01 (an uneven capture floor, a foot on its
  // side); a foot held still in the air is higher than that.
  float enter_height = 0.10f;
  float exit_height = 0.14f;
  // Speed of the contact point, m/s. A planted foot's lowest point moves below ~0.3 m/s (marker
  // noise, heel-toe roll; up to 0.5 m/s in the slides of CMU 131_01); a swinging foot moves at
  // 2–8 m/s. Measured on the corpus (tests/body/contacts_test.cpp); the bounds sit in the gap.
  float enter_speed = 0.5f;
  float exit_speed = 0.8f;
  // The ground at frame f is the lowest point of either foot over a window of this length
  // centred on f, but never below the `ground_quantile` of that point over the whole take: low
  // enough to sit on the floor, high enough to ignore a few frames of capture glitches. 2 s
  // holds at least one stance of each foot in any locomotion, so a walk's local ground is its
  // stance height, while floors that are not level in the capture volume are followed.
  double ground_window_seconds = 2.0;
  float ground_quantile = 0.05f;
  // Speeds are differences over frames f ± round(window / 2 / frame_time), at least ±1: one frame
  // at 30 fps, three at 120 fps, so the noise of high-rate captures is averaged the same way.
  double speed_window_seconds = 0.05;
  // A contact shorter than this is noise: a sprint's stance lasts about 0.1 s, so 0.06 s keeps
  // it (2 frames at 30 fps) and drops single-frame dips.
  double min_contact_seconds = 0.06;
  // Non-contact gaps up to this long inside a plant are filled (a single noisy frame at 30 fps).
  // The same foot's swing between steps lasts 0.25 s or more, so no step is merged away.
  double max_gap_seconds = 0.04;
  // A longer gap, up to `pivot_gap_seconds`, is filled too when the foot comes down within
  // `min_step_distance` metres (on the ground plane) of where it lifted: a heel lift or a pivot
  // on the ball of the foot, not a step. A walking foot swings for 0.3 s or more and lands
  // 0.3 m or more away; the CMU 131_01 pivots lift for about 0.15 s and land in place.
  double pivot_gap_seconds = 0.2;
  float min_step_distance = 0.08f;
};

// Contact signals of one foot, one value per frame.
struct FootSignals {
  std::vector<float> height;               // lowest foot point, metres (absolute y)
  std::vector<float> speed;                // speed of that point, m/s
  std::vector<glm::vec2> ground_position;  // (x, z) of the foot joint, metres
};

struct FootContacts {
  std::vector<uint8_t> in_contact;   // one per frame: 1 planted, 0 not
  std::vector<ClipRange> intervals;  // the runs of 1, sorted, disjoint
};

struct Contacts {
  FootContacts left, right;
  std::vector<float> ground;  // the ground estimate under the feet per frame, metres (y)
};

// Contact signals of both feet over the whole take (FK in chunks, buffers sized once).
Status ComputeFootSignals(const Take& take, const FootJoints& feet, const ContactOptions& options,
                          FootSignals* left, FootSignals* right);

// Contacts from precomputed signals; `frame_time` in seconds. Both signals must have the same
// length. Fails (kInvalidInput) on inconsistent options (exit below enter, negative times, …).
Result<Contacts> DetectContactsFromSignals(const FootSignals& left, const FootSignals& right,
                                           double frame_time, const ContactOptions& options = {});

// ComputeFootSignals followed by DetectContactsFromSignals.
Result<Contacts> DetectContacts(const Take& take, const FootJoints& feet,
                                const ContactOptions& options = {});

// The runs of non-zero values of `flags` as [first, end) ranges.
std::vector<ClipRange> RunsOf(const std::vector<uint8_t>& flags);

}  // namespace mogra
