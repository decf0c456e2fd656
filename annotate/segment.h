// Segmenters: cut a take into proposed clips.
//
// `contacts` (SegmentHalfCycles) cuts locomotion into half cycles, the paper's terminals ("a half
// cycle of walk"). A half cycle runs from the frame where one foot's contact starts (its heel
// strike, or toe strike in a sprint) to the frame where the other foot's next contact starts:
// [strike of foot A, strike of foot B), with B != A. Consecutive half cycles share their
// boundary, so a stretch of walking is covered without gaps, alternating left and right leads.
// Only locomotion is emitted: stretches without alternating strikes (standing, both feet
// planted for longer than `max_seconds`, shuffling one foot) are left out, for the speed
// segmenter or a person to cut. A contact that is already under way at frame 0 has no known
// strike, so walking that starts before the take does begins at the first strike inside it.
//
// `speed` (SegmentBySpeed) cuts at pronounced local minima of whole-body joint speed, for
// non-cyclic actions (a bow, a punch), with a minimum and maximum clip length; its clips cover
// the take.
#pragma once

#include <cstdint>
#include <vector>

#include "body/body_joints.h"
#include "body/contacts.h"
#include "core/clip_range.h"
#include "core/result.h"
#include "core/take.h"

namespace mogra {

enum class Foot : uint8_t { kLeft, kRight };

struct HalfCycle {
  ClipRange range;
  Foot lead = Foot::kLeft;  // the foot whose contact starts at range.first
};

struct HalfCycleOptions {
  // A half cycle lasts 0.25–0.4 s in a sprint, 0.5–0.6 s in a normal walk and up to ~0.9 s in a
  // slow, tired walk (measured on Bandai Namco dataset 1). Longer than `max_seconds` means the
  // feet paused between the strikes (not locomotion); shorter than `min_seconds` is a detection
  // glitch.
  double min_seconds = 0.15;
  double max_seconds = 1.2;
};

// Half cycles of `contacts`, sorted, non-overlapping, each within the take. `frame_time` in
// seconds.
std::vector<HalfCycle> SegmentHalfCycles(const Contacts& contacts, double frame_time,
                                         const HalfCycleOptions& options = {});

struct SpeedSegmentOptions {
  double min_seconds = 0.5;  // no clip shorter (unless the take itself is)
  double max_seconds = 4.0;  // no clip longer; must be >= 2 * min_seconds
  // Centred moving average of the speed signal: 0.2 s removes marker jitter while keeping the
  // pause between two gestures (about 0.3 s or longer).
  double smoothing_seconds = 0.2;
  // A local minimum is a cut candidate when it is at most this fraction of the highest speed
  // within min_seconds on both sides: a real pause, not a ripple.
  float valley_ratio = 0.6f;
};

// Whole-body speed per frame, m/s: the mean over joints of the speed of each joint relative to
// the pelvis (backward differences; frame 0 copies frame 1). Relative to the pelvis because the
// speed segmenter looks for pauses between actions: global speeds add the travel of the whole
// body, which during a walk or a turn hides the pauses of the limbs. Computed with a PoseStream
// (buffers sized once).
std::vector<float> BodySpeed(const Take& take, const FootJoints& feet);

// Clips that cover [0, frames) of the take in order; fails on inconsistent options.
Result<std::vector<ClipRange>> SegmentBySpeed(const Take& take, const FootJoints& feet,
                                              const SpeedSegmentOptions& options = {});
// The same from a precomputed speed signal (one value per frame).
Result<std::vector<ClipRange>> SegmentSpeedSignal(const std::vector<float>& speed,
                                                  double frame_time,
                                                  const SpeedSegmentOptions& options = {});

// The speed segmenter's cut candidates, sorted: frames where the speed smoothed over
// `smoothing_seconds` has a local minimum at most `valley_ratio` of its highest value within
// `min_seconds` on both sides (a real pause, not a ripple). Segmentation by example refines its
// boundaries to these (annotate/example_search.h). Empty for frame_time <= 0.
std::vector<uint32_t> SpeedValleys(const std::vector<float>& speed, double frame_time,
                                   const SpeedSegmentOptions& options = {});

}  // namespace mogra
