// kNN label propagation: feature invariance to where a take is and which way it faces, a fixed
// dimension across skeletons, weighted votes on hand-made features, and leave one style out on
// three Bandai Namco styles.
#include "annotate/knn_labels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "annotate/label_loop.h"
#include "annotate/segment.h"
#include "body/contacts.h"
#include "tests/support/sample_takes.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

std::vector<ClipRange> HalfCycleRanges(const Take& take, const FootJoints& feet) {
  auto contacts = DetectContacts(take, feet);
  EXPECT_TRUE(contacts.ok());
  std::vector<ClipRange> ranges;
  if (!contacts.ok()) return ranges;
  for (const HalfCycle& h : SegmentHalfCycles(*contacts, take.motion.frame_time())) {
    ranges.push_back(h.range);
  }
  // And a clip that ends on the take's last frame, which has no closing strike after it.
  ranges.push_back({take.motion.frame_count() - 20, take.motion.frame_count()});
  return ranges;
}

void ExpectInvariant(const Take& take) {
  auto feet = FindFootJoints(take.skeleton);
  ASSERT_TRUE(feet.ok()) << feet.error().message;
  const std::vector<ClipRange> ranges = HalfCycleRanges(take, *feet);
  ASSERT_GE(ranges.size(), 4u);
  const KnnFeatureOptions options;
  auto reference = ClipFeatures(take, *feet, ranges, options);
  ASSERT_TRUE(reference.ok()) << reference.error().message;
  for (float yaw : {137.0f, -90.0f}) {
    const Take moved = test::MovedAndTurned(take, {3.2f, 0.15f, -5.7f}, yaw);
    auto moved_feet = FindFootJoints(moved.skeleton);
    ASSERT_TRUE(moved_feet.ok());
    EXPECT_EQ(moved_feet->pelvis, feet->pelvis + 1);
    auto turned = ClipFeatures(moved, *moved_feet, ranges, options);
    ASSERT_TRUE(turned.ok()) << turned.error().message;
    ASSERT_EQ(turned->size(), reference->size());
    float worst = 0.0f;
    for (size_t i = 0; i < reference->size(); ++i) {
      worst = std::max(worst, std::abs((*turned)[i] - (*reference)[i]));
    }
    EXPECT_LT(worst, 1e-4f) << take.name << " yaw " << yaw;
  }
}

TEST(KnnFeatures, InvariantToPositionAndHeadingBandai) {
  MOGRA_LOAD_SAMPLE_OR_SKIP(take, "bandai1/dataset-1_walk-left_normal_001.bvh");
  ExpectInvariant(*take);
}

TEST(KnnFeatures, InvariantToPositionAndHeadingCmu) {
  MOGRA_LOAD_SAMPLE_OR_SKIP(take, "cmu/06_03.bvh");
  ExpectInvariant(*take);
}

// With kCaptureZ the heading block is the facing in the capture frame: it turns with the take.
TEST(KnnFeatures, CaptureHeadingTurnsWithTheTake) {
  MOGRA_LOAD_SAMPLE_OR_SKIP(take, "bandai1/dataset-1_walk_normal_001.bvh");
  auto feet = FindFootJoints(take->skeleton);
  ASSERT_TRUE(feet.ok());
  KnnFeatureOptions options;
  options.reference = DirectionReference::kCaptureZ;
  const ClipRange range{30, 60};
  auto a = ClipFeature(*take, *feet, range, options);
  const Take moved = test::MovedAndTurned(*take, {1.0f, 0.0f, 2.0f}, 90.0f);
  auto moved_feet = FindFootJoints(moved.skeleton);
  ASSERT_TRUE(moved_feet.ok());
  auto b = ClipFeature(moved, *moved_feet, range, options);
  ASSERT_TRUE(a.ok() && b.ok());
  const uint32_t h = KnnFeatureDimension(options) - 2;
  // A yaw of +90° about +Y maps the direction (x, z) to (z, -x).
  EXPECT_NEAR((*b)[h], (*a)[h + 1], 1e-4f);
  EXPECT_NEAR((*b)[h + 1], -(*a)[h], 1e-4f);
  for (uint32_t d = 0; d < h; ++d) EXPECT_NEAR((*b)[d], (*a)[d], 1e-4f) << d;
}

TEST(KnnFeatures, DimensionDoesNotDependOnTheSkeleton) {
  const std::vector<std::string> files = {"cmu/06_03.bvh", "bandai1/dataset-1_run_happy_001.bvh",
                                          "cmu-3dsmax/131_01.bvh", "misc/test_mocapbank.bvh"};
  std::set<uint32_t> joint_counts;
  for (uint32_t samples : {2u, 8u, 13u}) {
    KnnFeatureOptions options;
    options.samples = samples;
    EXPECT_EQ(KnnFeatureDimension(options), 1 + 3 * samples + 15 * samples);
    for (const std::string& file : files) {
      MOGRA_LOAD_SAMPLE_OR_SKIP(take, file);
      joint_counts.insert(take->skeleton.joint_count());
      auto feet = FindFootJoints(take->skeleton);
      ASSERT_TRUE(feet.ok()) << file;
      auto key = FindKeyJoints(take->skeleton, *feet);
      ASSERT_TRUE(key.ok()) << file;
      EXPECT_TRUE(key->hands_from_names && key->head_from_name) << file;
      auto feature = ClipFeature(*take, *feet, {10, 40}, options);
      ASSERT_TRUE(feature.ok()) << file << ": " << feature.error().message;
      EXPECT_EQ(feature->size(), KnnFeatureDimension(options)) << file;
    }
  }
  EXPECT_GE(joint_counts.size(), 3u);  // the skeletons really differ (22, 31, 19 joints)
}

TEST(KnnFeatures, BadRangesAndOptionsAreErrors) {
  MOGRA_LOAD_SAMPLE_OR_SKIP(take, "bandai1/dataset-1_walk_normal_001.bvh");
  auto feet = FindFootJoints(take->skeleton);
  ASSERT_TRUE(feet.ok());
  const uint32_t frames = take->motion.frame_count();
  EXPECT_FALSE(ClipFeature(*take, *feet, {5, 5}).ok());
  EXPECT_FALSE(ClipFeature(*take, *feet, {frames - 5, frames + 1}).ok());
  KnnFeatureOptions one;
  one.samples = 1;
  EXPECT_FALSE(ClipFeature(*take, *feet, {0, 10}, one).ok());
  EXPECT_TRUE(ClipFeature(*take, *feet, {frames - 1, frames}).ok());  // a single frame
}

// ---------------------------------------------------------------------------------------------
// Propagation on hand-made features: only the duration dimension varies, so distances are
// |Δduration| / std (every other dimension is constant and gets weight 0).

struct Set {
  KnnFeatureOptions options;
  std::vector<float> features;
  std::vector<std::string> symbols;
  uint32_t dim = 0;

  Set() {
    options.samples = 2;
    dim = KnnFeatureDimension(options);
  }
  void Add(float duration, const std::string& symbol) {
    features.resize(features.size() + dim, 0.25f);
    features[features.size() - dim] = duration;
    symbols.push_back(symbol);
  }
  std::vector<float> Query(float duration) const {
    std::vector<float> q(dim, 0.25f);
    q[0] = duration;
    return q;
  }
};

// Gesture weights: the same feature, only the pose profile counts. A clip as long as the
// confirmed wave but posed like the confirmed bow is proposed "bow".
TEST(KnnFeatures, GestureOptionsWeighThePoseAlone) {
  const KnnFeatureOptions gesture = GestureKnnFeatureOptions();
  EXPECT_EQ(KnnFeatureDimension(gesture), KnnFeatureDimension(KnnFeatureOptions{}));
  for (const FeatureBlock& block : KnnFeatureBlocks(gesture))
    EXPECT_EQ(block.weight, block.name == "pose" ? 1.0f : 0.0f) << block.name;
  const KnnFeatureOptions capture =
      GestureKnnFeatureOptions({.reference = DirectionReference::kCaptureZ});
  EXPECT_EQ(capture.reference, DirectionReference::kCaptureZ);  // the rest of the options stay
  const uint32_t dim = KnnFeatureDimension(gesture);
  const auto row = [&](float duration, float pose) {
    std::vector<float> r(dim, 0.0f);
    r[0] = duration;
    for (const FeatureBlock& block : KnnFeatureBlocks(gesture)) {
      if (block.name == "pose") std::fill_n(r.begin() + block.offset, block.size, pose);
    }
    return r;
  };
  std::vector<float> features;
  for (const auto& r : {row(1.0f, 0.0f), row(6.0f, 1.0f), row(6.0f, 0.1f), row(1.0f, 0.9f)})
    features.insert(features.end(), r.begin(), r.end());
  auto loop = LabelLoop::Build(features, gesture, {.k = 1});
  ASSERT_TRUE(loop.ok()) << loop.error().message;
  std::vector<size_t> changed;
  ASSERT_TRUE(loop->Confirm(0, "bow", changed).ok());
  ASSERT_TRUE(loop->Confirm(1, "wave", changed).ok());
  ASSERT_TRUE(loop->prediction(2).known);
  EXPECT_EQ(loop->vocabulary()[loop->prediction(2).label], "bow");
  EXPECT_EQ(loop->vocabulary()[loop->prediction(3).label], "wave");
}

TEST(LabelPropagator, MajorityAndConfidence) {
  Set set;
  for (int i = 0; i < 3; ++i) set.Add(1.0f, "walk");
  for (int i = 0; i < 2; ++i) set.Add(1.0f, "run");
  for (int i = 0; i < 4; ++i) set.Add(10.0f, "idle");
  LabelPropagator propagator;
  ASSERT_TRUE(propagator.Build(set.features, set.symbols, set.options).ok());
  EXPECT_EQ(propagator.size(), 9u);
  EXPECT_TRUE(propagator.exact());
  // Five neighbours at distance 0 vote with equal weights: 3 of 5.
  auto p = propagator.Predict(set.Query(1.0f), 5);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->symbol, "walk");
  EXPECT_NEAR(p->confidence, 0.6f, 1e-6f);
  EXPECT_NEAR(p->nearest_distance, 0.0f, 1e-6f);
  auto far = propagator.Predict(set.Query(9.0f), 4);
  ASSERT_TRUE(far.ok());
  EXPECT_EQ(far->symbol, "idle");
  EXPECT_FLOAT_EQ(far->confidence, 1.0f);
  // k larger than the set is clamped; the distant idle clips add a little weight.
  auto all = propagator.Predict(set.Query(1.0f), 50);
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->symbol, "walk");
  EXPECT_LT(all->confidence, 0.6f);
  EXPECT_GT(all->confidence, 0.59f);
}

TEST(LabelPropagator, NearerVotesWeighMore) {
  Set set;
  set.Add(0.0f, "a");
  set.Add(3.0f, "b");
  set.Add(3.0f, "b");
  LabelPropagator propagator;
  ASSERT_TRUE(propagator.Build(set.features, set.symbols, set.options).ok());
  // mean 2, standard deviation sqrt(2): normalised distance = |Δ| / sqrt(2) (block weight 1).
  const float s = 1.0f / std::sqrt(2.0f), eps = PropagatorOptions{}.distance_epsilon;
  const float wa = 1.0f / (0.5f * s + eps), wb = 2.0f / (2.5f * s + eps);
  auto p = propagator.Predict(set.Query(0.5f), 3);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->symbol, "a");  // one near vote beats two far ones
  EXPECT_NEAR(p->confidence, wa / (wa + wb), 1e-5f);
  auto q = propagator.Predict(set.Query(1.6f), 3);
  ASSERT_TRUE(q.ok());
  EXPECT_EQ(q->symbol, "b");
}

TEST(LabelPropagator, KdTreeForestAgreesWithLinearSearch) {
  Set set;
  uint32_t state = 12345;  // a fixed LCG: deterministic on every platform
  const auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return static_cast<float>(state >> 8) / static_cast<float>(1u << 24);
  };
  std::vector<float> queries;
  for (int i = 0; i < 300; ++i) {
    set.Add(next() * 4.0f, next() < 0.5f ? "x" : "y");
    for (uint32_t d = 1; d < set.dim; ++d) set.features[set.features.size() - set.dim + d] = next();
  }
  for (int i = 0; i < 20; ++i) {
    for (uint32_t d = 0; d < set.dim; ++d) queries.push_back(next());
  }
  LabelPropagator linear, forest;
  ASSERT_TRUE(linear.Build(set.features, set.symbols, set.options).ok());
  PropagatorOptions tree_options;
  tree_options.max_linear = 0;
  tree_options.checks = 100000;  // more leaves than points: the forest search is exhaustive
  ASSERT_TRUE(forest.Build(set.features, set.symbols, set.options, tree_options).ok());
  EXPECT_TRUE(linear.exact());
  EXPECT_FALSE(forest.exact());
  auto a = linear.PredictAll(queries, 5);
  auto b = forest.PredictAll(queries, 5);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->size(), 20u);
  for (size_t i = 0; i < a->size(); ++i) {
    EXPECT_EQ((*a)[i].symbol, (*b)[i].symbol) << i;
    EXPECT_NEAR((*a)[i].confidence, (*b)[i].confidence, 1e-5f) << i;
  }
}

TEST(LabelPropagator, ErrorsAreStatuses) {
  Set set;
  LabelPropagator propagator;
  EXPECT_FALSE(propagator.Predict(set.Query(1.0f)).ok());                       // before Build
  EXPECT_FALSE(propagator.Build(set.features, set.symbols, set.options).ok());  // no clips
  set.Add(1.0f, "walk");
  set.Add(2.0f, "run");
  std::vector<std::string> one = {"walk"};
  EXPECT_FALSE(propagator.Build(set.features, one, set.options).ok());
  std::vector<std::string> empty = {"walk", ""};
  EXPECT_FALSE(propagator.Build(set.features, empty, set.options).ok());
  std::vector<float> nan = set.features;
  nan[1] = std::nanf("");
  EXPECT_FALSE(propagator.Build(nan, set.symbols, set.options).ok());
  ASSERT_TRUE(propagator.Build(set.features, set.symbols, set.options).ok());
  EXPECT_FALSE(propagator.Predict(set.Query(1.0f), 0).ok());
  std::vector<float> short_query(set.dim - 1, 0.0f);
  EXPECT_FALSE(propagator.Predict(short_query).ok());
  EXPECT_TRUE(propagator.Predict(set.Query(1.0f)).ok());
}

// ---------------------------------------------------------------------------------------------
// Real data: leave one style out on three Bandai Namco styles.

struct StyleClips {
  std::string style;
  std::vector<float> features;
  std::vector<std::string> contents;  // ground truth: the file name's content
};

// "dataset-1_walk-back_happy_001" → {"walk-back", "happy"}.
std::pair<std::string, std::string> ContentAndStyle(const std::string& stem) {
  const size_t a = stem.find('_'), b = stem.find('_', a + 1), c = stem.find('_', b + 1);
  return {stem.substr(a + 1, b - a - 1), stem.substr(b + 1, c - b - 1)};
}

void AddFile(const std::filesystem::path& file, const KnnFeatureOptions& options,
             StyleClips& clips) {
  auto loaded = test::LoadTake(file);
  ASSERT_TRUE(loaded.ok()) << file;
  const Take& take = *loaded;
  auto feet = FindFootJoints(take.skeleton);
  ASSERT_TRUE(feet.ok()) << file;
  auto contacts = DetectContacts(take, *feet);
  ASSERT_TRUE(contacts.ok()) << file;
  std::vector<ClipRange> ranges;
  for (const HalfCycle& h : SegmentHalfCycles(*contacts, take.motion.frame_time())) {
    ranges.push_back(h.range);
  }
  auto features = ClipFeatures(take, *feet, ranges, options);
  ASSERT_TRUE(features.ok()) << file;
  clips.features.insert(clips.features.end(), features->begin(), features->end());
  clips.contents.insert(clips.contents.end(), ranges.size(),
                        ContentAndStyle(file.stem().string()).first);
}

// The contacts segmenter's half cycles of every locomotion file of three styles; each style in
// turn is predicted from the other two. The features carry the capture-frame heading because
// Bandai's walk-left/right are world directions (see annotate/rules.h, kCaptureZ).
TEST(LabelPropagator, LeaveOneStyleOutOnBandai) {
  const std::set<std::string> contents = {"walk",      "run",       "dash",
                                          "walk-back", "walk-left", "walk-right"};
  KnnFeatureOptions options;
  options.reference = DirectionReference::kCaptureZ;
  std::vector<StyleClips> styles = {{"active", {}, {}}, {"angry", {}, {}}, {"childish", {}, {}}};
  for (const auto& file : test::SampleBvhFiles()) {
    if (file.parent_path().filename() != "bandai1") continue;
    const auto [content, style] = ContentAndStyle(file.stem().string());
    for (StyleClips& clips : styles) {
      if (clips.style == style && contents.count(content)) AddFile(file, options, clips);
    }
  }
  if (styles[0].contents.empty()) GTEST_SKIP() << "no Bandai Namco files";
  size_t clips = 0, correct = 0;
  for (size_t held = 0; held < styles.size(); ++held) {
    std::vector<float> features;
    std::vector<std::string> symbols;
    for (size_t s = 0; s < styles.size(); ++s) {
      if (s == held) continue;
      features.insert(features.end(), styles[s].features.begin(), styles[s].features.end());
      symbols.insert(symbols.end(), styles[s].contents.begin(), styles[s].contents.end());
    }
    LabelPropagator propagator;
    ASSERT_TRUE(propagator.Build(features, symbols, options).ok());
    auto predicted = propagator.PredictAll(styles[held].features, 5);
    ASSERT_TRUE(predicted.ok());
    for (size_t i = 0; i < predicted->size(); ++i) {
      correct += (*predicted)[i].symbol == styles[held].contents[i];
    }
    clips += predicted->size();
  }
  // Measured 166 / 192 = 0.865 (bench: mogra_bench_labels --styles 3 --segmenter contacts).
  // Two confirmed styles are little to learn from: the losses are dashes of the held-out style
  // called run (10 of 18) and some walk-backs; with all 14 other styles confirmed the same
  // features reach 0.947 (the benchmark). 0.80 leaves room for about 12 clips of drift from
  // contact-detection tuning without letting a broken feature through (heading-invariant
  // features, which cannot name walk-left/right, score 0.734 here).
  EXPECT_EQ(clips, 192u);
  EXPECT_GE(static_cast<double>(correct) / clips, 0.80) << correct << " / " << clips;
}

}  // namespace
}  // namespace mogra
