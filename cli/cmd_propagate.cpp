// label --propagate: kNN label propagation from confirmed clips to proposed ones.
#include <cstdio>
#include <map>

#include "annotate/knn_labels.h"
#include "body/body_joints.h"
#include "cli/context.h"
#include "cli/output.h"
#include "db/clips.h"

namespace mogra::cli {
namespace {

// Features of `clips` (all of one take) appended to `features`; false when the take has no legs.
Result<bool> AppendFeatures(Library& library, int64_t take_id,
                            const std::vector<const Clip*>& clips, const KnnFeatureOptions& options,
                            std::vector<float>& features) {
  auto take = library.LoadTake(take_id);
  if (!take) return take.error();
  auto feet = FindFootJoints(take->skeleton);
  if (!feet) return false;
  std::vector<ClipRange> ranges;
  ranges.reserve(clips.size());
  for (const Clip* clip : clips) ranges.push_back({clip->first, clip->end});
  auto block = ClipFeatures(*take, *feet, ranges, options);
  if (!block) return block.error();
  features.insert(features.end(), block->begin(), block->end());
  return true;
}

struct FeatureSet {
  std::vector<float> features;
  std::vector<const Clip*> clips;  // one per feature row
};

Result<FeatureSet> Features(Library& library, const std::vector<const Clip*>& clips,
                            const KnnFeatureOptions& options) {
  std::map<int64_t, std::vector<const Clip*>> per_take;
  for (const Clip* clip : clips) per_take[clip->take_id].push_back(clip);
  FeatureSet set;
  for (const auto& [take_id, take_clips] : per_take) {
    auto ok = AppendFeatures(library, take_id, take_clips, options, set.features);
    if (!ok) return ok.error();
    if (*ok) set.clips.insert(set.clips.end(), take_clips.begin(), take_clips.end());
  }
  return set;
}

}  // namespace

int RunPropagate(Library& library, const std::string& who, uint32_t k,
                 const std::string& reference) {
  auto clips = ClipStore(library, who).Find({});
  if (!clips) return ReportError(clips.error());
  std::vector<const Clip*> confirmed, proposed;
  for (const Clip& clip : *clips)
    (clip.status == kConfirmed ? confirmed : proposed).push_back(&clip);
  if (confirmed.empty()) {
    return ReportError(MakeError(ErrorCode::kInvalidInput,
                                 "no confirmed clips to learn from: confirm some first"));
  }
  KnnFeatureOptions options;
  options.reference =
      reference == "capture-z" ? DirectionReference::kCaptureZ : DirectionReference::kFacing;
  auto known = Features(library, confirmed, options);
  if (!known) return ReportError(known.error());
  std::vector<std::string> symbols;
  for (const Clip* clip : known->clips) symbols.push_back(clip->symbol);
  LabelPropagator propagator;
  if (Status built = propagator.Build(known->features, symbols, options); !built)
    return ReportError(built.error());
  auto unknown = Features(library, proposed, options);
  if (!unknown) return ReportError(unknown.error());
  auto predictions = propagator.PredictAll(unknown->features, k);
  if (!predictions) return ReportError(predictions.error());
  std::vector<ClipStore::Proposal> proposals;
  for (size_t i = 0; i < predictions->size(); ++i) {
    proposals.push_back(
        {unknown->clips[i]->id, (*predictions)[i].symbol, (*predictions)[i].confidence});
  }
  auto changed = ClipStore(library, who)
                     .ApplyProposals(proposals, "label --propagate --k " + std::to_string(k));
  if (!changed) return ReportError(changed.error());
  std::printf(
      "propagated from %zu confirmed clip(s) to %zu proposed clip(s) with k=%u: %zu relabelled "
      "(mogra confirm --above C accepts the confident ones)\n",
      known->clips.size(), unknown->clips.size(), k, *changed);
  return kExitOk;
}

}  // namespace mogra::cli
