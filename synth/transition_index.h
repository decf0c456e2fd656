// The boundary-pose index: which clips of symbol S can follow (or precede) a clip smoothly?
//
// Synthesis asks this millions of times, so the index answers from memory and allocates nothing
// per query (FLANN's tree search, when asked for, allocates its branch heap inside). A query over
// at most exhaustive_threshold candidate rows is answered by the exact search (exhaustive_search.h:
// a box tree over the features' principal axes, then the full cost), which the bench measured
// faster than every FLANN structure at every size, so the default threshold has no limit; above
// a threshold set lower, a FLANN hierarchical k-means tree proposes candidates, re-ranked by the
// exact cost.
//
// Contents: every clip with a non-empty symbol (proposed and confirmed; the status is kept so
// that a query can ask for confirmed clips only). Rows are sorted by (symbol, clip id), so the
// clips of one symbol are one contiguous range of rows, and of the normalised feature matrices.
//
// Symbol filter: one FLANN index per symbol (plus one over all rows for "any symbol"), for
// starts and for ends. The alternative, one global index with post-filtering, has to over-fetch
// (k / share of the symbol) neighbours and re-query when too few survive; on the sample corpus
// per-symbol indexes are both faster and have higher recall at the same FLANN parameters (see
// docs/transitions.md and bench/transition_bench.cpp, which measures both; the global strategy
// stays available as SymbolFilter::kGlobalPostFilter for that measurement).
//
// Costs are TransitionCost (transition_cost.h) of the stored normalised features: FLANN only
// proposes candidates, their cost is recomputed, and results are sorted by (cost, clip id), so
// the FLANN path and the brute-force path give identical costs for the clips they both return.
//
// Thread safety: a built TransitionIndex is immutable; queries are const and may run from many
// threads at once, each with its own TransitionScratch.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/result.h"
#include "db/library.h"
#include "synth/boundary_features.h"
#include "synth/exhaustive_search.h"
#include "synth/transition_cost.h"

namespace mogra {

struct BoundaryClip {
  int64_t clip_id = 0;
  int64_t take_id = 0;
  uint32_t first = 0, end = 0;  // take frames, end exclusive
  uint32_t symbol = 0;          // index into BoundarySet::symbols
  bool confirmed = false;
};

// Raw boundary features of a set of clips: the index's input, and what a saved index stores.
struct BoundarySet {
  BoundaryFeatureOptions feature_options;
  std::vector<std::string> symbols;  // every symbol some clip has
  std::vector<BoundaryClip> clips;
  std::vector<float> starts, ends;  // raw, clips.size() × kBoundaryDimension, row i = clips[i]
  int64_t catalog_revision = 0;     // Library::CatalogRevision read before the clips were
  // Labelled clips left out, with the reason (their take has no legs or no upper body).
  std::vector<std::pair<int64_t, std::string>> skipped;
};

// Reads every clip with a symbol from `library` and computes its boundary features, loading each
// take once. The catalog revision is read first, so a change made meanwhile makes the result
// stale rather than silently newer. `progress(done, total)` counts takes.
//
// Incremental: with `previous` (the boundaries of an older index, same feature options), a take
// whose labelled clips all appear there with the same take and frames is not loaded: their
// features (or the reason they were skipped) are copied. A clip's features depend only on its
// take and frames, never on its symbol, status or the other clips, so the result equals a full
// collection. `reused_takes`, when given, counts the takes not loaded.
Result<BoundarySet> CollectBoundaries(Library& library, const BoundaryFeatureOptions& options = {},
                                      const std::function<void(size_t, size_t)>& progress = {},
                                      const BoundarySet* previous = nullptr,
                                      size_t* reused_takes = nullptr);

// Which FLANN structure answers the sub-ranges above the exhaustive threshold.
enum class FlannAlgorithm : uint8_t {
  kKMeansTree,  // hierarchical k-means tree (the default: chosen by measurement, see below)
  kKdForest,    // randomized kd-tree forest
  kAutotuned,   // FLANN's autotuned index (measured in the bench; not a default)
};
const char* FlannAlgorithmName(FlannAlgorithm algorithm);

// The measured crossover below which the exact search beats the FLANN structure, with where the
// figure came from; bench/transition_bench.cpp (section 4) measures it and prints the value to put
// here. docs/benchmarks.md has the run. "No limit" (the largest uint32_t): the exact search
// answers every size measured faster than FLANN, so no FLANN structure is built by default.
inline constexpr uint32_t kMeasuredExhaustiveThreshold = std::numeric_limits<uint32_t>::max();
inline constexpr const char* kMeasuredThresholdSource =
    "measured by mogra_bench_transitions (sections 4 and 5) on 2026-12-22, 2-core x86-64 with "
    "AVX2, thread CPU time: the exact search (box tree, 16 projected axes) is faster than the "
    "FLANN k-means tree at every size measured, one symbol of 512 to 262,144 rows, and at "
    "1,110,000 clips; so FLANN is never chosen by default";

// "no limit" for kMeasuredExhaustiveThreshold's largest value, else the number.
std::string ExhaustiveThresholdText(uint32_t threshold);

struct TransitionIndexOptions {
  TransitionWeights weights;
  FlannAlgorithm algorithm = FlannAlgorithm::kKMeansTree;
  int trees = 4;       // kd forest: trees
  int branching = 16;  // k-means tree: branching factor (16 builds faster than 32, queries as fast)
  int iterations = 11;  // k-means tree: Lloyd iterations per node
  // FLANN's search budget (points checked). 0: the per-size budget ChecksFor(rows), measured by
  // the bench for recall@10 >= 0.95 with a margin.
  int checks = 0;
  uint32_t seed = 1;   // FLANN draws its random centres and splits from rand(): reproducible
  bool exact = false;  // FLANN linear (exact) indexes instead of trees: for tests
  // SearchMode::kAuto scans exhaustively when a query's candidate rows number at most this, and
  // asks FLANN beyond; FLANN sub-indexes are only built for ranges above it.
  uint32_t exhaustive_threshold = kMeasuredExhaustiveThreshold;
  std::string threshold_source = kMeasuredThresholdSource;
  int ChecksFor(size_t rows) const;
};

inline constexpr int32_t kAnySymbol = -1;

enum class SearchMode : uint8_t {
  // The exact search (exhaustive_search.h: box tree, projected bounds, full cost) when the
  // candidate rows number at most TransitionIndexOptions::exhaustive_threshold, FLANN beyond.
  kAuto,
  kIndex,       // FLANN where a sub-index is built (above the threshold), else the exact search
  kBruteForce,  // every row's full cost (the exact search without its leaf bounds): the baseline
};
enum class SymbolFilter : uint8_t {
  kPerSymbolIndex,    // the symbol's own FLANN index (the default)
  kGlobalPostFilter,  // the all-rows index, over-fetched and filtered (measured in the bench)
};

struct QueryOptions {
  SearchMode mode = SearchMode::kAuto;
  SymbolFilter filter = SymbolFilter::kPerSymbolIndex;
  bool confirmed_only = false;  // candidates with status "confirmed" only
  bool exclude_self = false;    // a clip may follow itself (a loop) unless this is set
  int checks = 0;               // FLANN's budget for this query; 0: the index's (ChecksFor)
};

// How queries over one candidate range are answered, and why (mogra index --explain).
struct SearchChoice {
  int32_t symbol = kAnySymbol;  // or kAnySymbol: every row
  uint32_t rows = 0;
  bool flann = false;  // false: the exhaustive scan
  int checks = 0;      // FLANN's budget when flann
  std::string reason;
};

// Per-thread query buffers, grown on demand and never shrunk.
struct TransitionScratch {
  std::vector<size_t> indices;
  std::vector<float> distances;
};

class TransitionIndex {
 public:
  TransitionIndex();
  ~TransitionIndex();
  TransitionIndex(TransitionIndex&&) noexcept;
  TransitionIndex& operator=(TransitionIndex&&) noexcept;

  // Normalises the features (σ over all of them), sorts the rows and builds the FLANN indexes.
  // Fails (kInvalidInput) on no clips, ragged or non-finite features, a clip whose symbol index is
  // out of range; kInternal if FLANN fails.
  static Result<TransitionIndex> Build(BoundarySet set, const TransitionIndexOptions& options = {});

  // The k best clips of `symbol` (an index into symbols(), or kAnySymbol) to follow row `row`
  // (Next: cost(row → candidate)) or to precede it (Prev: cost(candidate → row)), best first,
  // written to out[0 .. n) with n = min(k, out.size(), candidates); returns n. Fails
  // (kInvalidInput) for a row or symbol out of range.
  Result<size_t> NextOfRow(uint32_t row, int32_t symbol, std::span<Transition> out,
                           TransitionScratch& scratch, const QueryOptions& query = {}) const;
  Result<size_t> PrevOfRow(uint32_t row, int32_t symbol, std::span<Transition> out,
                           TransitionScratch& scratch, const QueryOptions& query = {}) const;
  // The same by clip id and symbol name (empty: any symbol). Fails (kNotFound) for a clip that
  // is not in the index or a symbol no indexed clip has.
  Result<size_t> Next(int64_t clip_id, std::string_view symbol, std::span<Transition> out,
                      TransitionScratch& scratch, const QueryOptions& query = {}) const;
  Result<size_t> Prev(int64_t clip_id, std::string_view symbol, std::span<Transition> out,
                      TransitionScratch& scratch, const QueryOptions& query = {}) const;

  // cost(from → to) of two rows: TransitionCost(end(from), start(to)).
  float Cost(uint32_t from_row, uint32_t to_row) const;

  size_t size() const;  // rows (clips)
  std::optional<uint32_t> RowOf(int64_t clip_id) const;
  std::optional<uint32_t> SymbolId(std::string_view symbol) const;
  // Rows [first, end) of one symbol.
  std::pair<uint32_t, uint32_t> SymbolRows(uint32_t symbol) const;
  const std::vector<std::string>& symbols() const;
  const BoundaryClip& clip(uint32_t row) const;
  // Normalised features of a row (kBoundaryDimension floats).
  std::span<const float> start(uint32_t row) const;
  std::span<const float> end(uint32_t row) const;
  // The raw features, clips, revision and skipped clips it was built from (rows in index order).
  const BoundarySet& boundaries() const;
  const TransitionNormaliser& normaliser() const;
  const TransitionIndexOptions& options() const;
  // The search of every symbol's range and of all rows, with the reason.
  std::vector<SearchChoice> SearchPlan() const;
  // Bytes held: features (row-major and tiled), clip table, FLANN structures.
  size_t MemoryBytes() const;

  // FLANN's saved form of every sub-index, for index_store.cpp; Restore is its inverse over the
  // same (already sorted) set and scales, and does not recompute any feature.
  Result<std::string> SerialiseFlann() const;
  static Result<TransitionIndex> Restore(BoundarySet set, const TransitionNormaliser& normaliser,
                                         const TransitionIndexOptions& options,
                                         std::string_view flann_blob);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mogra
