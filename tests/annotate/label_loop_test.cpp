// The learning loop's incremental kNN (annotate/label_loop.h): after every confirm, correction,
// un-confirm, addition and removal, the predictions equal a full re-propagation of the same
// confirmed set, and `changed` names exactly the proposed rows whose prediction moved.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "annotate/knn_labels.h"
#include "annotate/label_loop.h"

namespace mogra {
namespace {

// Clusters of clips: each symbol a centre, features the centre plus noise (fixed seed).
std::vector<float> ClusteredFeatures(size_t rows, uint32_t dim, std::mt19937& rng,
                                     std::vector<int>& truth, int symbols, float sd = 0.6f) {
  // (the duration block is one dimension weighted like the 120 of the pose block: noise there
  // weighs as much as all the pose's)
  std::normal_distribution<float> noise(0.0f, sd);
  std::vector<std::vector<float>> centres(static_cast<size_t>(symbols), std::vector<float>(dim));
  std::uniform_real_distribution<float> spread(-2.0f, 2.0f);
  for (auto& c : centres) {
    for (float& x : c) x = spread(rng);
  }
  std::vector<float> features(rows * dim);
  truth.resize(rows);
  for (size_t r = 0; r < rows; ++r) {
    truth[r] = static_cast<int>(rng() % static_cast<unsigned>(symbols));
    for (uint32_t d = 0; d < dim; ++d) features[r * dim + d] = centres[truth[r]][d] + noise(rng);
  }
  return features;
}

std::string Symbol(int s) {
  return "sym" + std::to_string(s);
}

// The loop after a full re-propagation, and the rows whose prediction differs from `before`.
void ExpectEqualsFull(const LabelLoop& loop, const std::string& what) {
  LabelLoop full = loop;
  full.Recompute();
  for (size_t r = 0; r < loop.rows(); ++r) {
    ASSERT_EQ(loop.prediction(r), full.prediction(r)) << what << ": row " << r;
  }
}

TEST(LabelLoop, IncrementalEqualsFullRepropagation) {
  std::mt19937 rng(7);
  const KnnFeatureOptions options;
  const uint32_t dim = KnnFeatureDimension(options);
  std::vector<int> truth;
  const std::vector<float> features = ClusteredFeatures(400, dim, rng, truth, 5);
  auto built = LabelLoop::Build(features, options);
  ASSERT_TRUE(built.ok()) << built.error().message;
  LabelLoop loop = std::move(*built);
  std::vector<float> extra_features = ClusteredFeatures(40, dim, rng, truth, 5);
  size_t added = 0;
  std::vector<size_t> changed;
  std::set<size_t> confirmed;
  size_t total_changed = 0;
  for (int step = 0; step < 300; ++step) {
    std::vector<LabelLoop::Prediction> before;
    for (size_t r = 0; r < loop.rows(); ++r) before.push_back(loop.prediction(r));
    changed.clear();
    const unsigned op = rng() % 10;
    size_t row = rng() % loop.rows();
    std::string what;
    if (op < 5 || confirmed.empty()) {  // confirm a proposed row
      ASSERT_TRUE(loop.Confirm(row, Symbol(truth[row % truth.size()]), changed).ok());
      if (loop.state(row) == LabelLoop::RowState::kConfirmedRow) confirmed.insert(row);
      what = "confirm";
    } else {
      row = *std::next(confirmed.begin(), static_cast<long>(rng() % confirmed.size()));
      if (op < 7) {  // a correction
        ASSERT_TRUE(loop.Confirm(row, Symbol(static_cast<int>(rng() % 5)), changed).ok());
        what = "correct";
      } else if (op < 8) {
        loop.Unconfirm(row, changed);
        confirmed.erase(row);
        what = "unconfirm";
      } else if (op < 9) {
        loop.Remove(row, changed);
        confirmed.erase(row);
        what = "remove";
      } else if (added < 40) {
        auto fresh = loop.AddRow(std::span(extra_features).subspan(added * dim, dim));
        ASSERT_TRUE(fresh.ok());
        ++added;
        what = "add";
      }
    }
    ExpectEqualsFull(loop, "step " + std::to_string(step) + " " + what);
    // `changed` is exactly the other proposed rows whose prediction moved, ascending, once each.
    std::vector<size_t> moved;
    for (size_t r = 0; r < before.size(); ++r) {
      if (r != row && loop.state(r) == LabelLoop::RowState::kProposedRow &&
          !(loop.prediction(r) == before[r]))
        moved.push_back(r);
    }
    EXPECT_EQ(changed, moved) << "step " << step << " " << what;
    total_changed += changed.size();
  }
  EXPECT_GT(confirmed.size(), 20u);
  EXPECT_GT(total_changed, 100u);  // the edits did move proposals
}

TEST(LabelLoop, LearnsTheClusters) {
  std::mt19937 rng(3);
  const KnnFeatureOptions options;
  const uint32_t dim = KnnFeatureDimension(options);
  std::vector<int> truth;
  const std::vector<float> features = ClusteredFeatures(300, dim, rng, truth, 4, 0.2f);
  auto loop = LabelLoop::Build(features, options);
  ASSERT_TRUE(loop.ok());
  std::vector<size_t> changed;
  EXPECT_FALSE(loop->prediction(0).known);  // nothing confirmed: no proposal
  for (size_t r = 0; r < 20; ++r) ASSERT_TRUE(loop->Confirm(r, Symbol(truth[r]), changed).ok());
  size_t right = 0, proposed = 0;
  for (size_t r = 20; r < 300; ++r) {
    ASSERT_TRUE(loop->prediction(r).known);
    ++proposed;
    right += loop->vocabulary()[loop->prediction(r).label] == Symbol(truth[r]);
  }
  EXPECT_GT(static_cast<double>(right) / static_cast<double>(proposed), 0.95);
}

TEST(LabelLoop, QueueOrders) {
  std::mt19937 rng(11);
  const KnnFeatureOptions options;
  const uint32_t dim = KnnFeatureDimension(options);
  std::vector<int> truth;
  const std::vector<float> features = ClusteredFeatures(200, dim, rng, truth, 4);
  auto loop = LabelLoop::Build(features, options);
  ASSERT_TRUE(loop.ok());
  std::vector<size_t> changed;
  for (size_t r = 0; r < 6; ++r) ASSERT_TRUE(loop->Confirm(r, Symbol(truth[r]), changed).ok());
  const auto uncertain = loop->Queue(LabelLoop::QueueOrder::kLeastCertain, 1000);
  ASSERT_EQ(uncertain.size(), 194u);
  for (size_t i = 1; i < uncertain.size(); ++i) {
    EXPECT_GE(uncertain[i - 1].gain, uncertain[i].gain);
    EXPECT_EQ(uncertain[i].gain, 1.0f - loop->prediction(uncertain[i].row).confidence);
  }
  const auto gain = loop->Queue(LabelLoop::QueueOrder::kExpectedGain, 10);
  ASSERT_EQ(gain.size(), 10u);
  for (size_t i = 1; i < gain.size(); ++i) EXPECT_GE(gain[i - 1].gain, gain[i].gain);
  // A clip's gain is at least its own doubt; the best one settles others too.
  EXPECT_GT(gain.front().gain, 1.0f - loop->prediction(gain.front().row).confidence);
}

TEST(LabelLoop, RefusesBadInput) {
  const KnnFeatureOptions options;
  const std::vector<float> odd(KnnFeatureDimension(options) + 1, 0.0f);
  EXPECT_FALSE(LabelLoop::Build(odd, options).ok());
  std::vector<float> nan(KnnFeatureDimension(options), 0.0f);
  nan[3] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(LabelLoop::Build(nan, options).ok());
  LabelLoopOptions no_neighbours;
  no_neighbours.k = 0;
  EXPECT_FALSE(LabelLoop::Build({}, options, no_neighbours).ok());
  auto loop = LabelLoop::Build({}, options);
  ASSERT_TRUE(loop.ok());
  EXPECT_FALSE(loop->AddRow(odd).ok());
  std::vector<size_t> changed;
  EXPECT_TRUE(loop->Confirm(99, "walk", changed).ok());  // out of range: nothing
  EXPECT_FALSE(loop->Confirm(0, "", changed).ok());
}

}  // namespace
}  // namespace mogra
