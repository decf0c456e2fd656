// The learning loop's kNN (issue 15, point 3): every clip's feature in memory, the confirmed set,
// and for every proposed clip its k nearest confirmed clips, kept up to date one confirm,
// correction, un-confirm, addition or removal at a time.
//
// A confirm of clip c can change only the proposed clips that c enters the k nearest of: those
// closer to c than their current k-th neighbour (or with fewer than k). One pass over the
// proposed rows (a distance each) finds them and re-votes only those. A correction of a confirmed
// clip's symbol re-votes the proposed clips that have it among their neighbours; un-confirming or
// removing a confirmed clip re-scans only those. The result is exactly a full re-propagation
// (Recompute) of the same confirmed set: neighbours are ordered by (squared distance, row), both
// paths compute each distance with the same function, and the vote is knn_labels.h's
// VoteNeighbours.
//
// Distances are knn_labels.h's FeatureScale, fitted once, in Build, over every row given (the
// confirmed and the proposed clips alike: the population the loop labels), and kept for rows added
// later, so a confirm never rescales the space. Exact linear scans: with D = 147 dimensions a
// confirm costs one distance per proposed row (10,000 rows: ~1.5 M multiply-adds, well under a
// millisecond).
//
// Rows are indices in the order given (Build's rows, then AddRow's); a removed row keeps its index
// and is never reused. Not thread-safe; the caller serialises.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "annotate/knn_labels.h"
#include "core/result.h"

namespace mogra {

struct LabelLoopOptions {
  uint32_t k = 5;                  // neighbours per vote, >= 1
  float distance_epsilon = 1e-3f;  // as PropagatorOptions::distance_epsilon
  size_t gain_pool = 64;           // Queue(kExpectedGain): the least certain rows it weighs
};

class LabelLoop {
 public:
  enum class RowState : uint8_t { kProposedRow, kConfirmedRow, kRemovedRow };
  // What the kNN proposes for a proposed row; known == false while nothing is confirmed.
  struct Prediction {
    bool known = false;
    uint32_t label = 0;  // index into vocabulary()
    float confidence = 0.0f;
    float nearest_distance = 0.0f;
    bool operator==(const Prediction&) const = default;
  };
  enum class QueueOrder {
    kLeastCertain,  // the lowest confidence first (no prediction counts as 0)
    // Of the gain_pool least certain rows, the one whose confirmation is worth most first:
    // (1 - c_p) + Σ_q (1 - c_q) · w_pq / (w_pq + W_q + W_0) over the proposed rows q it would
    // enter the k nearest of (w_pq its vote weight there, W_q q's current vote weight, c its
    // confidence): its own doubt plus the share of the vote it would take in doubtful clips.
    // W_0, the weight of a neighbour at the distance two random clips have (the scale makes
    // that sqrt(2 Σ block weight²)), keeps a clip that is merely nearest to many unlabelled ones
    // from counting them whole: with nothing confirmed it prefers the middle of a dense group,
    // then the groups no confirmed clip is near. The rest follow, least certain first.
    kExpectedGain,
  };
  struct QueueEntry {
    size_t row = 0;
    float gain = 0.0f;  // kExpectedGain's; 1 - confidence for kLeastCertain
  };

  // `features` is row-major, rows × KnnFeatureDimension(feature_options); every row starts
  // proposed. Fails (kInvalidInput) on a size mismatch, a non-finite value, or k == 0.
  static Result<LabelLoop> Build(std::span<const float> features,
                                 const KnnFeatureOptions& feature_options,
                                 const LabelLoopOptions& options = {});

  // A new proposed row (a clip added or re-cut), in the scale fitted by Build; its prediction is
  // computed. Fails (kInvalidInput) on a wrong size or a non-finite value.
  Result<size_t> AddRow(std::span<const float> feature);

  // The edits. Each appends to `changed` the proposed rows (other than `row`) whose Prediction
  // changed, each once, ascending. Confirm of a confirmed row with another symbol is a correction;
  // with its own symbol, nothing. Unconfirm makes a confirmed row proposed again (its own
  // prediction is then computed; it is not in `changed`). Remove drops a row for good. An
  // out-of-range or removed row does nothing. Confirm fails only on an empty symbol.
  Status Confirm(size_t row, std::string_view symbol, std::vector<size_t>& changed);
  void Unconfirm(size_t row, std::vector<size_t>& changed);
  void Remove(size_t row, std::vector<size_t>& changed);

  // Every proposed row's neighbours and prediction from scratch: a full re-propagation.
  void Recompute();

  size_t rows() const { return state_.size(); }
  uint32_t dimension() const { return dim_; }
  uint32_t k() const { return options_.k; }
  RowState state(size_t row) const { return state_[row]; }
  size_t confirmed_count() const { return confirmed_.size(); }
  // The confirmed symbol of a confirmed row (empty otherwise).
  std::string_view symbol(size_t row) const;
  // The kNN's proposal for a proposed row (known == false for other rows).
  const Prediction& prediction(size_t row) const { return prediction_[row]; }
  const std::vector<std::string>& vocabulary() const { return vocabulary_; }
  // How many confirmed rows carry `symbol` now.
  size_t ConfirmedWith(std::string_view symbol) const;

  // Proposed rows in `order`, at most `limit`.
  std::vector<QueueEntry> Queue(QueueOrder order, size_t limit) const;

 private:
  LabelLoop() = default;
  uint32_t LabelOf(std::string_view symbol);
  // Squared distance, or any value above `bound` once it is certainly above it.
  float Distance2(size_t a, size_t b, float bound) const;
  float Bound(size_t q) const;  // q's k-th neighbour's squared distance (infinity below k)
  // Whether (d2, row) ranks before proposed row q's current k-th neighbour (or q has fewer).
  bool Enters(size_t q, float d2, size_t row) const;
  void Insert(size_t q, float d2, size_t row);  // into q's sorted neighbour list
  void Scan(size_t q);                          // q's neighbours from every confirmed row
  // Re-votes q; true (and q appended to changed) when its prediction changed.
  bool Revote(size_t q);
  bool HasNeighbour(size_t q, size_t row) const;

  uint32_t dim_ = 0;
  LabelLoopOptions options_;
  FeatureScale scale_;
  float prior_weight_ = 0.0f;  // W_0 above
  std::vector<float> data_;    // normalised features, rows × dim
  std::vector<RowState> state_;
  std::vector<uint32_t> label_;      // confirmed rows: index into vocabulary_
  std::vector<size_t> label_count_;  // confirmed rows per vocabulary entry
  std::vector<std::string> vocabulary_;
  std::unordered_map<std::string, uint32_t> label_index_;
  std::vector<size_t> confirmed_;           // the confirmed rows, in no particular order
  std::vector<size_t> confirmed_position_;  // row → index into confirmed_
  // Per row, k slots: neighbour rows and squared distances, nearest first; count used.
  std::vector<uint32_t> neighbour_;
  std::vector<float> neighbour_d2_;
  std::vector<uint32_t> neighbour_count_;
  std::vector<Prediction> prediction_;
  // Scratch for VoteNeighbours.
  std::vector<float> votes_;
  std::vector<uint32_t> vote_order_, vote_labels_;
};

}  // namespace mogra
