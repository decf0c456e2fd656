// The exhaustive scan (synth/exhaustive_search.h) against a naive reference: every row's
// TransitionCost, sorted by (cost, clip id). Fixed seeds; ranges not aligned to tiles; ties;
// k larger than the range; empty ranges and spans; the filter.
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
  ScanScratch scratch;
  out.resize(ScanNearest(scan, query, ids.data(), filter, out, scratch));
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
  ScanScratch scratch;
  EXPECT_EQ(ScanNearest(scan, rows.data(), ids.data(), filter, out, scratch), 0u);
  filter.first = 9;
  filter.last = 4;
  EXPECT_EQ(ScanNearest(scan, rows.data(), ids.data(), filter, out, scratch), 0u);
  filter.first = 0;
  filter.last = 16;
  EXPECT_EQ(ScanNearest(scan, rows.data(), ids.data(), filter, std::span<Transition>{}, scratch),
            0u);
  const ScanRows none;
  EXPECT_EQ(ScanNearest(none, rows.data(), ids.data(), filter, out, scratch), 0u);
  // Every row filtered out.
  const std::vector<uint8_t> allowed(16, 0);
  filter.allowed = allowed.data();
  EXPECT_EQ(ScanNearest(scan, rows.data(), ids.data(), filter, out, scratch), 0u);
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
