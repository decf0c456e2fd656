// Segmentation by example: subsequence DTW, non-maximum suppression, boundary refinement and the
// matcher on hand-made feature tracks with planted copies of an example (deterministic: fixed
// seeds), its errors, and a bow planted in a real take's motion (skipped without the corpus).
#include "annotate/example_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include "annotate/subsequence_dtw.h"
#include "tests/support/sample_takes.h"

namespace mogra {
namespace {

constexpr uint32_t kDim = kMotionFeatureDimension;

double IoU(ClipRange a, ClipRange b) {
  const uint32_t first = std::max(a.first, b.first), end = std::min(a.end, b.end);
  const double inter = end > first ? end - first : 0;
  return inter / (double(a.frames()) + double(b.frames()) - inter);
}

// A track of `rows` rows of slow random drift (a body standing and shifting its weight), 30 Hz:
// about 0.08 apart between two such tracks, a quarter of the default reference cost.
FeatureTrack Background(uint32_t rows, uint32_t seed) {
  FeatureTrack track;
  track.stride = 1;
  track.take_frames = rows;
  track.frame_time = 1.0 / 30.0;
  track.leg_length = 0.9f;
  track.values.resize(size_t{rows} * kDim);
  std::mt19937 random(seed);
  std::normal_distribution<float> noise(0.0f, 0.003f);
  std::vector<float> level(kDim, 0.0f);
  for (uint32_t r = 0; r < rows; ++r) {
    for (uint32_t d = 0; d < kDim; ++d) {
      level[d] = 0.95f * level[d] + noise(random);
      track.values[size_t{r} * kDim + d] = level[d];
    }
  }
  return track;
}

// Gesture `kind` at phase t in [0, 1]: a smooth bump through a few dimensions.
float Gesture(int kind, uint32_t d, double t) {
  const double pi = 3.14159265358979;
  if (kind == 0) {  // "raise the right hand and wave": dims 9-11 and 24-26
    if (d >= 9 && d < 12) return float(0.8 * std::sin(pi * t) * (d == 10 ? 1.0 : 0.4));
    if (d >= 24 && d < 27) return float(0.5 * std::sin(4 * pi * t));
    return 0.0f;
  }
  // "bow": the head forward and down, dims 12-14 and 33
  if (d >= 12 && d < 15) return float(0.6 * std::sin(pi * t) * (d == 14 ? 1.0 : -0.5));
  if (d == 33) return float(-0.3 * std::sin(pi * t));
  return 0.0f;
}

// Adds gesture `kind` over rows [first, first + rows).
void Plant(FeatureTrack& track, int kind, uint32_t first, uint32_t rows) {
  for (uint32_t r = 0; r < rows; ++r) {
    const double t = rows > 1 ? double(r) / (rows - 1) : 0.0;
    for (uint32_t d = 0; d < kDim; ++d) {
      track.values[size_t{first + r} * kDim + d] += Gesture(kind, d, t);
    }
  }
}

TEST(SubsequenceDtw, FindsAnExactCopyAndItsStart) {
  FeatureTrack target = Background(200, 1);
  Plant(target, 0, 60, 40);
  FeatureTrack source = Background(60, 2);
  Plant(source, 0, 10, 40);
  // The query: rows 10..49 of the source at half rate.
  std::vector<float> query;
  for (uint32_t r = 10; r < 50; r += 2) {
    const auto row = source.row(r);
    query.insert(query.end(), row.begin(), row.end());
  }
  DtwWorkspace workspace;
  std::vector<float> cost(200);
  std::vector<uint32_t> start(200);
  SubsequenceDtw(query, target.values, kDim, {}, workspace, cost, start);
  const auto best = std::min_element(cost.begin(), cost.end()) - cost.begin();
  EXPECT_NEAR(double(best), 98.0, 2.0);
  EXPECT_NEAR(double(start[size_t(best)]), 60.0, 2.0);
  EXPECT_LT(cost[size_t(best)], 0.1f);
  // No path ends before the query could have been matched at all (20 rows, steps >= 1).
  EXPECT_TRUE(std::isinf(cost[5]));
  // Empty inputs leave every cost infinite.
  SubsequenceDtw({}, target.values, kDim, {}, workspace, cost, start);
  EXPECT_TRUE(std::all_of(cost.begin(), cost.end(), [](float c) { return std::isinf(c); }));
}

TEST(ExampleMatcher, FindsPlantedCopiesAtOtherTemposAndNothingElse) {
  FeatureTrack source = Background(80, 3);
  Plant(source, 0, 20, 40);
  FeatureTrack target = Background(400, 4);
  Plant(target, 0, 30, 40);   // same tempo
  Plant(target, 0, 120, 64);  // 1.6× slower
  Plant(target, 1, 230, 40);  // another gesture: no proposal
  Plant(target, 0, 320, 26);  // 1.5× faster
  const ExampleClip example{"wave", &source, {20, 60}};
  auto matcher = ExampleMatcher::Build(std::span(&example, 1));
  ASSERT_TRUE(matcher.ok()) << matcher.error().message;
  EXPECT_FALSE(matcher->references_measured()[0]);  // one example: the default reference
  ExampleSearchWorkspace workspace;
  auto found = matcher->Search(target, {}, {}, workspace);
  ASSERT_TRUE(found.ok()) << found.error().message;
  ASSERT_EQ(found->size(), 3u);
  const ClipRange planted[] = {{30, 70}, {120, 184}, {320, 346}};
  for (size_t i = 0; i < 3; ++i) {
    const ExampleProposal& p = (*found)[i];
    EXPECT_EQ(p.symbol, "wave");
    EXPECT_GE(IoU(p.range, planted[i]), 0.8)
        << i << ": [" << p.range.first << ", " << p.range.end << ")";
    EXPECT_GT(p.confidence, 0.8f) << i;
    EXPECT_EQ(p.range, p.matched);  // no cues: no refinement
  }
  // The same search again gives the same answer (the workspace is reused).
  auto again = matcher->Search(target, {}, {}, workspace);
  ASSERT_TRUE(again.ok());
  ASSERT_EQ(again->size(), found->size());
  for (size_t i = 0; i < found->size(); ++i) EXPECT_EQ((*again)[i].range, (*found)[i].range);
}

// One wave and two bows as examples; a target with a wave at [20, 60), a bow at [120, 170) and a
// wave at [220, 264).
struct WaveAndBows {
  FeatureTrack wave_source = Background(80, 5), bow_source = Background(80, 6),
               bow_source2 = Background(90, 7), target = Background(300, 8);
  std::vector<ExampleClip> examples;
  WaveAndBows() {
    Plant(wave_source, 0, 20, 40);
    Plant(bow_source, 1, 10, 50);
    Plant(bow_source2, 1, 20, 56);
    Plant(target, 0, 20, 40);
    Plant(target, 1, 120, 50);
    Plant(target, 0, 220, 44);
    examples = {{"wave", &wave_source, {20, 60}},
                {"bow", &bow_source, {10, 60}},
                {"bow", &bow_source2, {20, 76}}};
  }
};

TEST(ExampleMatcher, SymbolsCompeteAndExcludedFramesAreNotProposed) {
  const WaveAndBows set;
  const FeatureTrack& target = set.target;
  auto matcher = ExampleMatcher::Build(set.examples);
  ASSERT_TRUE(matcher.ok()) << matcher.error().message;
  ASSERT_EQ(matcher->symbols().size(), 2u);
  EXPECT_TRUE(matcher->references_measured()[1]);  // two bows: measured against each other
  EXPECT_GT(matcher->references()[1], 0.0f);
  ExampleSearchWorkspace workspace;
  auto found = matcher->Search(target, {}, {}, workspace);
  ASSERT_TRUE(found.ok());
  ASSERT_EQ(found->size(), 3u);
  EXPECT_EQ((*found)[0].symbol, "wave");
  EXPECT_EQ((*found)[1].symbol, "bow");
  EXPECT_EQ((*found)[1].example == 1 || (*found)[1].example == 2, true);
  EXPECT_EQ((*found)[2].symbol, "wave");
  EXPECT_GE(IoU((*found)[1].range, {120, 170}), 0.8);
  // The first wave is an example of this take: it is not proposed again.
  const ClipRange exclude[] = {{20, 60}};
  auto rest = matcher->Search(target, {}, exclude, workspace);
  ASSERT_TRUE(rest.ok());
  ASSERT_EQ(rest->size(), 2u);
  EXPECT_EQ((*rest)[0].symbol, "bow");
  EXPECT_EQ((*rest)[1].symbol, "wave");
}

// Anchored at the start, the path must explain the target from its first row: over a stretch
// that is exactly a copy it costs what the free search finds; with standing rows before the
// copy it costs more, while the free search skips them.
TEST(SubsequenceDtw, AnchoredStartExplainsTheWholeTarget) {
  FeatureTrack source = Background(60, 11);
  Plant(source, 0, 10, 40);
  FeatureTrack target = Background(120, 12);
  Plant(target, 0, 50, 40);
  const auto query = std::span(source.values).subspan(10 * kDim, 40 * kDim);
  SubsequenceDtwOptions free_options, anchored;
  anchored.anchored_start = true;
  DtwWorkspace workspace;
  std::vector<float> cost(120);
  std::vector<uint32_t> start(120);
  SubsequenceDtw(query, target.values, kDim, free_options, workspace, cost, start);
  const float free_cost = cost[89];
  EXPECT_NEAR(start[89], 50u, 2u);
  SubsequenceDtw(query, target.values, kDim, anchored, workspace, cost, start);
  EXPECT_EQ(start[89], 0u);
  EXPECT_GT(cost[89], 2.0f * free_cost);  // 50 standing rows to explain first
  const auto copy = std::span(target.values).subspan(50 * kDim, 40 * kDim);
  std::vector<float> copy_cost(40);
  std::vector<uint32_t> copy_start(40);
  SubsequenceDtw(query, copy, kDim, anchored, workspace, copy_cost, copy_start);
  EXPECT_NEAR(copy_cost[39], free_cost, 0.02f);
}

// What --costs reads: every example's best match, the cost of each over a given stretch, and the
// examples found within one another.
TEST(ExampleMatcher, BestMatchesSpanCostsAndPairCosts) {
  const WaveAndBows set;
  const FeatureTrack& target = set.target;
  auto matcher = ExampleMatcher::Build(set.examples);
  ASSERT_TRUE(matcher.ok()) << matcher.error().message;
  ExampleSearchWorkspace workspace;
  const auto best = matcher->BestMatches(target, workspace);
  ASSERT_EQ(best.size(), 3u);
  EXPECT_GE(std::max(IoU(best[0].range, {20, 60}), IoU(best[0].range, {220, 264})), 0.8);
  EXPECT_GE(IoU(best[1].range, {120, 170}), 0.8);
  EXPECT_GE(IoU(best[2].range, {120, 170}), 0.8);
  const auto on_bow = matcher->SpanCosts(target, {120, 170}, workspace);
  ASSERT_EQ(on_bow.size(), 3u);
  EXPECT_LT(std::max(on_bow[1], on_bow[2]), 0.5f * on_bow[0]);
  EXPECT_NEAR(on_bow[1], best[1].cost, 0.05f);  // the best match was the whole stretch
  // The diagonal is not measured; the two bows are nearer each other than either to the wave.
  EXPECT_TRUE(std::isinf(matcher->pair_cost(1, 1)));
  EXPECT_LT(matcher->pair_cost(1, 2), matcher->pair_cost(1, 0));
  EXPECT_LT(matcher->pair_cost(2, 1), matcher->pair_cost(2, 0));
  EXPECT_NEAR(matcher->references()[1],
              0.5f * (matcher->pair_cost(1, 2) + matcher->pair_cost(2, 1)), 1e-5f);
}

TEST(SuppressNonMaxima, KeepsTheBestOfEachOverlappingGroup) {
  const ScoredRange segments[] = {
      {{0, 40}, 0.6f},     // 0: loses to 1 (overlap 30 of 40)
      {{10, 50}, 0.9f},    // 1: best
      {{48, 90}, 0.7f},    // 2: overlaps 1 by 2 frames of 40: kept at 0.2
      {{100, 110}, 0.5f},  // 3: alone
      {{100, 110}, 0.5f},  // 4: a tie with 3: the earlier index wins
  };
  EXPECT_EQ(SuppressNonMaxima(segments, 0.2f), (std::vector<size_t>{1, 2, 3}));
  // Strictly disjoint.
  EXPECT_EQ(SuppressNonMaxima(segments, 0.0f), (std::vector<size_t>{1, 3}));
  // Everything may overlap.
  EXPECT_EQ(SuppressNonMaxima(segments, 1.0f), (std::vector<size_t>{1, 2, 0, 3, 4}));
  EXPECT_TRUE(SuppressNonMaxima({}, 0.2f).empty());
}

TEST(RefineBoundaries, MovesToTheNearestCueInReach) {
  BoundaryCues cues;
  cues.contact_changes = {18, 95};
  cues.speed_minima = {22, 57, 104};
  // first 20: the contact change at 18 and the speed minimum at 22 are as near: the contact.
  // end 100: the speed minimum at 104 (4 away) beats the contact change at 95 (5 away).
  EXPECT_EQ(RefineBoundaries({20, 100}, cues, 6, 1, 200), (ClipRange{18, 104}));
  // Out of reach: the boundaries stay.
  EXPECT_EQ(RefineBoundaries({30, 80}, cues, 6, 1, 200), (ClipRange{30, 80}));
  // One boundary moves, the other has no cue in reach.
  EXPECT_EQ(RefineBoundaries({55, 80}, cues, 6, 1, 200), (ClipRange{57, 80}));
  // Clamped to the take.
  EXPECT_EQ(RefineBoundaries({20, 100}, cues, 6, 1, 102), (ClipRange{18, 102}));
  // Both boundaries on one cue would leave nothing: unchanged.
  EXPECT_EQ(RefineBoundaries({55, 59}, cues, 6, 1, 200), (ClipRange{55, 59}));
  // Too short for min_frames: unchanged.
  EXPECT_EQ(RefineBoundaries({20, 55}, cues, 6, 40, 200), (ClipRange{20, 55}));
  // No cues at all.
  EXPECT_EQ(RefineBoundaries({20, 55}, {}, 6, 1, 200), (ClipRange{20, 55}));
}

TEST(RefineBoundaries, CuesFromContactsAndSpeed) {
  Contacts contacts;
  contacts.left.in_contact.assign(100, 0);
  contacts.right.in_contact.assign(100, 0);
  contacts.left.intervals = {{0, 30}, {60, 100}};  // a lift at 30, a strike at 60
  contacts.right.intervals = {{10, 60}};           // strike 10, lift 60 (shared)
  std::vector<float> speed(100, 1.0f);
  for (uint32_t f = 40; f < 50; ++f) speed[f] = 0.1f + 0.02f * float(f > 45 ? f - 45 : 45 - f);
  SpeedSegmentOptions valleys;
  valleys.min_seconds = 0.25;
  valleys.smoothing_seconds = 0.0;
  const BoundaryCues cues = ComputeBoundaryCues(contacts, speed, 1.0 / 30.0, valleys);
  EXPECT_EQ(cues.contact_changes, (std::vector<uint32_t>{10, 30, 60}));
  EXPECT_EQ(cues.speed_minima, (std::vector<uint32_t>{45}));
}

TEST(ExampleMatcher, BadInputIsRefusedWithWhereAndWhat) {
  FeatureTrack track = Background(60, 9);
  ExampleSearchWorkspace workspace;
  EXPECT_FALSE(ExampleMatcher::Build({}).ok());
  const ExampleClip empty_symbol{"", &track, {0, 20}};
  auto e1 = ExampleMatcher::Build(std::span(&empty_symbol, 1));
  ASSERT_FALSE(e1.ok());
  EXPECT_NE(e1.error().message.find("example 1: the symbol is empty"), std::string::npos);
  const ExampleClip outside{"bow", &track, {50, 70}};
  auto e2 = ExampleMatcher::Build(std::span(&outside, 1));
  ASSERT_FALSE(e2.ok());
  EXPECT_NE(e2.error().message.find("outside its take's 60 frames"), std::string::npos)
      << e2.error().message;
  const ExampleClip short_clip{"bow", &track, {10, 12}};
  auto e3 = ExampleMatcher::Build(std::span(&short_clip, 1));
  ASSERT_FALSE(e3.ok());
  EXPECT_NE(e3.error().message.find("expected at least 4 feature rows"), std::string::npos)
      << e3.error().message;
  const ExampleClip no_track{"bow", nullptr, {10, 30}};
  EXPECT_FALSE(ExampleMatcher::Build(std::span(&no_track, 1)).ok());
  FeatureTrack coarse = Background(60, 10);
  coarse.stride = 4;
  coarse.take_frames = 240;
  // Takes of other capture rates mix (rows are about 30 Hz apart in both); a bad second example
  // is named by its index.
  const ExampleClip mixed[] = {{"bow", &track, {10, 30}}, {"bow", &coarse, {40, 120}}};
  EXPECT_TRUE(ExampleMatcher::Build(mixed).ok());
  const ExampleClip second_bad[] = {{"bow", &track, {10, 30}}, {"bow", &coarse, {200, 300}}};
  auto e4 = ExampleMatcher::Build(second_bad);
  ASSERT_FALSE(e4.ok());
  EXPECT_NE(e4.error().message.find("example 2 (bow): frames [200, 300)"), std::string::npos)
      << e4.error().message;
  ExampleSearchOptions bad;
  bad.min_confidence = 1.5f;
  const ExampleClip fine{"bow", &track, {10, 30}};
  EXPECT_FALSE(ExampleMatcher::Build(std::span(&fine, 1), bad).ok());
  auto matcher = ExampleMatcher::Build(std::span(&fine, 1));
  ASSERT_TRUE(matcher.ok());
  FeatureTrack none;
  auto nothing = matcher->Search(none, {}, {}, workspace);
  ASSERT_TRUE(nothing.ok());
  EXPECT_TRUE(nothing->empty());
}

// A real bow (Bandai normal style), slowed to 0.75× and planted between two guide gestures of
// another take of the same skeleton, the whole moved and turned: found there, only there.
TEST(ExampleSearchOnTakes, FindsABowPlantedInAnotherTake) {
  MOGRA_LOAD_SAMPLE_OR_SKIP(bow, "bandai1/dataset-1_bow_normal_001.bvh");
  MOGRA_LOAD_SAMPLE_OR_SKIP(guide, "bandai1/dataset-1_guide_happy_001.bvh");
  ASSERT_EQ(bow->skeleton.channel_count(), guide->skeleton.channel_count());
  const uint32_t channels = bow->skeleton.channel_count();
  const uint32_t bow_frames = bow->motion.frame_count(), guide_frames = guide->motion.frame_count();
  const auto slow = static_cast<uint32_t>(std::lround(bow_frames / 0.75));
  std::vector<float> values;
  const auto append = [&](std::span<const float> frame) {
    values.insert(values.end(), frame.begin(), frame.end());
  };
  for (uint32_t f = 0; f < guide_frames; ++f) append(guide->motion.frame(f));
  std::vector<float> mixed(channels);
  for (uint32_t f = 0; f < slow; ++f) {
    const double s = double(f) * (bow_frames - 1) / (slow - 1);
    const auto a = static_cast<uint32_t>(s), b = std::min(a + 1, bow_frames - 1);
    const auto t = static_cast<float>(s - a);
    for (uint32_t c = 0; c < channels; ++c)
      mixed[c] = bow->motion.at(a, c) * (1 - t) + bow->motion.at(b, c) * t;
    append(mixed);
  }
  for (uint32_t f = 0; f < guide_frames; ++f) append(guide->motion.frame(f));
  Take planted = *bow;
  const uint32_t frames = guide_frames * 2 + slow;
  planted.motion = Motion(frames, channels, bow->motion.frame_time(), std::move(values));
  const Take target = test::MovedAndTurned(planted, {2.0f, 0.0f, -1.0f}, 70.0f);

  auto example_take = PrepareExampleSearch(*bow);
  ASSERT_TRUE(example_take.ok()) << example_take.error().message;
  auto target_take = PrepareExampleSearch(target);
  ASSERT_TRUE(target_take.ok()) << target_take.error().message;
  // The bow's motion: from 0.6 s to 0.6 s before its end (the performer stands before and after).
  const uint32_t margin = 18;
  const ExampleClip example{"bow", &example_take->track, {margin, bow_frames - margin}};
  auto matcher = ExampleMatcher::Build(std::span(&example, 1));
  ASSERT_TRUE(matcher.ok()) << matcher.error().message;
  ExampleSearchWorkspace workspace;
  auto found = matcher->Search(target_take->track, target_take->cues, {}, workspace);
  ASSERT_TRUE(found.ok()) << found.error().message;
  const ClipRange expected{guide_frames + static_cast<uint32_t>(margin / 0.75),
                           guide_frames + slow - static_cast<uint32_t>(margin / 0.75)};
  ASSERT_EQ(found->size(), 1u) << "first proposal at "
                               << (found->empty() ? 0 : (*found)[0].range.first);
  EXPECT_GE(IoU((*found)[0].range, expected), 0.7)
      << "[" << (*found)[0].range.first << ", " << (*found)[0].range.end << ") expected ["
      << expected.first << ", " << expected.end << ")";
  EXPECT_GT((*found)[0].confidence, 0.5f);
}

// Thresholds of a regression case, "key value" lines (# comments), by key.
std::map<std::string, double> ReadThresholds(const std::string& path) {
  std::map<std::string, double> values;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string key;
    double value = 0.0;
    if (fields >> key >> value) values[key] = value;
  }
  return values;
}

// The hand-cut dribbles of a take in the curated library (examples/basketball_library.csv).
std::vector<ClipRange> LibraryDribbles(const std::string& take) {
  std::vector<ClipRange> rows;
  std::ifstream in(std::string(MOGRA_SOURCE_DIR) + "/examples/basketball_library.csv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string name, first, end, symbol;
    if (std::getline(fields, name, ',') && std::getline(fields, first, ',') &&
        std::getline(fields, end, ',') && std::getline(fields, symbol, ',') && name == take &&
        symbol == "dribble") {
      rows.push_back(
          {static_cast<uint32_t>(std::stoul(first)), static_cast<uint32_t>(std::stoul(end))});
    }
  }
  return rows;
}

// ACL-style regression on real takes: 06_14's two dribbles find 06_03's (thresholds in
// example_search_regression.txt, next to this file).
TEST(ExampleSearchOnTakes, CmuDribblesStayFound) {
  MOGRA_LOAD_SAMPLE_OR_SKIP(crossover, "cmu/06_14.bvh");
  MOGRA_LOAD_SAMPLE_OR_SKIP(forward, "cmu/06_03.bvh");
  const auto limits = ReadThresholds(std::string(MOGRA_SOURCE_DIR) +
                                     "/tests/annotate/example_search_regression.txt");
  ASSERT_EQ(limits.size(), 3u) << "tests/annotate/example_search_regression.txt";
  const std::vector<ClipRange> examples_at = LibraryDribbles("06_14");
  const std::vector<ClipRange> truth = LibraryDribbles("06_03");
  ASSERT_EQ(examples_at.size(), 2u);
  ASSERT_EQ(truth.size(), 6u);
  auto source = PrepareExampleSearch(*crossover);
  ASSERT_TRUE(source.ok()) << source.error().message;
  auto target = PrepareExampleSearch(*forward);
  ASSERT_TRUE(target.ok()) << target.error().message;
  std::vector<ExampleClip> examples;
  for (const ClipRange& range : examples_at) examples.push_back({"dribble", &source->track, range});
  auto matcher = ExampleMatcher::Build(examples);
  ASSERT_TRUE(matcher.ok()) << matcher.error().message;
  ExampleSearchWorkspace workspace;
  auto in_forward = matcher->Search(target->track, target->cues, {}, workspace);
  ASSERT_TRUE(in_forward.ok()) << in_forward.error().message;
  auto in_own = matcher->Search(source->track, source->cues, examples_at, workspace);
  ASSERT_TRUE(in_own.ok()) << in_own.error().message;
  size_t found = 0, false_proposals = in_own->size();
  double boundary_error = 0.0;
  std::vector<bool> matched(truth.size(), false);
  for (const ExampleProposal& p : *in_forward) {
    size_t hit = truth.size();
    for (size_t t = 0; t < truth.size() && hit == truth.size(); ++t) {
      if (!matched[t] && IoU(p.range, truth[t]) >= 0.5) hit = t;
    }
    if (hit == truth.size()) {
      ++false_proposals;
      continue;
    }
    matched[hit] = true;
    ++found;
    boundary_error += 0.5 * (std::abs(double(p.range.first) - truth[hit].first) +
                             std::abs(double(p.range.end) - truth[hit].end));
  }
  const double mean_error = found ? boundary_error / double(found) : 0.0;
  EXPECT_GE(double(found), limits.at("min_found"));
  EXPECT_LE(double(false_proposals), limits.at("max_false"));
  EXPECT_LE(mean_error, limits.at("max_mean_boundary_error_frames"));
  std::printf("dribbles found %zu of %zu, false %zu, mean boundary error %.1f frames\n", found,
              truth.size(), false_proposals, mean_error);
}

}  // namespace
}  // namespace mogra
