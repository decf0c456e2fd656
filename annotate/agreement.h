// Agreement between two annotators' label tracks over the same takes (issue 15 point 6):
// Cohen's kappa on labels over frames, overall and per symbol; boundary agreement; and the frame
// ranges where the two disagree, for a person to open one by one.
//
// Frames. Every frame of every compared take gets one category from each annotator: the symbol of
// the clip covering it, or "unlabelled" (no clip of that annotator covers it). Unlabelled is a
// category of its own, so a clip one annotator drew and the other did not is a disagreement, and
// the kappa of two tracks that label nothing but the same walk is still about where the walk is.
// When clips of one annotator overlap, the later-starting clip's symbol holds the overlapping
// frames (a confirmed clip over a proposed one); `overlap_frames_a/b` count those frames.
//
// Cohen's kappa, with n frames, n_k (A) and m_k (B) frames of category k, and d frames on which A
// and B agree:  kappa = (p_o - p_e) / (1 - p_e),  p_o = d / n,  p_e = sum_k n_k m_k / n^2.
// It is computed from the integer counts, (n d - sum n_k m_k) / (n^2 - sum n_k m_k). It is
// undefined (nullopt, with the reason) when n = 0 (nothing compared) or p_e = 1 (both annotators
// gave every frame one and the same category: chance alone agrees, so agreement says nothing).
// Per symbol s, the kappa is the two-category one of "s" against "anything else".
//
// Boundaries. A track's boundaries in a take are the distinct first and end frames of its clips,
// without the take's own first frame (0) and end (frames): those are no one's decision. A's and
// B's boundaries are matched one to one, closest pairs first, when at most `boundary_tolerance`
// frames apart; the report gives the mean and 90th percentile (nearest rank) of the matched
// pairs' |difference|, the mean signed difference (B - A), and how many of each side's boundaries
// found no partner.
//
// Disagreements are the maximal runs of frames of one take on which A's and B's categories differ
// and stay the same pair, at least `min_disagreement_frames` long, in take and frame order.
//
// Cost: O(frames + clips log clips) per take; buffers are sized once per take and reused.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace mogra {

// One clip of a track as agreement sees it: frames [first, end) of a take and its symbol.
struct LabelledSpan {
  uint32_t first = 0, end = 0;
  std::string symbol;
  bool confirmed = false;  // wins over a proposed clip where two overlap
};

// A take both annotators are compared on: its frame count and each one's clips.
struct TakeTracks {
  int64_t take_id = 0;
  uint32_t frames = 0;
  std::vector<LabelledSpan> a, b;
};

struct AgreementOptions {
  uint32_t boundary_tolerance = 10;      // frames: farther boundaries do not match
  uint32_t min_disagreement_frames = 1;  // shorter disagreement runs are not listed
};

// Kappa and the counts behind it.
struct Kappa {
  std::optional<double> kappa;  // nullopt: undefined, see `undefined_reason`
  std::string undefined_reason;
  double observed = 0.0;  // p_o (0 when there are no frames)
  double chance = 0.0;    // p_e
};

// One category: a symbol, or unlabelled (`symbol` empty).
struct CategoryAgreement {
  std::string symbol;        // "" is unlabelled
  uint64_t frames_a = 0;     // frames A gave this category
  uint64_t frames_b = 0;     // frames B gave it
  uint64_t frames_both = 0;  // frames both gave it
  Kappa kappa;               // this category against every other one
};

struct BoundaryAgreement {
  uint32_t tolerance = 0;
  size_t boundaries_a = 0, boundaries_b = 0;
  size_t matched = 0, unmatched_a = 0, unmatched_b = 0;
  std::optional<double> mean_frames;         // of |B - A| over matched pairs; nullopt: none matched
  std::optional<uint32_t> p90_frames;        // nearest rank
  std::optional<double> mean_signed_frames;  // of B - A: > 0 when B's boundaries come later
};

struct Disagreement {
  int64_t take_id = 0;
  uint32_t first = 0, end = 0;   // take frames, end exclusive
  std::string label_a, label_b;  // "" is unlabelled
  uint32_t frames() const { return end - first; }
};

struct AgreementReport {
  size_t takes = 0;
  uint64_t frames = 0;         // compared, over all takes
  uint64_t agreed_frames = 0;  // same category from both
  uint64_t overlap_frames_a = 0, overlap_frames_b = 0;
  Kappa overall;
  // Unlabelled first, then the symbols in byte order.
  std::vector<CategoryAgreement> categories;
  BoundaryAgreement boundaries;
  std::vector<Disagreement> disagreements;
  uint64_t disagreement_frames = 0;   // in every run, listed or not
  size_t unlisted_disagreements = 0;  // runs shorter than min_disagreement_frames
};

// Clips must lie inside their take ([first, end) with end <= frames, first < end); clips that do
// not are clamped to the take and empty ones ignored.
AgreementReport ComputeAgreement(const std::vector<TakeTracks>& takes,
                                 const AgreementOptions& options = {});

// Cohen's kappa from the counts: n frames, `agreed` of them with one category from both, and
// `chance_products` = sum over categories of (A's frames) x (B's frames).
Kappa CohensKappa(uint64_t frames, uint64_t agreed, uint64_t chance_products);

}  // namespace mogra
