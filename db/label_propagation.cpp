#include "db/label_propagation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "body/body_joints.h"

namespace mogra {
namespace {

// The features of `clips` (all of one take), row-major; none when the take has no legs (or the
// feature's other joints). Fails only when the take cannot be read.
Result<std::optional<std::vector<float>>> TakeFeatures(Library& library, int64_t take_id,
                                                       const std::vector<const Clip*>& clips,
                                                       const KnnFeatureOptions& options) {
  auto take = library.LoadTake(take_id);
  if (!take) return take.error();
  auto feet = FindFootJoints(take->skeleton);
  if (!feet) return std::optional<std::vector<float>>();
  std::vector<ClipRange> ranges;
  ranges.reserve(clips.size());
  for (const Clip* clip : clips) ranges.push_back({clip->first, clip->end});
  // A take the feature cannot describe (no hands or head, a clip past its end) is left out like
  // one without legs: the loop labels the others.
  auto block = ClipFeatures(*take, *feet, ranges, options);
  if (!block) return std::optional<std::vector<float>>();
  return std::optional<std::vector<float>>(std::move(*block));
}

using ClipsByTake = std::map<int64_t, std::vector<const Clip*>>;

}  // namespace

void LiveLabels::AddRowRecord(const Clip& clip) {
  row_of_[clip.id] = rows_.size();
  rows_.push_back({clip.id, clip.take_id, clip.first, clip.end, clip.symbol,
                   clip.status == kConfirmed, clip.confidence});
}

Result<LiveLabels> LiveLabels::Load(ClipStore& store, const LabelPropagationOptions& options,
                                    const Progress& progress) {
  auto clips = store.Find({});
  if (!clips) return clips.error();
  ClipsByTake per_take;
  for (const Clip& clip : *clips) per_take[clip.take_id].push_back(&clip);
  std::vector<float> features;
  std::vector<const Clip*> order;
  std::set<int64_t> skipped;
  size_t done = 0;
  for (const auto& [take_id, take_clips] : per_take) {
    auto block = TakeFeatures(store.library(), take_id, take_clips, options.features);
    if (!block) return block.error();
    if (*block) {
      features.insert(features.end(), (*block)->begin(), (*block)->end());
      order.insert(order.end(), take_clips.begin(), take_clips.end());
    } else {
      skipped.insert(take_id);
    }
    if (progress) progress(++done, per_take.size());
  }
  auto loop = LabelLoop::Build(features, options.features, options.loop);
  if (!loop) return loop.error();
  LiveLabels live(std::move(*loop), options);
  live.skipped_takes_ = std::move(skipped);
  live.fitted_rows_ = order.size();
  std::vector<size_t> changed;
  for (const Clip* clip : order) {
    live.AddRowRecord(*clip);
    if (clip->status == kConfirmed) {
      MOGRA_TRY(live.loop_.Confirm(live.rows_.size() - 1, clip->symbol, changed));
    }
  }
  return live;
}

std::optional<size_t> LiveLabels::RowOf(int64_t clip_id) const {
  auto it = row_of_.find(clip_id);
  if (it == row_of_.end()) return std::nullopt;
  return it->second;
}

Result<PropagationReport> LiveLabels::Sync(ClipStore& store, const std::string& command,
                                           bool write) {
  auto clips = store.Find({});
  if (!clips) return clips.error();
  if (clips->size() > 2 * fitted_rows_ + 16) {
    auto reloaded = Load(store, options_);
    if (!reloaded) return reloaded.error();
    *this = std::move(*reloaded);
  }
  PropagationReport report;
  std::vector<size_t> changed;  // the loop's; Sync compares with the catalog instead
  std::vector<bool> seen(rows_.size(), false);
  ClipsByTake fresh;  // clips the loop has no row for (new, or re-cut)
  for (const Clip& clip : *clips) {
    if (skipped_takes_.count(clip.take_id)) continue;
    auto it = row_of_.find(clip.id);
    if (it != row_of_.end() && loop_.state(it->second) != LabelLoop::RowState::kRemovedRow) {
      const size_t row = it->second;
      Row& record = rows_[row];
      if (record.first != clip.first || record.end != clip.end) {
        loop_.Remove(row, changed);  // re-cut: its feature is another one
        fresh[clip.take_id].push_back(&clip);
        continue;
      }
      seen[row] = true;
      const bool confirmed = clip.status == kConfirmed;
      if (confirmed) {
        MOGRA_TRY(loop_.Confirm(row, clip.symbol, changed));  // a no-op when nothing changed
      } else if (record.confirmed) {
        loop_.Unconfirm(row, changed);
      }
      record.symbol = clip.symbol;
      record.confirmed = confirmed;
      record.confidence = clip.confidence;
    } else {
      fresh[clip.take_id].push_back(&clip);
    }
  }
  for (size_t row = 0; row < seen.size(); ++row) {
    if (!seen[row] && loop_.state(row) != LabelLoop::RowState::kRemovedRow) {
      loop_.Remove(row, changed);
    }
  }
  for (const auto& [take_id, take_clips] : fresh) {
    auto block = TakeFeatures(store.library(), take_id, take_clips, options_.features);
    if (!block) return block.error();
    if (!*block) {
      skipped_takes_.insert(take_id);
      continue;
    }
    const uint32_t dim = loop_.dimension();
    for (size_t i = 0; i < take_clips.size(); ++i) {
      auto row = loop_.AddRow(std::span(**block).subspan(i * dim, dim));
      if (!row) return row.error();
      AddRowRecord(*take_clips[i]);
      if (take_clips[i]->status == kConfirmed) {
        MOGRA_TRY(loop_.Confirm(*row, take_clips[i]->symbol, changed));
      }
      ++report.featured;
    }
  }
  // Every proposal that differs from the catalog's, in one command.
  std::vector<ClipStore::Proposal> proposals;
  std::vector<size_t> written;
  for (size_t row = 0; row < rows_.size(); ++row) {
    const LabelLoop::RowState state = loop_.state(row);
    if (state == LabelLoop::RowState::kRemovedRow) continue;
    ++report.clips;
    if (state == LabelLoop::RowState::kConfirmedRow) {
      ++report.confirmed;
      continue;
    }
    const LabelLoop::Prediction& p = loop_.prediction(row);
    if (!p.known || !write) continue;
    const std::string& symbol = loop_.vocabulary()[p.label];
    const double confidence = std::clamp(static_cast<double>(p.confidence), 0.0, 1.0);
    const Row& record = rows_[row];
    if (!record.confidence) continue;  // a person's label, not a machine proposal: kept
    if (p.nearest_distance > options_.open_radius && loop_.ConfirmedWith(record.symbol) == 0)
      continue;  // a symbol the loop has no example of, and nothing confirmed near: kept
    // The annotation log keeps 15 significant digits, so an undone value comes back within 1e-15:
    // a confidence that close is the same proposal.
    if (record.symbol == symbol && std::abs(*record.confidence - confidence) < 1e-9) continue;
    proposals.push_back({record.clip_id, symbol, confidence});
    written.push_back(row);
    if (record.symbol != symbol) ++report.relabelled;
  }
  if (!proposals.empty()) {
    auto applied = store.ApplyProposals(proposals, command);
    if (!applied) return applied.error();
    report.changed = *applied;
  }
  for (size_t i = 0; i < written.size(); ++i) {
    Row& record = rows_[written[i]];
    record.symbol = proposals[i].symbol;
    record.confidence = proposals[i].confidence;
    report.changed_clips.push_back(record.clip_id);
  }
  std::sort(report.changed_clips.begin(), report.changed_clips.end());
  return report;
}

std::vector<QueuedClip> LiveLabels::Queue(LabelLoop::QueueOrder order, size_t limit) const {
  std::vector<QueuedClip> out;
  for (const LabelLoop::QueueEntry& e : loop_.Queue(order, limit)) {
    out.push_back({rows_[e.row].clip_id, e.gain});
  }
  return out;
}

Result<PropagationReport> PropagateLabels(ClipStore& store, const LabelPropagationOptions& options,
                                          const LiveLabels::Progress& progress) {
  auto live = LiveLabels::Load(store, options, progress);
  if (!live) return live.error();
  if (live->loop().confirmed_count() == 0) {
    return MakeError(ErrorCode::kInvalidInput,
                     "no confirmed clips to learn from: confirm some first");
  }
  return live->Sync(store, "label --propagate --k " + std::to_string(options.loop.k));
}

}  // namespace mogra
