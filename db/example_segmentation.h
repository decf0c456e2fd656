// Segmentation by example over the catalog (`mogra segment --method examples`, the annotator's
// label-by-example): which clips are the examples, every target take searched with one
// ExampleMatcher (annotate/example_search.h), and the proposals as proposed clips with origin
// "segment:examples", ready for ClipStore::ReplaceProposed in one command.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "annotate/example_search.h"
#include "core/clip_range.h"
#include "core/result.h"
#include "db/clips.h"
#include "db/library.h"
#include "db/segmentation.h"

namespace mogra {

// One example: frames of a take with a symbol, from a clip (clip_id) or given directly.
struct ExampleSpec {
  int64_t take_id = 0;
  ClipRange range;
  std::string symbol;
  std::optional<int64_t> clip_id;
};

// The confirmed clips of each symbol, at most `per_symbol` of each (the lowest ids: the first a
// person confirmed). Fails (kNotFound) naming a symbol that has no confirmed clip, and the
// symbols that have one.
Result<std::vector<ExampleSpec>> ConfirmedExamples(ClipStore& store,
                                                   std::span<const std::string> symbols,
                                                   size_t per_symbol);

struct ExampleProposalRecord {
  int64_t take_id = 0;
  ExampleProposal proposal;
  size_t example = 0;  // index into the ExampleSpecs searched with
};

struct ExampleSegmentation {
  std::vector<SegmentedTake> takes;  // one per target take searched (clips only, no events)
  std::vector<ExampleProposalRecord> proposals;
  std::vector<std::string> symbols;  // the matcher's, with their reference costs
  std::vector<float> references;
  std::vector<bool> references_measured;
  // Targets that could not be searched (no legs, …): take and message. The others still are.
  std::vector<std::pair<int64_t, std::string>> failed;
};

// (done, total, take name) after each target take.
using ExampleProgress = std::function<void(size_t, size_t, const std::string&)>;

// Loads the examples' takes and builds the matcher, then searches every target take: its
// examples and confirmed clips are excluded. Fails (kInvalidInput) when an example's take
// cannot be analysed or the matcher refuses the examples (messages name the clip or the take
// frames); a target that cannot be analysed is listed in `failed`.
Result<ExampleSegmentation> SegmentByExamples(Library& library, ClipStore& store,
                                              std::span<const ExampleSpec> examples,
                                              std::span<const int64_t> targets,
                                              const ExampleSearchOptions& options = {},
                                              const ExampleProgress& progress = {});

// Writes every take's proposals (ClipStore::ReplaceProposed with `mode`) as one command, one
// transaction: one undo reverts the whole run.
Result<SegmentResult> StoreExampleSegmentation(ClipStore& store, const ExampleSegmentation& found,
                                               const std::string& command, SegmentMode mode);

// "clip:5", or "take:3:40-90" for frames given directly.
std::string ExampleRef(const ExampleSpec& example);

// The JSON of a run (docs/json.md vocabulary), for `segment --method examples --json` and the
// annotator: {method, examples: [{example, clip, take, first, end, symbol}], symbols: [{symbol,
// proposals, reference_cost, reference: "measured"|"default"}], proposals: [{take, first, end,
// frames, symbol, confidence, cost, matched_first, matched_end, example}], result: {added, …},
// failed: [{take, error}]}.
nlohmann::json ExampleSegmentationJson(std::span<const ExampleSpec> examples,
                                       const ExampleSegmentation& found,
                                       const SegmentResult& stored);

}  // namespace mogra
