// The exhaustive scan (synth/exhaustive_search.h) against a naive reference: every row's
// TransitionCost, sorted by (cost, clip id). Fixed seeds; ranges not aligned to tiles; ties;
// k larger than the range; empty ranges and spans; the filter; box trees of several levels over
// segments, on clustered rows where most leaves are pruned.
#include "synth/exhaustive_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "synth/transition_cost.h"

namespace mogra {
namespace {

constexpr uint32_t kDim = kBoundaryDimension;

std::vector<float> RandomRows(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<float> rows(n * kDim);
  for (float& x : rows) x = g(rng);
  return rows;
}

// The reference: every allowed row, full sort by (cost, clip id), first k.
std::vector<Transition> Naive(const std::vector<float>& rows, const float* query,
                              const std::vector<int64_t>& ids, const ScanFilter& filter, size_t k) {
  std::vector<Transition> all;
  for (uint32_t r = filter.first; r < filter.last && r < ids.size(); ++r) {
    if (r == filter.excluded_row) continue;
    if (filter.allowed != nullptr && filter.allowed[r] == 0) continue;
    all.push_back({r, ids[r], TransitionCost(query, rows.data() + size_t{r} * kDim)});
  }
  std::sort(all.begin(), all.end(), [](const Transition& a, const Transition& b) {
    return a.cost != b.cost ? a.cost < b.cost : a.clip_id < b.clip_id;
  });
  if (all.size() > k) all.resize(k);
  return all;
}

std::vector<Transition> Scan(const ScanRows& scan, const float* query,
                             const std::vector<int64_t>& ids, const ScanFilter& filter, size_t k) {
  std::vector<Transition> out(k);
  out.resize(ScanNearest(scan, query, ids.data(), filter, out));
  return out;
}

void ExpectSame(const std::vector<Transition>& got, const std::vector<Transition>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].row, want[i].row) << i;
    EXPECT_EQ(got[i].clip_id, want[i].clip_id) << i;
    EXPECT_EQ(got[i].cost, want[i].cost) << i;  // bit-identical to TransitionCost
  }
}

TEST(ExhaustiveSearch, MatchesTheNaiveReference) {
  const size_t n = 203;  // not a multiple of the tile
  const std::vector<float> rows = RandomRows(n, 7);
  const std::vector<float> queries = RandomRows(20, 8);
  std::vector<int64_t> ids(n);
  for (size_t i = 0; i < n; ++i) ids[i] = int64_t(5000 - 3 * i);  // not in row order
  const ScanRows scan(rows);
  EXPECT_EQ(scan.rows(), n);
  std::vector<uint8_t> allowed(n);
  for (size_t i = 0; i < n; ++i) allowed[i] = i % 3 != 0;
  for (size_t q = 0; q < 20; ++q) {
    const float* query = queries.data() + q * kDim;
    for (const auto& [first, last] : {std::pair<uint32_t, uint32_t>{0, 203},
                                      {5, 77},
                                      {8, 16},
                                      {13, 14},
                                      {190, 203},
                                      {100, 500}}) {
      for (size_t k : {size_t{1}, size_t{10}, size_t{64}}) {
        ScanFilter filter;
        filter.first = first;
        filter.last = last;
        ExpectSame(Scan(scan, query, ids, filter, k), Naive(rows, query, ids, filter, k));
        filter.excluded_row = first + 2;
        filter.allowed = allowed.data();
        ExpectSame(Scan(scan, query, ids, filter, k), Naive(rows, query, ids, filter, k));
      }
    }
  }
}

// Rows in tight clusters (as jittered copies and re-cut clips are), so that most leaves and
// tiles are skipped by their bounds: the answers must still be the naive loop's.
std::vector<float> ClusteredRows(size_t n, size_t clusters, float spread, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<float> centres(clusters * kDim);
  for (float& x : centres) x = g(rng);
  std::vector<float> rows(n * kDim);
  std::uniform_int_distribution<size_t> pick(0, clusters - 1);
  for (size_t r = 0; r < n; ++r) {
    const size_t c = pick(rng);
    for (uint32_t d = 0; d < kDim; ++d)
      rows[r * kDim + d] = centres[c * kDim + d] + spread * g(rng);
  }
  return rows;
}

TEST(ExhaustiveSearch, BoxTreeMatchesTheNaiveReferenceAcrossSegments) {
  // Segments of 37, 3,000 (two box levels) and 40,000 rows (three: 625 leaves), like symbols.
  const size_t n = 43037;
  const std::vector<float> rows = ClusteredRows(n, 300, 0.05f, 21);
  const std::vector<uint32_t> starts = {37, 3037};
  std::vector<int64_t> ids(n);
  for (size_t i = 0; i < n; ++i) ids[i] = int64_t((i * 7919) % n);  // a permutation
  const ScanRows scan(rows, starts);
  EXPECT_EQ(scan.rows(), n);
  EXPECT_GE(scan.segment_levels(2).size(), 3u);
  std::vector<uint8_t> allowed(n);
  for (size_t i = 0; i < n; ++i) allowed[i] = i % 4 != 1;
  // Queries: rows themselves (their cluster is dense), near rows, and far from everything.
  std::vector<float> queries = ClusteredRows(12, 300, 0.05f, 21);
  const std::vector<float> far = RandomRows(4, 22);
  queries.insert(queries.end(), far.begin(), far.end());
  queries.insert(queries.end(), rows.begin() + (5000L * kDim), rows.begin() + (5004L * kDim));
  const size_t query_count = queries.size() / kDim;
  for (size_t q = 0; q < query_count; ++q) {
    const float* query = queries.data() + q * kDim;
    for (const auto& [first, last] : {std::pair<uint32_t, uint32_t>{0, 37},
                                      {37, 3037},
                                      {3037, 43037},
                                      {0, 43037},
                                      {100, 20000}}) {  // splits two segments
      for (size_t k : {size_t{1}, size_t{10}, size_t{64}}) {
        ScanFilter filter;
        filter.first = first;
        filter.last = last;
        const auto want = Naive(rows, query, ids, filter, k);
        for (const LeafPruning pruning : {LeafPruning::kUseLeaves, LeafPruning::kEveryLeaf}) {
          std::vector<Transition> out(k);
          out.resize(ScanNearest(scan, query, ids.data(), filter, out, pruning));
          ExpectSame(out, want);
        }
        filter.excluded_row = first + 1;
        filter.allowed = allowed.data();
        std::vector<Transition> out(k);
        out.resize(ScanNearest(scan, query, ids.data(), filter, out));
        ExpectSame(out, Naive(rows, query, ids, filter, k));
      }
    }
  }
}

TEST(ExhaustiveSearch, BoxTreeKeepsEveryRowOnceInsideItsSegment) {
  const size_t n = 5000;
  const std::vector<float> rows = ClusteredRows(n, 40, 0.1f, 23);
  const std::vector<uint32_t> starts = {1000, 1001, 4000};  // a segment of one row
  const ScanRows scan(rows, starts);
  const std::vector<uint32_t> bounds = {0, 1000, 1001, 4000, 5000};
  std::vector<int> seen(n, 0);
  for (uint32_t s = 0; s + 1 < bounds.size(); ++s) {
    const auto [first, end] = scan.SegmentsOf(bounds[s], bounds[s + 1]);
    EXPECT_EQ(first, s);
    EXPECT_EQ(end, s + 1);
    for (uint32_t leaf = scan.segment_first_leaf(s); leaf < scan.segment_first_leaf(s + 1);
         ++leaf) {
      EXPECT_LE(scan.leaf_first_tile(leaf + 1) - scan.leaf_first_tile(leaf),
                kScanLeafRows / kScanTile);
      for (uint32_t t = scan.leaf_first_tile(leaf); t < scan.leaf_first_tile(leaf + 1); ++t) {
        for (uint32_t lane = 0; lane < kScanTile; ++lane) {
          const uint32_t row = scan.lane_row(t, lane);
          if (row == ScanRows::kNoRow) continue;
          EXPECT_GE(row, bounds[s]);
          EXPECT_LT(row, bounds[s + 1]);
          ++seen[row];
        }
      }
    }
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), long(n));
}

TEST(ExhaustiveSearch, TiesAcrossLeavesAreBrokenByClipId) {
  // 600 copies of 3 rows: every leaf holds ties, and the k smallest clip ids among the nearest
  // row's copies must win although most leaves are pruned after the first.
  const size_t n = 1800;
  const std::vector<float> three = RandomRows(3, 24);
  std::vector<float> rows;
  for (size_t i = 0; i < n; ++i)
    rows.insert(rows.end(), three.begin() + (i % 3) * kDim, three.begin() + (i % 3 + 1) * kDim);
  std::vector<int64_t> ids(n);
  for (size_t i = 0; i < n; ++i) ids[i] = int64_t((i * 1237) % n);
  const ScanRows scan(rows);
  ScanFilter filter;
  filter.last = uint32_t(n);
  for (size_t q = 0; q < 3; ++q) {
    ExpectSame(Scan(scan, three.data() + q * kDim, ids, filter, 10),
               Naive(rows, three.data() + q * kDim, ids, filter, 10));
  }
}

TEST(ExhaustiveSearch, TiesAreBrokenByClipId) {
  // Every row identical: every cost ties, and the k smallest clip ids win, in order.
  const size_t n = 40;
  std::vector<float> rows(n * kDim, 0.25f);
  std::vector<int64_t> ids(n);
  for (size_t i = 0; i < n; ++i) ids[i] = int64_t((i * 17) % n + 100);  // a permutation
  const ScanRows scan(rows);
  const std::vector<float> query(kDim, 0.0f);
  ScanFilter filter;
  filter.last = uint32_t(n);
  const auto out = Scan(scan, query.data(), ids, filter, 10);
  ASSERT_EQ(out.size(), 10u);
  for (size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].clip_id, int64_t(100 + i));
    EXPECT_EQ(out[i].cost, out[0].cost);
  }
  ExpectSame(out, Naive(rows, query.data(), ids, filter, 10));
}

TEST(ExhaustiveSearch, KLargerThanTheRangeReturnsEveryRowOnce) {
  const std::vector<float> rows = RandomRows(11, 9);
  std::vector<int64_t> ids(11);
  for (size_t i = 0; i < 11; ++i) ids[i] = int64_t(i);
  const ScanRows scan(rows);
  ScanFilter filter;
  filter.first = 3;
  filter.last = 11;
  const auto out = Scan(scan, rows.data(), ids, filter, 50);
  ASSERT_EQ(out.size(), 8u);
  ExpectSame(out, Naive(rows, rows.data(), ids, filter, 50));
}

TEST(ExhaustiveSearch, EmptyRangeSpanOrRowsReturnNothing) {
  const std::vector<float> rows = RandomRows(16, 10);
  std::vector<int64_t> ids(16, 1);
  const ScanRows scan(rows);
  ScanFilter filter;  // [0, 0): an empty symbol
  std::vector<Transition> out(10);
  EXPECT_EQ(ScanNearest(scan, rows.data(), ids.data(), filter, out), 0u);
  filter.first = 9;
  filter.last = 4;
  EXPECT_EQ(ScanNearest(scan, rows.data(), ids.data(), filter, out), 0u);
  filter.first = 0;
  filter.last = 16;
  EXPECT_EQ(ScanNearest(scan, rows.data(), ids.data(), filter, std::span<Transition>{}), 0u);
  const ScanRows none;
  EXPECT_EQ(ScanNearest(none, rows.data(), ids.data(), filter, out), 0u);
  // Every row filtered out.
  const std::vector<uint8_t> allowed(16, 0);
  filter.allowed = allowed.data();
  EXPECT_EQ(ScanNearest(scan, rows.data(), ids.data(), filter, out), 0u);
}

TEST(ExhaustiveSearch, OfferKeepsTheKBestSorted) {
  std::vector<Transition> out(3);
  size_t n = 0;
  for (const auto& [id, cost] : std::vector<std::pair<int64_t, float>>{
           {9, 5.0f}, {4, 1.0f}, {7, 3.0f}, {2, 3.0f}, {1, 9.0f}, {3, 1.0f}}) {
    OfferTransition(out, n, {0, id, cost});
  }
  ASSERT_EQ(n, 3u);
  EXPECT_EQ(out[0].clip_id, 3);
  EXPECT_EQ(out[1].clip_id, 4);
  EXPECT_EQ(out[2].clip_id, 2);  // 2 and 7 tie at 3.0: the smaller id stays
}

}  // namespace
}  // namespace mogra
