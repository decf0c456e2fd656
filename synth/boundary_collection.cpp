// CollectBoundaries (transition_index.h): the index's input, read from a library, reusing an
// older index's features for the takes that did not change.
#include <algorithm>
#include <map>
#include <optional>

#include "db/clips.h"
#include "synth/transition_index.h"

namespace mogra {

constexpr uint32_t kDim = kBoundaryDimension;

namespace {

// Where an older index has each clip: its row, or its skip reason.
struct PreviousClips {
  explicit PreviousClips(const BoundarySet* previous) : set(previous) {
    if (!set) return;
    for (uint32_t r = 0; r < set->clips.size(); ++r) rows.emplace(set->clips[r].clip_id, r);
    for (size_t i = 0; i < set->skipped.size(); ++i) skipped.emplace(set->skipped[i].first, i);
  }
  // The previous row of `clip` when its take and frames are unchanged.
  std::optional<uint32_t> Row(const Clip& clip) const {
    const auto it = rows.find(clip.id);
    if (it == rows.end()) return std::nullopt;
    const BoundaryClip& old = set->clips[it->second];
    if (old.take_id != clip.take_id || old.first != clip.first || old.end != clip.end) {
      return std::nullopt;
    }
    return it->second;
  }
  const BoundarySet* set;
  std::map<int64_t, uint32_t> rows;
  std::map<int64_t, size_t> skipped;
};

}  // namespace

Result<BoundarySet> CollectBoundaries(Library& library, const BoundaryFeatureOptions& options,
                                      const std::function<void(size_t, size_t)>& progress,
                                      const BoundarySet* previous, size_t* reused_takes) {
  BoundarySet set;
  set.feature_options = options;
  auto revision = library.CatalogRevision();
  if (!revision) return revision.error();
  set.catalog_revision = *revision;
  auto clips = ClipStore(library, "mogra index").Find({});
  if (!clips) return clips.error();
  std::map<int64_t, std::vector<const Clip*>> per_take;
  std::map<std::string, uint32_t> symbol_ids;
  for (const Clip& clip : *clips) {
    if (clip.symbol.empty()) continue;
    per_take[clip.take_id].push_back(&clip);
    symbol_ids.emplace(clip.symbol, 0);
  }
  for (auto& [symbol, id] : symbol_ids) {
    id = static_cast<uint32_t>(set.symbols.size());
    set.symbols.push_back(symbol);
  }
  const bool reusable = previous != nullptr &&
                        previous->feature_options.window_seconds == options.window_seconds &&
                        previous->starts.size() == previous->clips.size() * kDim &&
                        previous->ends.size() == previous->starts.size();
  const PreviousClips old(reusable ? previous : nullptr);
  if (reused_takes) *reused_takes = 0;
  size_t done = 0;
  std::vector<ClipRange> ranges;
  for (const auto& [take_id, take_clips] : per_take) {
    if (progress) progress(done++, per_take.size());
    const auto add = [&](const Clip* clip) {
      set.clips.push_back({clip->id, clip->take_id, clip->first, clip->end,
                           symbol_ids.at(clip->symbol), clip->status == kConfirmed});
    };
    // Reuse: every clip of the take has a previous row, or every one was skipped before.
    const bool all_rows = reusable && std::all_of(take_clips.begin(), take_clips.end(),
                                                  [&](const Clip* c) { return old.Row(*c); });
    const bool all_skipped =
        reusable && std::all_of(take_clips.begin(), take_clips.end(),
                                [&](const Clip* c) { return old.skipped.count(c->id) > 0; });
    if (all_rows) {
      for (const Clip* clip : take_clips) {
        const auto row = static_cast<std::ptrdiff_t>(*old.Row(*clip)) * kDim;
        set.starts.insert(set.starts.end(), previous->starts.begin() + row,
                          previous->starts.begin() + row + kDim);
        set.ends.insert(set.ends.end(), previous->ends.begin() + row,
                        previous->ends.begin() + row + kDim);
        add(clip);
      }
      if (reused_takes) ++*reused_takes;
      continue;
    }
    if (all_skipped) {
      for (const Clip* clip : take_clips) {
        set.skipped.emplace_back(clip->id, previous->skipped[old.skipped.at(clip->id)].second);
      }
      if (reused_takes) ++*reused_takes;
      continue;
    }
    auto take = library.LoadTake(take_id);
    if (!take) return take.error();
    auto joints = FindBodyJoints(take->skeleton);
    if (!joints) {
      for (const Clip* clip : take_clips)
        set.skipped.emplace_back(clip->id, joints.error().message);
      continue;
    }
    ranges.clear();
    for (const Clip* clip : take_clips) ranges.push_back({clip->first, clip->end});
    const size_t base = set.starts.size();
    set.starts.resize(base + ranges.size() * kDim);
    set.ends.resize(base + ranges.size() * kDim);
    MOGRA_TRY(ComputeBoundaryFeatures(*take, *joints, ranges, options,
                                      std::span(set.starts).subspan(base),
                                      std::span(set.ends).subspan(base)));
    for (const Clip* clip : take_clips) add(clip);
  }
  if (progress) progress(per_take.size(), per_take.size());
  return set;
}

}  // namespace mogra
