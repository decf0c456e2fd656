#include "synth/transition_index.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <numeric>

#include <flann/flann.hpp>

namespace mogra {
namespace {

using Flann = flann::NNIndex<flann::L2<float>>;
constexpr uint32_t kDim = kBoundaryDimension;
// How many rows the exhaustive scan covers in the time of one FLANN k-means check (traversal
// included): 128 checks take ~28 us at 111,000 rows, the scan ~2.6 ns a row (bench sections 3-4).
constexpr size_t kScanRowsPerCheck = 64;

Error Invalid(std::string message) {
  return MakeError(ErrorCode::kInvalidInput, std::move(message));
}

Result<std::unique_ptr<Flann>> MakeFlann(const float* data, size_t rows,
                                         const TransitionIndexOptions& options, bool build) {
  try {
    const flann::Matrix<float> points(const_cast<float*>(data), rows, kDim);
    std::unique_ptr<Flann> index;
    if (options.exact) {
      index = std::make_unique<flann::LinearIndex<flann::L2<float>>>(points);
    } else if (options.algorithm == FlannAlgorithm::kKdForest) {
      index = std::make_unique<flann::KDTreeIndex<flann::L2<float>>>(
          points, flann::KDTreeIndexParams(std::max(1, options.trees)));
    } else if (options.algorithm == FlannAlgorithm::kAutotuned) {
      // FLANN tries kd forests and k-means trees on a tenth of the rows for precision 0.95,
      // build time weighed lightly, memory not at all; queries use the checks it found.
      index = std::make_unique<flann::AutotunedIndex<flann::L2<float>>>(
          points, flann::AutotunedIndexParams(0.95f, 0.01f, 0.0f, 0.1f));
    } else {
      index = std::make_unique<flann::KMeansIndex<flann::L2<float>>>(
          points, flann::KMeansIndexParams(std::max(2, options.branching),
                                           std::max(1, options.iterations)));
    }
    if (build) {
      flann::seed_random(options.seed);  // FLANN draws centres and splits from the C rand() state
      index->buildIndex();
    }
    return index;
  } catch (const std::exception& e) {
    return MakeError(ErrorCode::kInternal, std::string("FLANN index build failed: ") + e.what());
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// TransitionIndex

struct TransitionIndex::Impl {
  BoundarySet set;
  TransitionNormaliser normaliser;
  TransitionIndexOptions options;
  std::vector<float> starts, ends;     // normalised, rows × kDim, row-major (FLANN, Cost)
  ScanRows scan_starts, scan_ends;     // the same, tiled for the exhaustive scan
  std::vector<int64_t> clip_ids;       // per row
  std::vector<uint8_t> confirmed;      // per row, 1 = status confirmed
  std::vector<uint32_t> symbol_begin;  // symbols.size() + 1 row offsets
  std::vector<std::pair<int64_t, uint32_t>> by_id;  // (clip id, row), sorted
  // Sub-index s < symbols.size() covers that symbol's rows; s == symbols.size() covers all.
  // Null where the range has at most exhaustive_threshold rows (the scan answers it).
  std::vector<std::unique_ptr<Flann>> start_index, end_index;

  std::pair<uint32_t, uint32_t> Range(int32_t symbol) const {
    if (symbol < 0) return {0, static_cast<uint32_t>(set.clips.size())};
    return {symbol_begin[size_t(symbol)], symbol_begin[size_t(symbol) + 1]};
  }
  bool WantsFlann(uint32_t rows) const { return rows > options.exhaustive_threshold; }
  Status Prepare();
  Status MakeFlannIndexes(bool build);
  Result<size_t> Query(const float* q, uint32_t self, int32_t symbol, bool forward,
                       std::span<Transition> out, TransitionScratch& scratch,
                       const QueryOptions& query) const;
};

// Validates the set, sorts symbols and rows, normalises, and fills the lookup tables.
Status TransitionIndex::Impl::Prepare() {
  const size_t n = set.clips.size();
  if (n == 0) return Invalid("no labelled clips to index");
  if (set.starts.size() != n * kDim || set.ends.size() != n * kDim) {
    return Invalid("boundary features do not match the clip count");
  }
  for (const BoundaryClip& clip : set.clips) {
    if (clip.symbol >= set.symbols.size()) return Invalid("a clip's symbol is out of range");
  }
  for (const std::vector<float>* m : {&set.starts, &set.ends}) {
    for (float x : *m) {
      if (!std::isfinite(x)) return Invalid("a boundary feature is not finite");
    }
  }
  // Symbols sorted and unique; rows sorted by (symbol, clip id).
  std::vector<uint32_t> symbol_order(set.symbols.size());
  std::iota(symbol_order.begin(), symbol_order.end(), 0u);
  std::sort(symbol_order.begin(), symbol_order.end(),
            [&](uint32_t a, uint32_t b) { return set.symbols[a] < set.symbols[b]; });
  std::vector<std::string> symbols;
  std::vector<uint32_t> remap(set.symbols.size());
  for (uint32_t old : symbol_order) {
    if (symbols.empty() || symbols.back() != set.symbols[old]) symbols.push_back(set.symbols[old]);
    remap[old] = static_cast<uint32_t>(symbols.size() - 1);
  }
  for (BoundaryClip& clip : set.clips) clip.symbol = remap[clip.symbol];
  std::vector<uint32_t> used(symbols.size(), 0);
  for (const BoundaryClip& clip : set.clips) used[clip.symbol] = 1;
  std::vector<uint32_t> compact(symbols.size());
  set.symbols.clear();
  for (size_t s = 0; s < symbols.size(); ++s) {
    compact[s] = static_cast<uint32_t>(set.symbols.size());
    if (used[s]) set.symbols.push_back(symbols[s]);
  }
  for (BoundaryClip& clip : set.clips) clip.symbol = compact[clip.symbol];
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    const BoundaryClip &x = set.clips[a], &y = set.clips[b];
    return x.symbol != y.symbol ? x.symbol < y.symbol : x.clip_id < y.clip_id;
  });
  BoundarySet sorted;
  sorted.feature_options = set.feature_options;
  sorted.symbols = std::move(set.symbols);
  sorted.catalog_revision = set.catalog_revision;
  sorted.skipped = std::move(set.skipped);
  sorted.clips.reserve(n);
  sorted.starts.reserve(n * kDim);
  sorted.ends.reserve(n * kDim);
  for (uint32_t r : order) {
    sorted.clips.push_back(set.clips[r]);
    const auto row = static_cast<std::ptrdiff_t>(r) * kDim;
    sorted.starts.insert(sorted.starts.end(), set.starts.begin() + row,
                         set.starts.begin() + row + kDim);
    sorted.ends.insert(sorted.ends.end(), set.ends.begin() + row, set.ends.begin() + row + kDim);
  }
  set = std::move(sorted);
  by_id.clear();
  for (uint32_t r = 0; r < n; ++r) by_id.emplace_back(set.clips[r].clip_id, r);
  std::sort(by_id.begin(), by_id.end());
  for (size_t i = 1; i < n; ++i) {
    if (by_id[i].first == by_id[i - 1].first) {
      return Invalid("clip:" + std::to_string(by_id[i].first) + " appears twice");
    }
  }
  symbol_begin.assign(set.symbols.size() + 1, 0);
  for (const BoundaryClip& clip : set.clips) ++symbol_begin[clip.symbol + 1];
  for (size_t s = 1; s < symbol_begin.size(); ++s) symbol_begin[s] += symbol_begin[s - 1];
  starts = set.starts;
  ends = set.ends;
  normaliser.ApplyRows(starts);
  normaliser.ApplyRows(ends);
  // One segment per symbol: a query asks one symbol's rows, or all of them.
  const std::span<const uint32_t> symbol_starts(
      symbol_begin.data() + 1, symbol_begin.size() > 2 ? symbol_begin.size() - 2 : 0);
  scan_starts = ScanRows(starts, symbol_starts);
  scan_ends = ScanRows(ends, symbol_starts);
  clip_ids.resize(n);
  confirmed.resize(n);
  for (uint32_t r = 0; r < n; ++r) {
    clip_ids[r] = set.clips[r].clip_id;
    confirmed[r] = set.clips[r].confirmed ? 1 : 0;
  }
  return Status::Ok();
}

Status TransitionIndex::Impl::MakeFlannIndexes(bool build) {
  start_index.clear();
  end_index.clear();
  for (int32_t s = 0; s <= int32_t(set.symbols.size()); ++s) {
    const auto [first, last] = Range(s == int32_t(set.symbols.size()) ? kAnySymbol : s);
    for (auto* side : {&start_index, &end_index}) {
      if (!WantsFlann(last - first)) {
        side->push_back(nullptr);
        continue;
      }
      const std::vector<float>& data = side == &start_index ? starts : ends;
      auto index = MakeFlann(data.data() + size_t{first} * kDim, last - first, options, build);
      if (!index) return index.error();
      side->push_back(std::move(*index));
    }
  }
  return Status::Ok();
}

// Next (forward): q is the query row's end, candidates are starts. Prev: q is a start,
// candidates are ends.
Result<size_t> TransitionIndex::Impl::Query(const float* q, uint32_t self, int32_t symbol,
                                            bool forward, std::span<Transition> out,
                                            TransitionScratch& scratch,
                                            const QueryOptions& query) const {
  const std::vector<float>& targets = forward ? starts : ends;
  const auto [first, last] = Range(symbol);
  if (out.empty() || first == last) return size_t{0};
  const bool global = query.filter == SymbolFilter::kGlobalPostFilter || symbol < 0;
  const size_t sub = global ? set.symbols.size() : size_t(symbol);
  const Flann* flann = (forward ? start_index : end_index)[sub].get();
  // Bindings copied into the captures: clang 14 cannot capture structured bindings.
  const auto scan_symbol = [&, first = first, last = last] {
    ScanFilter filter;
    filter.first = first;
    filter.last = last;
    if (query.exclude_self) filter.excluded_row = self;
    if (query.confirmed_only) filter.allowed = confirmed.data();
    return ScanNearest(
        forward ? scan_starts : scan_ends, q, clip_ids.data(), filter, out,
        query.mode == SearchMode::kBruteForce ? LeafPruning::kEveryLeaf : LeafPruning::kUseLeaves);
  };
  const bool scan = query.mode == SearchMode::kBruteForce || flann == nullptr ||
                    (query.mode == SearchMode::kAuto && !WantsFlann(last - first));
  if (scan) return scan_symbol();
  const auto accept = [&, first = first, last = last](uint32_t row) {
    if (row < first || row >= last) return false;
    if (query.exclude_self && row == self) return false;
    return !query.confirmed_only || confirmed[row] != 0;
  };
  const uint32_t base = global ? 0 : first;
  const size_t count = global ? set.clips.size() : last - first;
  size_t want = out.size() + (query.exclude_self ? 1 : 0);
  if (global && symbol >= 0) {  // over-fetch by the symbol's share of the rows, with a margin
    want = (want * count + (last - first) - 1) / (last - first) * 3 / 2 + 1;
  }
  want = std::min(want, count);
  // kAuto never lets post-filtering cost more than scanning the symbol: when the over-fetch is
  // so large that checking that many points costs more than the scan (one FLANN check costs about
  // kScanRowsPerCheck scanned rows, bench section 3 and 4), or when a round leaves fewer than k
  // accepted, the symbol's rows are scanned instead (exactly).
  const bool bounded = query.mode == SearchMode::kAuto && global && symbol >= 0;
  if (bounded && want * kScanRowsPerCheck > last - first) return scan_symbol();
  const int checks = query.checks > 0     ? query.checks
                     : options.checks > 0 ? options.checks
                                          : options.ChecksFor(count);
  for (;;) {
    if (scratch.indices.size() < want) {
      scratch.indices.resize(want);
      scratch.distances.resize(want);
    }
    try {
      const flann::Matrix<float> queries(const_cast<float*>(q), 1, kDim);
      flann::Matrix<size_t> indices(scratch.indices.data(), 1, want);
      flann::Matrix<float> distances(scratch.distances.data(), 1, want);
      flann::SearchParams params(options.exact ? flann::FLANN_CHECKS_UNLIMITED
                                 : options.algorithm == FlannAlgorithm::kAutotuned
                                     ? flann::FLANN_CHECKS_AUTOTUNED
                                     : std::max(checks, int(want)));
      flann->knnSearch(queries, indices, distances, want, params);
    } catch (const std::exception& e) {
      return MakeError(ErrorCode::kInternal, std::string("FLANN search failed: ") + e.what());
    }
    // Re-rank by the exact cost: reported costs are TransitionCost, never FLANN's distances.
    size_t n = 0, accepted = 0;
    for (size_t i = 0; i < want; ++i) {
      if (scratch.indices[i] >= count) continue;  // fewer neighbours than asked for
      const auto row = static_cast<uint32_t>(base + scratch.indices[i]);
      if (!accept(row)) continue;
      ++accepted;
      const float* target = targets.data() + size_t{row} * kDim;
      const float cost = forward ? TransitionCost(q, target) : TransitionCost(target, q);
      OfferTransition(out, n, {row, clip_ids[row], cost});
    }
    if (accepted >= out.size() || want == count) return n;
    if (bounded) return scan_symbol();
    want = std::min(count, want * 2);
  }
}

TransitionIndex::TransitionIndex() : impl_(std::make_unique<Impl>()) {}
TransitionIndex::~TransitionIndex() = default;
TransitionIndex::TransitionIndex(TransitionIndex&&) noexcept = default;
TransitionIndex& TransitionIndex::operator=(TransitionIndex&&) noexcept = default;

Result<TransitionIndex> TransitionIndex::Build(BoundarySet set,
                                               const TransitionIndexOptions& options) {
  if (set.clips.empty()) return Invalid("no labelled clips to index (label some clips first)");
  if (set.starts.size() != set.clips.size() * kDim || set.ends.size() != set.starts.size()) {
    return Invalid("boundary features do not match the clip count");
  }
  std::vector<float> pooled(set.starts);
  pooled.insert(pooled.end(), set.ends.begin(), set.ends.end());
  auto normaliser = TransitionNormaliser::Fit(pooled, options.weights);
  if (!normaliser) return normaliser.error();
  TransitionIndex out;
  out.impl_->set = std::move(set);
  out.impl_->normaliser = *normaliser;
  out.impl_->options = options;
  MOGRA_TRY(out.impl_->Prepare());
  MOGRA_TRY(out.impl_->MakeFlannIndexes(true));
  return out;
}

Result<std::string> TransitionIndex::SerialiseFlann() const {
  std::string blob;
  const auto put64 = [&blob](uint64_t v) { blob.append(reinterpret_cast<const char*>(&v), 8); };
  put64(impl_->start_index.size() * 2);
  for (size_t s = 0; s < impl_->start_index.size(); ++s) {
    for (const Flann* index : {impl_->start_index[s].get(), impl_->end_index[s].get()}) {
      if (index == nullptr) {  // answered by the exhaustive scan
        put64(0);
        continue;
      }
      char* buffer = nullptr;
      size_t length = 0;
      FILE* stream = open_memstream(&buffer, &length);
      if (!stream) return MakeError(ErrorCode::kIo, "cannot open a memory stream for FLANN");
      try {
        const_cast<Flann*>(index)->saveIndex(stream);
      } catch (const std::exception& e) {
        std::fclose(stream);
        std::free(buffer);
        return MakeError(ErrorCode::kInternal, std::string("FLANN save failed: ") + e.what());
      }
      std::fclose(stream);
      put64(length);
      blob.append(buffer, length);
      std::free(buffer);
    }
  }
  return blob;
}

Result<TransitionIndex> TransitionIndex::Restore(BoundarySet set,
                                                 const TransitionNormaliser& normaliser,
                                                 const TransitionIndexOptions& options,
                                                 std::string_view flann_blob) {
  TransitionIndex out;
  out.impl_->set = std::move(set);
  out.impl_->normaliser = normaliser;
  out.impl_->options = options;
  MOGRA_TRY(out.impl_->Prepare());
  MOGRA_TRY(out.impl_->MakeFlannIndexes(false));
  Impl& impl = *out.impl_;
  const auto corrupt = [](const std::string& what) {
    return MakeError(ErrorCode::kCorrupt, "saved FLANN index: " + what);
  };
  size_t at = 0;
  const auto get64 = [&](uint64_t& v) {
    if (flann_blob.size() - at < 8) return false;
    std::memcpy(&v, flann_blob.data() + at, 8);
    at += 8;
    return true;
  };
  uint64_t parts = 0;
  if (!get64(parts) || parts != impl.start_index.size() * 2) return corrupt("wrong part count");
  for (size_t s = 0; s < impl.start_index.size(); ++s) {
    for (Flann* index : {impl.start_index[s].get(), impl.end_index[s].get()}) {
      uint64_t length = 0;
      if (!get64(length) || length > flann_blob.size() - at) return corrupt("truncated");
      if ((index == nullptr) != (length == 0)) return corrupt("sub-index layout mismatch");
      if (index == nullptr) continue;
      FILE* stream = fmemopen(const_cast<char*>(flann_blob.data() + at), length, "rb");
      if (!stream) return MakeError(ErrorCode::kIo, "cannot open a memory stream for FLANN");
      const size_t rows = index->size();
      try {
        index->loadIndex(stream);
      } catch (const std::exception& e) {
        std::fclose(stream);
        return corrupt(e.what());
      }
      std::fclose(stream);
      if (index->size() != rows || index->veclen() != kDim) return corrupt("size mismatch");
      at += length;
    }
  }
  if (at != flann_blob.size()) return corrupt("trailing bytes");
  return out;
}

Result<size_t> TransitionIndex::NextOfRow(uint32_t row, int32_t symbol, std::span<Transition> out,
                                          TransitionScratch& scratch,
                                          const QueryOptions& query) const {
  if (row >= size()) return Invalid("row " + std::to_string(row) + " is out of range");
  if (symbol >= int32_t(impl_->set.symbols.size()) || symbol < kAnySymbol) {
    return Invalid("symbol " + std::to_string(symbol) + " is out of range");
  }
  return impl_->Query(impl_->ends.data() + size_t{row} * kDim, row, symbol, true, out, scratch,
                      query);
}

Result<size_t> TransitionIndex::PrevOfRow(uint32_t row, int32_t symbol, std::span<Transition> out,
                                          TransitionScratch& scratch,
                                          const QueryOptions& query) const {
  if (row >= size()) return Invalid("row " + std::to_string(row) + " is out of range");
  if (symbol >= int32_t(impl_->set.symbols.size()) || symbol < kAnySymbol) {
    return Invalid("symbol " + std::to_string(symbol) + " is out of range");
  }
  return impl_->Query(impl_->starts.data() + size_t{row} * kDim, row, symbol, false, out, scratch,
                      query);
}

namespace {
template <class Fn>
Result<size_t> ByName(const TransitionIndex& index, int64_t clip_id, std::string_view symbol,
                      Fn&& fn) {
  const auto row = index.RowOf(clip_id);
  if (!row) {
    return MakeError(ErrorCode::kNotFound,
                     "clip:" + std::to_string(clip_id) +
                         " is not in the transition index (no such clip, no symbol, or its take "
                         "has no legs)");
  }
  int32_t id = kAnySymbol;
  if (!symbol.empty()) {
    const auto found = index.SymbolId(symbol);
    if (!found) {
      return MakeError(ErrorCode::kNotFound,
                       "no indexed clip has the symbol '" + std::string(symbol) + "'");
    }
    id = int32_t(*found);
  }
  return fn(*row, id);
}
}  // namespace

Result<size_t> TransitionIndex::Next(int64_t clip_id, std::string_view symbol,
                                     std::span<Transition> out, TransitionScratch& scratch,
                                     const QueryOptions& query) const {
  return ByName(*this, clip_id, symbol,
                [&](uint32_t row, int32_t id) { return NextOfRow(row, id, out, scratch, query); });
}

Result<size_t> TransitionIndex::Prev(int64_t clip_id, std::string_view symbol,
                                     std::span<Transition> out, TransitionScratch& scratch,
                                     const QueryOptions& query) const {
  return ByName(*this, clip_id, symbol,
                [&](uint32_t row, int32_t id) { return PrevOfRow(row, id, out, scratch, query); });
}

float TransitionIndex::Cost(uint32_t from_row, uint32_t to_row) const {
  return TransitionCost(impl_->ends.data() + size_t{from_row} * kDim,
                        impl_->starts.data() + size_t{to_row} * kDim);
}

size_t TransitionIndex::size() const {
  return impl_->set.clips.size();
}

std::optional<uint32_t> TransitionIndex::RowOf(int64_t clip_id) const {
  const auto& ids = impl_->by_id;
  auto it = std::lower_bound(ids.begin(), ids.end(), std::pair<int64_t, uint32_t>(clip_id, 0));
  if (it == ids.end() || it->first != clip_id) return std::nullopt;
  return it->second;
}

std::optional<uint32_t> TransitionIndex::SymbolId(std::string_view symbol) const {
  const auto& s = impl_->set.symbols;
  auto it = std::lower_bound(s.begin(), s.end(), symbol);
  if (it == s.end() || *it != symbol) return std::nullopt;
  return static_cast<uint32_t>(it - s.begin());
}

std::pair<uint32_t, uint32_t> TransitionIndex::SymbolRows(uint32_t symbol) const {
  return impl_->Range(int32_t(symbol));
}
const std::vector<std::string>& TransitionIndex::symbols() const {
  return impl_->set.symbols;
}
const BoundaryClip& TransitionIndex::clip(uint32_t row) const {
  return impl_->set.clips[row];
}
std::span<const float> TransitionIndex::start(uint32_t row) const {
  return {impl_->starts.data() + size_t{row} * kDim, kDim};
}
std::span<const float> TransitionIndex::end(uint32_t row) const {
  return {impl_->ends.data() + size_t{row} * kDim, kDim};
}
const BoundarySet& TransitionIndex::boundaries() const {
  return impl_->set;
}
const TransitionNormaliser& TransitionIndex::normaliser() const {
  return impl_->normaliser;
}
const TransitionIndexOptions& TransitionIndex::options() const {
  return impl_->options;
}

const char* FlannAlgorithmName(FlannAlgorithm algorithm) {
  switch (algorithm) {
    case FlannAlgorithm::kKMeansTree:
      return "kmeans";
    case FlannAlgorithm::kKdForest:
      return "kdtree";
    case FlannAlgorithm::kAutotuned:
      return "autotuned";
  }
  return "?";
}

// The per-size budget: the k-means tree (branching 16) reaches recall@10 >= 0.95 on the bench's
// jittered corpus with 32 checks at 11,100 rows and 128 at 111,000 (bench/transition_bench.cpp
// section 3); 0.6·sqrt(rows), at least 64, keeps a margin over those. Past 65,536 rows that was
// not enough (recall 0.933 at 1,110,000 clips with 471 checks on the 618,000 "walk" rows), so the
// budget grows by a further (rows / 65,536)^0.25 there (recall 0.948; ^0.35 gave 0.944, so the
// shortfall is the tree's pruning, not the budget).
int TransitionIndexOptions::ChecksFor(size_t rows) const {
  const double n = static_cast<double>(rows);
  const double budget = 0.6 * std::sqrt(n) * std::max(1.0, std::pow(n / 65536.0, 0.25));
  return static_cast<int>(std::clamp(budget, 64.0, 4096.0));
}

std::string ExhaustiveThresholdText(uint32_t threshold) {
  return threshold == std::numeric_limits<uint32_t>::max() ? std::string("no limit")
                                                           : std::to_string(threshold);
}

std::vector<SearchChoice> TransitionIndex::SearchPlan() const {
  const Impl& impl = *impl_;
  const TransitionIndexOptions& o = impl.options;
  std::vector<SearchChoice> plan;
  for (int32_t s = 0; s <= int32_t(impl.set.symbols.size()); ++s) {
    const bool all = s == int32_t(impl.set.symbols.size());
    const auto [first, last] = impl.Range(all ? kAnySymbol : s);
    SearchChoice c;
    c.symbol = all ? kAnySymbol : s;
    c.rows = last - first;
    c.flann = impl.start_index[size_t(s)] != nullptr;
    const bool no_limit = o.exhaustive_threshold == std::numeric_limits<uint32_t>::max();
    const std::string size = std::to_string(c.rows) + " rows" +
                             (no_limit ? std::string(", no FLANN threshold")
                                       : std::string(c.flann ? " > " : " <= ") + "threshold " +
                                             ExhaustiveThresholdText(o.exhaustive_threshold));
    if (c.flann) {
      c.checks = o.checks > 0 ? o.checks : o.ChecksFor(c.rows);
      const std::string structure = o.exact ? std::string("linear (exact)")
                                    : o.algorithm == FlannAlgorithm::kKMeansTree
                                        ? "k-means tree, branching " + std::to_string(o.branching) +
                                              ", " + std::to_string(o.iterations) + " iterations"
                                    : o.algorithm == FlannAlgorithm::kAutotuned
                                        ? std::string("autotuned (precision 0.95)")
                                        : "kd forest, " + std::to_string(o.trees) + " trees";
      c.reason = size;
      c.reason += ": FLANN ";
      c.reason += structure;
      c.reason += ", " + std::to_string(c.checks) + " checks (";
      c.reason += o.checks > 0 ? "fixed" : "per-size budget";
      c.reason += "), candidates re-ranked by the exact cost";
    } else {
      c.reason = size + ": exact search (box tree over the projected features, then the full cost)";
    }
    plan.push_back(std::move(c));
  }
  return plan;
}

size_t TransitionIndex::MemoryBytes() const {
  const Impl& impl = *impl_;
  size_t bytes =
      (impl.set.starts.size() + impl.set.ends.size() + impl.starts.size() + impl.ends.size()) *
          sizeof(float) +
      impl.scan_starts.bytes() + impl.scan_ends.bytes() +
      impl.set.clips.size() * (sizeof(BoundaryClip) + sizeof(int64_t) + 1) +
      impl.by_id.size() * sizeof(impl.by_id[0]);
  for (const auto* side : {&impl.start_index, &impl.end_index}) {
    for (const auto& index : *side) {
      if (index) bytes += index->usedMemory();
    }
  }
  return bytes;
}

}  // namespace mogra
