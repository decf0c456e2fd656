// Segmentation by example (issue 15): a person marks a few clips of a symbol (one to three
// dribbles, a bow), and matching segments are proposed anywhere in other takes, for any symbol.
//
// How:
//  1. Every take becomes a feature track (annotate/motion_features.h: pelvis-relative feet,
//     hands and head, their velocities, the pelvis' velocity and height, in the body's heading
//     frame and in leg lengths, so the match carries across performers and capture rates).
//  2. Each example is a query: its rows at half the track's rate (and, with `mirror`, the same
//     performed with the other side). Subsequence DTW
//     (annotate/subsequence_dtw.h) gives, for every target row, the cost of the best match of
//     the query ending there (0.5× to 2× the example's tempo) and where it starts.
//  3. Candidates are the local minima of that cost profile (one per stretch of half an example).
//     Each gets confidence = exp(−½ (cost / reference)²), where a symbol's reference is the mean
//     cost of matching its examples against one another (with one example: `single_reference`):
//     a match as close as two of the person's own examples gets 0.61, one twice as far 0.14.
//     Candidates below `min_confidence`, and those the example explains no better than a still
//     body would (`max_still_ratio`), are dropped.
//  4. Non-maximum suppression over all symbols at once, lowest cost first (costs compare across
//     symbols; confidences, scaled by each symbol's own reference, do not): a candidate is
//     dropped when it overlaps one already kept by more than `max_overlap` of the shorter of the
//     two, so a bye and a byebye example cannot both claim one wave. Candidates overlapping an
//     excluded range (the examples themselves, in their own take) the same way are dropped.
//  5. Each kept segment's boundaries move to the nearest cue within `refine_seconds` (and within
//     a quarter of the segment): a foot contact starting or ending, or a pronounced minimum of
//     the whole-body speed (SpeedValleys, annotate/segment.h, the speed segmenter's own cut
//     candidates). Neighbours that overlap after that meet halfway.
//
// ExampleMatcher copies the examples' query rows at Build into one contiguous array, so the
// tracks they came from need not outlive it. Search allocates nothing per cell or per candidate
// once the caller's ExampleSearchWorkspace has grown to the longest target.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "annotate/motion_features.h"
#include "annotate/segment.h"
#include "annotate/subsequence_dtw.h"
#include "body/contacts.h"
#include "core/clip_range.h"
#include "core/result.h"
#include "core/take.h"

namespace mogra {

// Where a segment boundary may move to, in take frames, each list sorted and without repeats.
struct BoundaryCues {
  std::vector<uint32_t> contact_changes;  // a foot's contact starts or ends (either foot)
  std::vector<uint32_t> speed_minima;     // SpeedValleys of the whole-body speed
};

// The cues of a take from its contacts and whole-body speed (BodySpeed); `valleys` sets the
// smoothing and the reach of a speed minimum.
BoundaryCues ComputeBoundaryCues(const Contacts& contacts, const std::vector<float>& body_speed,
                                 double frame_time, const SpeedSegmentOptions& valleys);

// `range` with each boundary moved to the nearest cue at most `radius` frames away (a contact
// change and a speed minimum at the same distance: the contact change). A boundary without a
// cue in reach stays. The result keeps at least `min_frames` frames and stays within
// [0, take_frames); when the moved boundaries would break that, `range` comes back unchanged.
ClipRange RefineBoundaries(ClipRange range, const BoundaryCues& cues, uint32_t radius,
                           uint32_t min_frames, uint32_t take_frames);

// A scored segment for SuppressNonMaxima.
struct ScoredRange {
  ClipRange range;
  float score = 0.0f;  // higher is better
};

// Indices of the segments kept by non-maximum suppression, best first (ties: the earlier
// index): a segment is dropped when it overlaps a kept one by more than `max_overlap` times the
// shorter one's frames. max_overlap = 0 keeps only disjoint segments.
std::vector<size_t> SuppressNonMaxima(std::span<const ScoredRange> segments, float max_overlap);

struct ExampleClip {
  std::string symbol;
  const FeatureTrack* track = nullptr;  // of the example's take; read by Build only
  ClipRange range;                      // take frames
};

struct ExampleSearchOptions {
  SubsequenceDtwOptions dtw;
  // Proposals below this confidence are dropped. 0.6 keeps matches up to about the reference:
  // as close as the examples are to one another.
  float min_confidence = 0.6f;
  // The reference cost of a symbol with one example (motion_features.h distance units): the
  // median of the references measured between three examples of one gesture by performers of
  // other styles on Bandai Namco dataset 1 (0.36–1.41, median 0.75; mogra_bench_examples).
  float single_reference = 0.75f;
  // A candidate whose cost exceeds this many times the stretch's own spread (the RMS distance of
  // its rows from their mean: what a body holding one pose would cost) is dropped: the example
  // explains it no better than standing still. Mostly removes standing starts and ends matched
  // by slow gestures.
  float max_still_ratio = 3.0f;
  float max_overlap = 0.2f;     // SuppressNonMaxima
  double refine_seconds = 0.2;  // RefineBoundaries' radius (also at most 1/4 of the segment)
  // Also search each example performed with the other side (left and right swapped): a wave
  // with the other hand, a crossover dribble that starts on the other side.
  bool mirror = true;
  // An example needs at least this many feature rows (at 30 Hz: 0.13 s).
  uint32_t min_example_rows = 4;
};

struct ExampleProposal {
  ClipRange range;    // take frames, after RefineBoundaries
  ClipRange matched;  // take frames the DTW matched, before refinement
  std::string symbol;
  float confidence = 0.0f;  // (0, 1]
  float cost = 0.0f;        // the DTW match cost
  uint32_t example = 0;     // index into the examples given to Build: the best match
};

// Scratch space of ExampleMatcher::Search; one per thread.
struct ExampleSearchWorkspace {
  DtwWorkspace dtw;
  std::vector<float> cost;
  std::vector<uint32_t> start;
  std::vector<ScoredRange> candidates;
  std::vector<uint32_t> candidate_example;
  std::vector<float> candidate_cost;
  std::vector<double> prefix, prefix_squared;  // of the target's rows and their squared norms
};

// A symbol's examples ready to search with: Build, then Search each target take.
class ExampleMatcher {
 public:
  // Examples and targets may come from takes of different capture rates: their rows are all
  // about rate_hz apart (motion_features.h), and a rate that is no multiple of it (25 fps rows
  // at 25 Hz against 30 Hz) is a tempo difference the DTW absorbs.
  // Fails (kInvalidInput) with no examples, an empty symbol, an example without a track, one
  // whose range is empty or outside its take, one shorter than min_example_rows rows, or
  // options out of range (confidence outside [0, 1), a reference
  // <= 0, overlap outside [0, 1], a still ratio <= 0, a negative radius). Messages name the example
  // by index.
  static Result<ExampleMatcher> Build(std::span<const ExampleClip> examples,
                                      const ExampleSearchOptions& options = {});

  // Proposals in the take of `target`, sorted by first frame, disjoint after refinement except
  // where a neighbour overlap is allowed by max_overlap. `exclude` are take frames never to
  // propose again (the examples of this take, confirmed clips). `cues` may be empty (no
  // refinement).
  Result<std::vector<ExampleProposal>> Search(const FeatureTrack& target, const BoundaryCues& cues,
                                              std::span<const ClipRange> exclude,
                                              ExampleSearchWorkspace& workspace) const;

  // The best match of every example anywhere in `target` (examples in Build's order; an
  // example's mirror counts as the example): what Search ranks its candidates by, before
  // confidences, filters and suppression. For diagnosis (mogra_bench_examples --costs).
  struct BestMatch {
    float cost = 0.0f;  // +infinity when the target is shorter than the example
    ClipRange range;    // take frames
  };
  std::vector<BestMatch> BestMatches(const FeatureTrack& target,
                                     ExampleSearchWorkspace& workspace) const;

  // The cost of every example performed over exactly `range` of `target` (take frames): the
  // DTW path anchored at both ends, so the whole stretch must be explained (an example's
  // mirror counts as the example; +infinity when the stretch is outside the tempo band).
  std::vector<float> SpanCosts(const FeatureTrack& target, ClipRange range,
                               ExampleSearchWorkspace& workspace) const;

  const std::vector<std::string>& symbols() const { return symbols_; }
  uint32_t example_symbol(size_t example) const { return example_symbol_[example]; }
  // The reference cost of each symbol (symbols() order) and how it was decided.
  const std::vector<float>& references() const { return references_; }
  const std::vector<bool>& references_measured() const { return measured_; }
  size_t example_count() const { return example_symbol_.size(); }
  // The cost of example a found within example b (+infinity on the diagonal, or when b is
  // too short to hold a).
  float pair_cost(size_t a, size_t b) const { return pair_cost_[a * example_count() + b]; }

 private:
  std::span<const float> Query(size_t query) const;
  static void AppendMirrored(ExampleMatcher& matcher, size_t query);

  ExampleSearchOptions options_;
  std::vector<std::string> symbols_;
  std::vector<float> references_;
  std::vector<bool> measured_;            // true: from pairs of examples; false: single_reference
  std::vector<float> queries_;            // every example's query rows, contiguous
  std::vector<size_t> query_offset_;      // per query: first value in queries_
  std::vector<uint32_t> query_rows_;      // per query
  std::vector<uint32_t> query_example_;   // per query: the example it was made from
  std::vector<uint32_t> example_symbol_;  // per example: index into symbols_
  std::vector<float> pair_cost_;          // examples × examples, row a: a found within b
};

// A take ready to be searched or to give examples: its feature track and boundary cues.
struct ExampleSearchTake {
  FeatureTrack track;
  BoundaryCues cues;
};

// FindBodyJoints, ComputeFeatureTrack, DetectContacts, BodySpeed and ComputeBoundaryCues on one
// take: what `mogra segment --method examples`, the annotator and mogra_bench_examples all run.
// Their errors pass through (no legs, no upper body, …).
Result<ExampleSearchTake> PrepareExampleSearch(const Take& take,
                                               const MotionFeatureOptions& features = {},
                                               const SpeedSegmentOptions& valleys = {
                                                   .min_seconds = 0.25});

}  // namespace mogra
