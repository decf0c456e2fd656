// kNN label propagation over the catalog: `mogra label --propagate` (one full pass) and the
// annotator's learning loop (issue 15, point 3: every confirm or correction re-propagates
// incrementally). Both are one LiveLabels: every clip's feature (annotate/knn_labels.h
// ClipFeatures, each take loaded once) in an annotate/label_loop.h LabelLoop, and the proposals
// written through ClipStore::ApplyProposals in one command.
//
// Which clips: every clip of a take with the feature's joints (legs, hands, head:
// body/FindKeyJoints); clips of other takes are left out (`skipped_takes`). The confirmed clips
// are the examples; every machine proposal (a proposed clip with a confidence: a segmenter's, an
// earlier propagation's) gets the kNN's symbol and confidence once at least one clip is confirmed
// (before that, proposals stay as their segmenter made them; and one whose symbol no clip is
// confirmed with stays unless a confirmed clip is near: LabelPropagationOptions::open_radius).
// A proposed clip without a
// confidence is a person's label (drawn or relabelled by hand: ClipStore::Label clears the
// confidence) and is never overwritten. The distance's scale is fitted over every clip when Load
// runs and kept for clips added later; a new LiveLabels (the next server start, the next `label
// --propagate`) fits it again, and so does a Sync that finds more than twice as many clips (plus
// 16) as the scale was fitted over (a database that started empty).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "annotate/knn_labels.h"
#include "annotate/label_loop.h"
#include "core/result.h"
#include "db/clips.h"

namespace mogra {

struct LabelPropagationOptions {
  KnnFeatureOptions features;
  LabelLoopOptions loop;
  // A proposal whose symbol no clip is confirmed with (a segmenter's walk when only bows are
  // confirmed) is relabelled only when its nearest confirmed clip is at most this far
  // (normalised units, annotate/knn_labels.h FeatureScale): kNN knows only the symbols it has
  // examples of, so a clip far from all of them keeps its segmenter's guess. Two random clips
  // are about sqrt(2 Σ block weight²) = 2.4 apart; on Bandai's locomotion, leaving one style out,
  // a right kNN proposal's nearest confirmed clip is 0.84 away (median; p90 1.36), a gesture's
  // 1.12 (p90 1.55) (mogra_bench_effort prints them).
  float open_radius = 1.5f;
};

// What one Load or Sync did.
struct PropagationReport {
  size_t clips = 0;                    // clips in the loop (takes with legs)
  size_t confirmed = 0;                // of which confirmed
  size_t changed = 0;                  // proposals written (symbol or confidence)
  size_t relabelled = 0;               // of which with another symbol
  size_t featured = 0;                 // clips whose feature was computed (new or re-cut clips)
  std::vector<int64_t> changed_clips;  // the ids written, ascending
};

// A proposed clip in the loop's queue.
struct QueuedClip {
  int64_t clip_id = 0;
  float gain = 0.0f;  // LabelLoop::QueueEntry::gain
};

class LiveLabels {
 public:
  // (takes done, takes total) while features are computed.
  using Progress = std::function<void(size_t, size_t)>;

  // Every clip of the catalog and its feature; the confirmed ones confirmed in the loop. Writes
  // nothing. Fails when a take cannot be loaded or a feature cannot be computed.
  static Result<LiveLabels> Load(ClipStore& store, const LabelPropagationOptions& options = {},
                                 const Progress& progress = {});

  // Brings the loop in line with the catalog as it is now (clips added, removed or re-cut,
  // confirmed, corrected, un-confirmed: by this server, the CLI or an undo), then writes every
  // proposal that differs from the catalog's with one ClipStore::ApplyProposals: one transaction,
  // one batch of the annotation log named `command` (none when nothing differs). The first Sync
  // after Load writes whatever earlier propagation left stale; later ones only what the edit
  // changed. With write == false (after an undo, which restores the proposals the undone edit
  // changed) nothing is written: the loop only follows the catalog, and a later Sync writes
  // whatever still differs.
  Result<PropagationReport> Sync(ClipStore& store, const std::string& command, bool write = true);

  // Proposed clips, best to confirm next first (LabelLoop::Queue), at most `limit`.
  std::vector<QueuedClip> Queue(LabelLoop::QueueOrder order, size_t limit) const;

  const LabelLoop& loop() const { return loop_; }
  const std::set<int64_t>& skipped_takes() const { return skipped_takes_; }
  // The loop's row of a clip (none for a clip of a skipped take or one the loop has not seen).
  std::optional<size_t> RowOf(int64_t clip_id) const;

 private:
  struct Row {
    int64_t clip_id = 0, take_id = 0;
    uint32_t first = 0, end = 0;
    std::string symbol;  // as the catalog has it
    bool confirmed = false;
    std::optional<double> confidence;
  };
  LiveLabels(LabelLoop loop, const LabelPropagationOptions& options)
      : options_(options), loop_(std::move(loop)) {}
  void AddRowRecord(const Clip& clip);

  LabelPropagationOptions options_;
  LabelLoop loop_;
  size_t fitted_rows_ = 0;  // rows the scale was fitted over
  std::vector<Row> rows_;   // one per loop row
  std::unordered_map<int64_t, size_t> row_of_;
  std::set<int64_t> skipped_takes_;
};

// `label --propagate` and Python's Database.propagate: Load, then one Sync writing every
// proposal that differs, as the batch "label --propagate --k K". kInvalidInput when the store's
// track has no confirmed clip to learn from.
Result<PropagationReport> PropagateLabels(ClipStore& store,
                                          const LabelPropagationOptions& options = {},
                                          const LiveLabels::Progress& progress = {});

}  // namespace mogra
