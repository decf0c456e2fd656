// kNN label propagation: a fixed-length feature per clip, and a FLANN index over the features of
// confirmed clips that proposes a symbol (with a confidence) for every other clip (issue 3,
// `mogra label --propagate [--k N]`).
//
// The feature of a clip [first, end) ("duration, root velocity profile, and joint positions in
// the root frame resampled to a fixed length"), with N = KnnFeatureOptions::samples:
//
//   block     dims  content
//   duration  1     (end - first) · frame_time, seconds
//   velocity  3N    pelvis velocity (lateral, vertical, forward), m/s, averaged over N equal
//                   sub-intervals of the clip, in the clip's facing frame
//   pose      15N   left foot, right foot, left hand, right hand and head minus the pelvis
//                   (lateral, up, forward), metres, at N evenly spaced times (first and last
//                   frame included), in the clip's facing frame
//   heading   2     only with DirectionReference::kCaptureZ: the clip's facing in the capture
//                   frame (x, z), unit length
//
// The joints are FindKeyJoints' (body/body_joints.h). "Pelvis" is FootJoints::pelvis, not the BVH
// root (Bandai Namco's root joint stands still while its child Hips moves). The clip's facing frame
// is the mean over the clip's frames of FacingDirection (hip line), not its first frame: a half
// cycle starts at a heel strike, when the pelvis is rotated towards the leading leg by 5-10°, and
// the mean cancels that sway. Forward is that facing, up is +Y, lateral is positive to the body's
// left. Everything is relative to the pelvis and rotated into that frame, so the feature does not
// change when the take is moved or turned about the vertical (except the heading block, which
// exists to name world directions: Bandai Namco dataset 1's walk-left/right are forward walks
// towards ±X). Positions at a fractional frame are linearly interpolated; the last sample is the
// frame `end` when it lies in the take (the half cycle's closing strike) and end - 1 otherwise.
//
// The dimension depends only on the options, never on the skeleton: KnnFeatureDimension.
// Features are raw (physical units); LabelPropagator::Build normalises each dimension by its
// standard deviation over the confirmed set and then scales each block by weight / sqrt(size),
// so that every block adds about the same (weight²) to a squared distance however many
// dimensions it has.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "annotate/rules.h"
#include "body/body_joints.h"
#include "core/clip_range.h"
#include "core/result.h"
#include "core/skeleton.h"
#include "core/take.h"

namespace mogra {

struct KnnFeatureOptions {
  // Samples per profile (N above), >= 2. 8 resolves a half cycle's phases (strike, mid-stance,
  // push-off, swing) twice over; the duration block carries the tempo.
  uint32_t samples = 8;
  DirectionReference reference = DirectionReference::kFacing;
  // Relative weight of each block in the distance (see the file comment).
  float duration_weight = 1.0f;
  float velocity_weight = 1.0f;
  float pose_weight = 1.0f;
  float heading_weight = 1.0f;  // used with kCaptureZ only
};

// The weights for clips that are not steps (a bow, a wave, a punch, a call): the pose profile
// alone. A gesture's duration varies with the performer's style (Bandai Namco's bows last 1.2 s
// to 6.1 s), its pelvis hardly moves, and the capture heading says where the performer stood, so
// those blocks are noise between gestures (mogra_bench_effort: the non-locomotion sessions need
// 29 confirmations instead of 34 with them; docs/benchmarks.md).
KnnFeatureOptions GestureKnnFeatureOptions(KnnFeatureOptions options = {});

struct FeatureBlock {
  std::string_view name;  // "duration", "velocity", "pose", "heading"
  uint32_t offset = 0;    // first dimension
  uint32_t size = 0;
  float weight = 1.0f;
};

// The blocks in feature order; their sizes add up to KnnFeatureDimension(options).
std::vector<FeatureBlock> KnnFeatureBlocks(const KnnFeatureOptions& options);
uint32_t KnnFeatureDimension(const KnnFeatureOptions& options);

// The feature of one clip. Fails (kInvalidInput) for an empty range, one outside the take, or
// samples < 2; FindKeyJoints' errors pass through.
Result<std::vector<float>> ClipFeature(const Take& take, const FootJoints& feet, ClipRange range,
                                       const KnnFeatureOptions& options = {});

// Features of many clips of one take, row-major (ranges.size() × dimension), with one FK buffer
// sized for the longest clip. Fails as ClipFeature for the first bad range.
Result<std::vector<float>> ClipFeatures(const Take& take, const FootJoints& feet,
                                        std::span<const ClipRange> ranges,
                                        const KnnFeatureOptions& options = {});

// The distance every kNN of clips measures in: each dimension (x - mean) · scale, fitted over a
// set of features (FeatureScale::Fit: per-dimension standard deviation, then each block scaled by
// weight / sqrt(size), so every block adds about weight² to a squared distance; a dimension
// constant over the set gets scale 0). LabelPropagator fits it on its confirmed clips, LabelLoop
// (annotate/label_loop.h) on every clip it holds.
struct FeatureScale {
  std::vector<float> mean, scale;  // one per dimension
  void Fit(std::span<const float> features, uint32_t dim, std::span<const FeatureBlock> blocks);
  void Apply(const float* in, float* out) const {
    for (size_t d = 0; d < mean.size(); ++d) out[d] = (in[d] - mean[d]) * scale[d];
  }
};

// The one vote rule of kNN labels: neighbour i (labels[i], nearest first, squared distance
// squared[i]) weighs 1 / (distance + distance_epsilon); the label with the largest total wins,
// a tie to the one whose neighbour came first (the nearest). `votes` (one slot per label, all
// zero; grown as needed and left zero) and `order` are the caller's scratch, so a loop over many
// clips allocates nothing. No neighbours: label 0, confidence 0.
struct KnnVote {
  uint32_t label = 0;
  float confidence = 0.0f;        // the winner's share of the vote weight, (0, 1]
  float nearest_distance = 0.0f;  // sqrt(squared[0])
};
KnnVote VoteNeighbours(std::span<const uint32_t> labels, std::span<const float> squared,
                       float distance_epsilon, std::vector<float>& votes,
                       std::vector<uint32_t>& order);

struct PropagatorOptions {
  // Exact linear search up to this many confirmed clips, a randomized KD-tree forest beyond.
  // Features have 100+ dimensions, where a KD-tree forest only pays off with many thousands of
  // points; below that, linear search is fast (4000 × 147 floats per query: well under a
  // millisecond) and exact, so results do not depend on the tree's random splits.
  uint32_t max_linear = 4000;
  int trees = 8;      // KD-tree forest size (FLANN KDTreeIndexParams)
  int checks = 256;   // leaves visited per query (FLANN SearchParams): precision versus time
  uint32_t seed = 1;  // FLANN's random splits, for reproducible forests
  // Votes weigh 1 / (distance + distance_epsilon), distances in normalised units; the epsilon
  // keeps an exact duplicate from taking an infinite weight.
  float distance_epsilon = 1e-3f;
};

struct LabelPrediction {
  std::string symbol;
  // The winning symbol's share of the k neighbours' vote weights, in (0, 1]: 1 when all agree.
  float confidence = 0.0f;
  float nearest_distance = 0.0f;  // to the nearest confirmed clip, normalised units
};

// Proposes symbols from the features of confirmed clips: Build, then Predict. Movable, not
// copyable (FLANN's index points into the propagator's own copy of the normalised features).
class LabelPropagator {
 public:
  LabelPropagator();
  ~LabelPropagator();
  LabelPropagator(LabelPropagator&&) noexcept;
  LabelPropagator& operator=(LabelPropagator&&) noexcept;

  // `features` is row-major, symbols.size() rows of KnnFeatureDimension(feature_options) values
  // made with those options. Replaces any earlier index; on failure the earlier one is kept. Fails
  // (kInvalidInput) on no clips, a size mismatch, an empty symbol or a non-finite value.
  Status Build(std::span<const float> features, std::span<const std::string> symbols,
               const KnnFeatureOptions& feature_options, const PropagatorOptions& options = {});

  // The weighted majority of the k nearest confirmed clips (k is clamped to size(); a tie goes
  // to the symbol with the nearest neighbour). Fails (kInvalidInput) before Build, for k == 0, or
  // for a feature of the wrong dimension.
  Result<LabelPrediction> Predict(std::span<const float> feature, uint32_t k = 5) const;
  // Predict for every row of a row-major feature matrix, in one FLANN query.
  Result<std::vector<LabelPrediction>> PredictAll(std::span<const float> features,
                                                  uint32_t k = 5) const;

  size_t size() const;         // confirmed clips in the index
  uint32_t dimension() const;  // 0 before Build
  bool exact() const;          // linear search (true) or KD-tree forest (false)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mogra
