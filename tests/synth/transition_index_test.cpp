// The transition index on hand-made boundary features: FLANN with exact parameters equals brute
// force, the KD-tree forest's recall, the one cost function, filters, and bad input.
#include "synth/transition_index.h"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <vector>

namespace mogra {
namespace {

// `n` clips spread over three symbols ("run", "walk", "idle"), random features (fixed seed).
BoundarySet RandomSet(size_t n, uint32_t seed) {
  BoundarySet set;
  set.symbols = {"walk", "run", "idle"};  // deliberately unsorted
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  for (size_t i = 0; i < n; ++i) {
    // Clip ids in descending order, so that the index must sort them.
    set.clips.push_back({int64_t(1000 - i), int64_t(i / 10 + 1), uint32_t(i), uint32_t(i + 5),
                         uint32_t(i % 3), i % 4 == 0});
    for (uint32_t d = 0; d < kBoundaryDimension; ++d) {
      set.starts.push_back(g(rng) * float(d + 1));
      set.ends.push_back(g(rng) * float(d + 1));
    }
  }
  set.catalog_revision = 42;
  return set;
}

std::vector<Transition> Query(const TransitionIndex& index, uint32_t row, int32_t symbol, bool next,
                              QueryOptions q, size_t k = 10) {
  std::vector<Transition> out(k);
  TransitionScratch scratch;
  auto n = next ? index.NextOfRow(row, symbol, out, scratch, q)
                : index.PrevOfRow(row, symbol, out, scratch, q);
  EXPECT_TRUE(n.ok()) << n.error().message;
  out.resize(n.ok() ? *n : 0);
  return out;
}

TEST(TransitionIndex, ExactParametersMatchBruteForce) {
  TransitionIndexOptions options;
  options.exact = true;
  options.exhaustive_threshold = 0;  // FLANN for every range
  auto index = TransitionIndex::Build(RandomSet(300, 1), options);
  ASSERT_TRUE(index.ok()) << index.error().message;
  QueryOptions flann, brute;
  flann.mode = SearchMode::kIndex;
  brute.mode = SearchMode::kBruteForce;
  for (uint32_t row = 0; row < index->size(); row += 7) {
    for (int32_t symbol : {kAnySymbol, 0, 1, 2}) {
      for (bool next : {true, false}) {
        for (SymbolFilter filter :
             {SymbolFilter::kPerSymbolIndex, SymbolFilter::kGlobalPostFilter}) {
          flann.filter = filter;
          const auto a = Query(*index, row, symbol, next, flann);
          const auto b = Query(*index, row, symbol, next, brute);
          ASSERT_EQ(a.size(), 10u);
          ASSERT_EQ(a.size(), b.size());
          for (size_t i = 0; i < a.size(); ++i) {
            EXPECT_EQ(a[i].clip_id, b[i].clip_id) << row << " " << symbol << " " << i;
            EXPECT_EQ(a[i].cost, b[i].cost);
            if (i > 0) {
              EXPECT_LE(b[i - 1].cost, b[i].cost);
            }
            if (symbol >= 0) {
              EXPECT_EQ(index->clip(b[i].row).symbol, uint32_t(symbol));
            }
          }
        }
      }
    }
  }
}

// Both FLANN structures on every range (threshold 0), against the exhaustive scan: high recall,
// and every reported cost is the exact cost (re-ranked), never FLANN's distance.
TEST(TransitionIndex, FlannTreesHaveHighRecallAndExactCosts) {
  for (FlannAlgorithm algorithm : {FlannAlgorithm::kKMeansTree, FlannAlgorithm::kKdForest}) {
    TransitionIndexOptions options;
    options.algorithm = algorithm;
    options.exhaustive_threshold = 0;
    options.checks = 512;
    auto index = TransitionIndex::Build(RandomSet(2000, 2), options);
    ASSERT_TRUE(index.ok());
    QueryOptions flann, brute;
    flann.mode = SearchMode::kIndex;
    brute.mode = SearchMode::kBruteForce;
    size_t hit = 0, total = 0;
    for (uint32_t row = 0; row < index->size(); row += 13) {
      const auto a = Query(*index, row, 0, true, flann);
      const auto b = Query(*index, row, 0, true, brute);
      std::set<int64_t> want;
      for (const Transition& t : b) want.insert(t.clip_id);
      for (const Transition& t : a) {
        hit += want.count(t.clip_id);
        EXPECT_EQ(t.cost, index->Cost(row, t.row));
      }
      total += want.size();
    }
    // Random 34-d data is the hard case (the bench measures the corpus-like one).
    EXPECT_GE(double(hit) / double(total), 0.8) << FlannAlgorithmName(algorithm);
  }
}

// The search plan: FLANN exactly for the ranges above the threshold, and kAuto answers a range
// at or below it exactly (the scan), above it with FLANN.
TEST(TransitionIndex, ThresholdChoosesTheSearch) {
  TransitionIndexOptions options;
  options.exhaustive_threshold = 40;  // RandomSet(150): symbols of 50 rows, 150 rows in all
  auto index = TransitionIndex::Build(RandomSet(150, 6), options);
  ASSERT_TRUE(index.ok());
  const auto plan = index->SearchPlan();
  ASSERT_EQ(plan.size(), 4u);
  for (const SearchChoice& c : plan) {
    EXPECT_EQ(c.flann, c.rows > 40u) << c.reason;
    EXPECT_NE(c.reason.find(c.flann ? "> threshold 40" : "<= threshold 40"), std::string::npos)
        << c.reason;
    if (c.flann) {
      EXPECT_EQ(c.checks, options.ChecksFor(c.rows));
    }
  }
  options.exhaustive_threshold = 50;  // a symbol of exactly the threshold is scanned
  auto scanned = TransitionIndex::Build(RandomSet(150, 6), options);
  ASSERT_TRUE(scanned.ok());
  for (const SearchChoice& c : scanned->SearchPlan()) EXPECT_EQ(c.flann, c.symbol == kAnySymbol);
  // The default is the bench's measurement, and says so.
  const TransitionIndexOptions defaults;
  EXPECT_EQ(defaults.exhaustive_threshold, kMeasuredExhaustiveThreshold);
  EXPECT_NE(defaults.threshold_source.find("mogra_bench_transitions"), std::string::npos);
  // The budget grows with the rows and stays within its clamp.
  EXPECT_LE(defaults.ChecksFor(1000), defaults.ChecksFor(100000));
  EXPECT_GE(defaults.ChecksFor(1), 64);
  EXPECT_LE(defaults.ChecksFor(size_t{1} << 40), 4096);
  // kAuto below the threshold is exact: the same answers as brute force.
  QueryOptions autoq, brute;
  brute.mode = SearchMode::kBruteForce;
  for (uint32_t row = 0; row < scanned->size(); row += 11) {
    const auto a = Query(*scanned, row, 1, true, autoq);
    const auto b = Query(*scanned, row, 1, true, brute);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].clip_id, b[i].clip_id);
  }
}

TEST(TransitionIndex, CostIsTheOneFunction) {
  const BoundarySet set = RandomSet(50, 3);
  auto index = TransitionIndex::Build(set);
  ASSERT_TRUE(index.ok());
  const auto scales = index->normaliser().scales();
  for (uint32_t a = 0; a < index->size(); a += 5) {
    for (uint32_t b = 0; b < index->size(); b += 3) {
      // From the raw features and the scales, as documented in transition_cost.h.
      const float* ea = index->boundaries().ends.data() + size_t{a} * kBoundaryDimension;
      const float* sb = index->boundaries().starts.data() + size_t{b} * kBoundaryDimension;
      double manual = 0.0;
      for (uint32_t d = 0; d < kBoundaryDimension; ++d) {
        const double diff = double(ea[d]) * scales[d] - double(sb[d]) * scales[d];
        manual += diff * diff;
      }
      EXPECT_NEAR(index->Cost(a, b), manual, 1e-4 * (1.0 + manual));
      EXPECT_EQ(index->Cost(a, b), TransitionCost(index->end(a), index->start(b)));
    }
  }
  // Every block weighs about its weight²: mean cost of unrelated pairs ≈ 2 Σ w².
  double mean = 0.0;
  for (uint32_t a = 0; a < index->size(); ++a) {
    for (uint32_t b = 0; b < index->size(); ++b) mean += index->Cost(a, b);
  }
  mean /= double(index->size() * index->size());
  const TransitionWeights w;
  const double expected = 2.0 * (w.pose * w.pose + w.joint_velocity * w.joint_velocity +
                                 w.root_velocity * w.root_velocity + w.turning * w.turning);
  EXPECT_NEAR(mean, expected, 0.25 * expected);
}

TEST(TransitionIndex, RowsAreSortedAndFiltersApply) {
  auto index = TransitionIndex::Build(RandomSet(120, 4));
  ASSERT_TRUE(index.ok());
  EXPECT_EQ(index->symbols(), (std::vector<std::string>{"idle", "run", "walk"}));
  for (uint32_t s = 0; s < 3; ++s) {
    const auto [first, last] = index->SymbolRows(s);
    EXPECT_EQ(last - first, 40u);
    for (uint32_t r = first; r + 1 < last; ++r) {
      EXPECT_LT(index->clip(r).clip_id, index->clip(r + 1).clip_id);
    }
  }
  const uint32_t row = *index->RowOf(1000);
  QueryOptions q;
  q.mode = SearchMode::kIndex;
  q.confirmed_only = true;
  q.exclude_self = true;
  for (bool next : {true, false}) {
    const auto out = Query(*index, row, kAnySymbol, next, q, 20);
    EXPECT_EQ(out.size(), 20u);
    for (const Transition& t : out) {
      EXPECT_TRUE(index->clip(t.row).confirmed);
      EXPECT_NE(t.row, row);
    }
  }
  // More than there are: every candidate, once.
  const auto all = Query(*index, row, 0, true, {}, 500);
  EXPECT_EQ(all.size(), 40u);
}

TEST(TransitionIndex, BadInputIsAnError) {
  auto index = TransitionIndex::Build(RandomSet(30, 5));
  ASSERT_TRUE(index.ok());
  std::vector<Transition> out(5);
  TransitionScratch scratch;
  auto unknown = index->Next(99999, "", out, scratch);
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().code, ErrorCode::kNotFound);
  EXPECT_NE(unknown.error().message.find("clip:99999 is not in the transition index"),
            std::string::npos);
  auto symbol = index->Prev(1000, "moonwalk", out, scratch);
  ASSERT_FALSE(symbol.ok());
  EXPECT_NE(symbol.error().message.find("'moonwalk'"), std::string::npos);
  EXPECT_FALSE(index->NextOfRow(30, kAnySymbol, out, scratch).ok());
  EXPECT_FALSE(index->NextOfRow(0, 3, out, scratch).ok());
  auto ok = index->Next(1000, "run", out, scratch);
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(*ok, 5u);

  EXPECT_FALSE(TransitionIndex::Build(BoundarySet{}).ok());
  BoundarySet nan = RandomSet(10, 6);
  nan.starts[17] = std::nanf("");
  EXPECT_EQ(TransitionIndex::Build(nan).error().code, ErrorCode::kInvalidInput);
  BoundarySet ragged = RandomSet(10, 6);
  ragged.ends.pop_back();
  EXPECT_FALSE(TransitionIndex::Build(ragged).ok());
  BoundarySet twice = RandomSet(10, 6);
  twice.clips[3].clip_id = twice.clips[4].clip_id;
  EXPECT_NE(TransitionIndex::Build(twice).error().message.find("appears twice"), std::string::npos);
}

}  // namespace
}  // namespace mogra
