#include "db/example_segmentation.h"

#include "db/records_json.h"

#include <algorithm>
#include <map>
#include <utility>

namespace mogra {
namespace {}  // namespace

std::string ExampleRef(const ExampleSpec& example) {
  if (example.clip_id) return RecordRef("clip", *example.clip_id);
  return RecordRef("take", example.take_id) + ":" + std::to_string(example.range.first) + "-" +
         std::to_string(example.range.end);
}

Result<SegmentResult> StoreExampleSegmentation(ClipStore& store, const ExampleSegmentation& found,
                                               const std::string& command, SegmentMode mode) {
  auto open = store.BeginCommand(command);
  if (!open) return open.error();
  SegmentResult total;
  for (const SegmentedTake& segmented : found.takes) {
    auto result = store.ReplaceProposed(segmented.take_id, segmented.clips, command, mode);
    if (!result) return result.error();
    total += *result;
  }
  if (Status committed = open->Commit(); !committed) return committed.error();
  return total;
}

nlohmann::json ExampleSegmentationJson(std::span<const ExampleSpec> examples,
                                       const ExampleSegmentation& found,
                                       const SegmentResult& stored) {
  using nlohmann::json;
  json out = {{"method", "examples"}};
  out["examples"] = json::array();
  for (const ExampleSpec& e : examples) {
    out["examples"].push_back(
        {{"example", ExampleRef(e)},
         {"clip", e.clip_id ? json(RecordRef("clip", *e.clip_id)) : json(nullptr)},
         {"take", RecordRef("take", e.take_id)},
         {"first", e.range.first},
         {"end", e.range.end},
         {"symbol", e.symbol}});
  }
  std::map<std::string, size_t> per_symbol;
  for (const ExampleProposalRecord& p : found.proposals) ++per_symbol[p.proposal.symbol];
  out["symbols"] = json::array();
  for (size_t s = 0; s < found.symbols.size(); ++s) {
    out["symbols"].push_back(
        {{"symbol", found.symbols[s]},
         {"proposals", per_symbol[found.symbols[s]]},
         {"reference_cost", found.references[s]},
         {"reference", found.references_measured[s] ? "measured" : "default"}});
  }
  out["proposals"] = json::array();
  for (const ExampleProposalRecord& p : found.proposals) {
    out["proposals"].push_back({{"take", RecordRef("take", p.take_id)},
                                {"first", p.proposal.range.first},
                                {"end", p.proposal.range.end},
                                {"frames", p.proposal.range.frames()},
                                {"symbol", p.proposal.symbol},
                                {"confidence", p.proposal.confidence},
                                {"cost", p.proposal.cost},
                                {"matched_first", p.proposal.matched.first},
                                {"matched_end", p.proposal.matched.end},
                                {"example", ExampleRef(examples[p.example])}});
  }
  out["result"] = {{"added", stored.added},
                   {"updated", stored.updated},
                   {"unchanged", stored.unchanged},
                   {"removed_proposed", stored.removed_proposed},
                   {"kept_proposed", stored.kept_proposed},
                   {"kept_confirmed", stored.kept_confirmed},
                   {"skipped_overlapping", stored.skipped_overlapping}};
  out["failed"] = json::array();
  for (const auto& [take_id, message] : found.failed)
    out["failed"].push_back({{"take", RecordRef("take", take_id)}, {"error", message}});
  return out;
}

Result<std::vector<ExampleSpec>> ConfirmedExamples(ClipStore& store,
                                                   std::span<const std::string> symbols,
                                                   size_t per_symbol) {
  std::vector<ExampleSpec> examples;
  for (const std::string& symbol : symbols) {
    ClipQuery query;
    query.symbol = symbol;
    query.status = std::string(kConfirmed);
    auto clips = store.Find(query);
    if (!clips) return clips.error();
    if (clips->empty()) {
      auto uses = store.Symbols();
      if (!uses) return uses.error();
      std::string known;
      for (const ClipStore::SymbolUse& use : *uses) {
        if (use.confirmed == 0) continue;
        known += (known.empty() ? "" : ", ") + use.symbol;
      }
      return MakeError(ErrorCode::kNotFound,
                       "no confirmed clip of '" + symbol + "' to use as an example (" +
                           (known.empty() ? std::string("no symbol has a confirmed clip yet")
                                          : "symbols with confirmed clips: " + known) +
                           "); confirm one, or give --example take:N:FIRST-END");
    }
    std::sort(clips->begin(), clips->end(),
              [](const Clip& a, const Clip& b) { return a.id < b.id; });
    for (size_t i = 0; i < clips->size() && i < per_symbol; ++i) {
      const Clip& clip = (*clips)[i];
      examples.push_back({clip.take_id, {clip.first, clip.end}, clip.symbol, clip.id});
    }
  }
  return examples;
}

Result<ExampleSegmentation> SegmentByExamples(Library& library, ClipStore& store,
                                              std::span<const ExampleSpec> examples,
                                              std::span<const int64_t> targets,
                                              const ExampleSearchOptions& options,
                                              const ExampleProgress& progress) {
  // The examples' takes, each analysed once.
  std::map<int64_t, ExampleSearchTake> prepared;
  for (const ExampleSpec& example : examples) {
    if (prepared.count(example.take_id)) continue;
    auto take = library.LoadTake(example.take_id);
    if (!take) return take.error();
    auto search = PrepareExampleSearch(*take);
    if (!search) {
      return MakeError(search.error().code, "example " + ExampleRef(example) +
                                                " (take:" + std::to_string(example.take_id) +
                                                "): " + search.error().message);
    }
    prepared.emplace(example.take_id, std::move(*search));
  }
  std::vector<ExampleClip> clips;
  clips.reserve(examples.size());
  for (const ExampleSpec& example : examples) {
    clips.push_back({example.symbol, &prepared.at(example.take_id).track, example.range});
  }
  auto matcher = ExampleMatcher::Build(clips, options);
  if (!matcher) {
    // "example 2 (bow): …" → name the clip the person knows.
    std::string message = matcher.error().message;
    for (size_t i = examples.size(); i-- > 0;) {
      const std::string index = "example " + std::to_string(i + 1);
      if (message.rfind(index, 0) == 0 &&
          (message.size() == index.size() || message[index.size()] == ' ' ||
           message[index.size()] == ':')) {
        message = "example " + ExampleRef(examples[i]) + message.substr(index.size());
        break;
      }
    }
    return MakeError(matcher.error().code, message);
  }

  ExampleSegmentation out;
  out.symbols = matcher->symbols();
  out.references = matcher->references();
  out.references_measured = matcher->references_measured();
  ExampleSearchWorkspace workspace;
  const std::string origin = "segment:examples";
  for (size_t t = 0; t < targets.size(); ++t) {
    const int64_t take_id = targets[t];
    auto record = library.GetTake(take_id);
    if (!record) return record.error();
    std::vector<ClipRange> exclude;
    for (const ExampleSpec& example : examples) {
      if (example.take_id == take_id) exclude.push_back(example.range);
    }
    ClipQuery confirmed;
    confirmed.take_id = take_id;
    confirmed.status = std::string(kConfirmed);
    auto kept = store.Find(confirmed);
    if (!kept) return kept.error();
    for (const Clip& clip : *kept) exclude.push_back({clip.first, clip.end});

    const ExampleSearchTake* search = nullptr;
    ExampleSearchTake loaded;
    if (auto it = prepared.find(take_id); it != prepared.end()) {
      search = &it->second;
    } else {
      auto take = library.LoadTake(take_id);
      if (!take) return take.error();
      auto analysed = PrepareExampleSearch(*take);
      if (!analysed) {
        out.failed.push_back({take_id, analysed.error().message});
        if (progress) progress(t + 1, targets.size(), record->name);
        continue;
      }
      loaded = std::move(*analysed);
      search = &loaded;
    }
    auto proposals = matcher->Search(search->track, search->cues, exclude, workspace);
    if (!proposals) return proposals.error();
    SegmentedTake segmented;
    segmented.take_id = take_id;
    for (const ExampleProposal& proposal : *proposals) {
      segmented.clips.push_back(
          ProposedClip(take_id, proposal.range, proposal.symbol, proposal.confidence, origin));
      out.proposals.push_back({take_id, proposal, proposal.example});
    }
    out.takes.push_back(std::move(segmented));
    if (progress) progress(t + 1, targets.size(), record->name);
  }
  return out;
}

}  // namespace mogra
