// Label rules: hand-made tracks for each branch of the decision, and the accuracy of the rule
// labels on the half cycles of every Bandai Namco locomotion file, whose content (walk, run,
// dash, walk-back, walk-left, walk-right) is in its file name.
#include "annotate/rules.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "annotate/segment.h"
#include "annotate/session_gaits.h"
#include "core/label_choice.h"
#include "tests/support/sample_takes.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

// A track of `frames` frames moving at `velocity` (m/s, x z) while facing +Z, and contacts with
// the given flags for both feet.
struct Synthetic {
  BodyTrack track;
  Contacts contacts;
};

Synthetic MakeSynthetic(uint32_t frames, glm::vec2 velocity, uint8_t left, uint8_t right,
                        glm::vec2 facing = {0.0f, 1.0f}) {
  Synthetic s;
  s.track.frame_time = 1.0 / 30.0;
  for (uint32_t f = 0; f < frames; ++f) {
    s.track.pelvis.push_back(velocity * static_cast<float>(f * s.track.frame_time));
    s.track.facing.push_back(facing);
  }
  s.contacts.left.in_contact.assign(frames, left);
  s.contacts.right.in_contact.assign(frames, right);
  return s;
}

LabelProposal ProposeOne(const Synthetic& s, const RuleOptions& options = {}) {
  const ClipRange all{0, static_cast<uint32_t>(s.track.pelvis.size())};
  const auto proposals = ProposeLabels(s.track, s.contacts, std::span(&all, 1), options);
  EXPECT_EQ(proposals.size(), 1u);
  return proposals.empty() ? LabelProposal{} : proposals.front();
}

TEST(Rules, EachBranchOnSyntheticTracks) {
  // Facing +Z: the character's left is +X.
  EXPECT_EQ(ProposeOne(MakeSynthetic(30, {0.0f, 0.05f}, 1, 1)).symbol, "idle");
  EXPECT_EQ(ProposeOne(MakeSynthetic(30, {0.0f, 1.3f}, 1, 0)).symbol, "walk");
  EXPECT_EQ(ProposeOne(MakeSynthetic(30, {0.0f, -1.0f}, 1, 0)).symbol, "walk-back");
  EXPECT_EQ(ProposeOne(MakeSynthetic(30, {1.0f, 0.1f}, 1, 0)).symbol, "walk-left");
  EXPECT_EQ(ProposeOne(MakeSynthetic(30, {-1.0f, 0.1f}, 1, 0)).symbol, "walk-right");
  // Flight (no foot down) makes a run; a clip alone at 5 m/s is clearly a dash.
  EXPECT_EQ(ProposeOne(MakeSynthetic(30, {0.0f, 2.0f}, 0, 0)).symbol, "run");
  EXPECT_EQ(ProposeOne(MakeSynthetic(30, {0.0f, 5.0f}, 0, 0)).symbol, "dash");
  // Fast with a foot always down (a 30 fps capture that missed the flight) is still a run.
  EXPECT_EQ(ProposeOne(MakeSynthetic(30, {0.0f, 2.3f}, 1, 0)).symbol, "run");
  // Thresholds are overridable.
  RuleOptions strict;
  strict.idle_froude_speed = 0.6f;  // 1.74 m/s for the reference leg
  EXPECT_EQ(ProposeOne(MakeSynthetic(30, {0.0f, 1.3f}, 1, 0), strict).symbol, "idle");
}

TEST(Rules, ConfidenceIsHalfOnAThresholdAndOneFarFromIt) {
  const LabelProposal far = ProposeOne(MakeSynthetic(30, {0.0f, 1.2f}, 1, 0));
  EXPECT_EQ(far.symbol, "walk");
  EXPECT_FLOAT_EQ(far.confidence, 1.0f);
  EXPECT_NEAR(far.measures.speed, 1.2f, 1e-4f);
  EXPECT_NEAR(far.measures.direction_degrees, 0.0f, 1e-3f);
  // Travel at 44° to the facing: a walk, barely.
  const float r = 1.0f;
  const float a = 44.0f * 3.14159265f / 180.0f;
  const LabelProposal edge =
      ProposeOne(MakeSynthetic(30, {r * std::sin(a), r * std::cos(a)}, 1, 0));
  EXPECT_EQ(edge.symbol, "walk");
  EXPECT_GE(edge.confidence, 0.5f);
  EXPECT_LT(edge.confidence, 0.55f);
  for (const LabelProposal& p : {far, edge}) {
    EXPECT_GE(p.confidence, 0.0f);
    EXPECT_LE(p.confidence, 1.0f);
  }
}

TEST(Rules, RangesOutsideTheTakeAreSkipped) {
  const Synthetic s = MakeSynthetic(10, {0.0f, 1.0f}, 1, 0);
  const std::vector<ClipRange> ranges = {{0, 5}, {5, 11}, {7, 7}, {5, 10}};
  const auto proposals = ProposeLabels(s.track, s.contacts, ranges);
  ASSERT_EQ(proposals.size(), 2u);
  EXPECT_EQ(proposals[0].range, (ClipRange{0, 5}));
  EXPECT_EQ(proposals[1].range, (ClipRange{5, 10}));
}

// Walking backwards is walk-back in either reference; a forward walk is named by the body's
// facing (always walk) or, with kCaptureZ, by its heading: along ±Z a walk, towards ±X
// walk-left/right. The old capture-z rule named every walk away from +Z walk-back, so a take
// walking back and forth had half its forward walks called walk-back.
TEST(Rules, WalkBackIsBackwardsWhateverTheHeading) {
  RuleOptions capture;
  capture.reference = DirectionReference::kCaptureZ;
  const Synthetic returning = MakeSynthetic(30, {0.0f, -1.2f}, 1, 0, {0.0f, -1.0f});
  EXPECT_EQ(ProposeOne(returning).symbol, "walk");
  EXPECT_EQ(ProposeOne(returning, capture).symbol, "walk");
  const Synthetic backwards = MakeSynthetic(30, {0.0f, -1.0f}, 1, 0, {0.0f, 1.0f});
  EXPECT_EQ(ProposeOne(backwards).symbol, "walk-back");
  EXPECT_EQ(ProposeOne(backwards, capture).symbol, "walk-back");
  const Synthetic backwards_facing_x = MakeSynthetic(30, {-1.0f, 0.0f}, 1, 0, {1.0f, 0.0f});
  EXPECT_EQ(ProposeOne(backwards_facing_x, capture).symbol, "walk-back");
  // Forward towards +X (the left of a body facing +Z): a walk by the facing, walk-left in the
  // capture frame; towards -X walk-right.
  const Synthetic towards_x = MakeSynthetic(30, {1.2f, 0.0f}, 1, 0, {1.0f, 0.0f});
  EXPECT_EQ(ProposeOne(towards_x).symbol, "walk");
  EXPECT_EQ(ProposeOne(towards_x, capture).symbol, "walk-left");
  EXPECT_EQ(ProposeOne(MakeSynthetic(30, {-1.2f, 0.0f}, 1, 0, {-1.0f, 0.0f}), capture).symbol,
            "walk-right");
  // A side step facing +Z towards +X is walk-left in both.
  EXPECT_EQ(ProposeOne(MakeSynthetic(30, {1.0f, 0.0f}, 1, 0), capture).symbol, "walk-left");
}

// Body size: speeds are compared as froude_speed = v / sqrt(g L).
TEST(Rules, SpeedsAreNormalisedByLegLength) {
  // 1.7 m/s without flight: a walk for an adult's 0.9 m legs (Fr 0.33), a run for a child's
  // 0.5 m legs (Fr 0.59).
  Synthetic adult = MakeSynthetic(30, {0.0f, 1.7f}, 1, 0);
  adult.track.leg_length = 0.9f;
  Synthetic child = adult;
  child.track.leg_length = 0.5f;
  EXPECT_EQ(ProposeOne(adult).symbol, "walk");
  EXPECT_EQ(ProposeOne(child).symbol, "run");
  EXPECT_NEAR(ProposeOne(child).measures.froude_speed, 1.7f / std::sqrt(9.81f * 0.5f), 1e-4f);
  // The same motion on a body `scale` times the size, dynamically similar (lengths × scale,
  // time × sqrt(scale)): the same label and confidence for every branch.
  const std::vector<std::pair<glm::vec2, uint8_t>> motions = {
      {{0.0f, 0.1f}, 1}, {{0.0f, 1.3f}, 1}, {{0.0f, -1.0f}, 1}, {{1.0f, 0.1f}, 1},
      {{0.0f, 2.0f}, 0}, {{0.0f, 2.3f}, 1}, {{0.0f, 3.0f}, 0},  {{0.0f, 5.0f}, 0}};
  for (const auto& [velocity, contact] : motions) {
    Synthetic base = MakeSynthetic(30, velocity, contact, 0);
    base.track.leg_length = 0.86f;
    const LabelProposal expected = ProposeOne(base);
    for (const float scale : {0.55f, 1.3f, 2.0f}) {
      Synthetic scaled = base;
      for (glm::vec2& p : scaled.track.pelvis) p *= scale;
      scaled.track.leg_length *= scale;
      scaled.track.frame_time *= std::sqrt(scale);
      const LabelProposal got = ProposeOne(scaled);
      EXPECT_EQ(got.symbol, expected.symbol) << velocity.y << " m/s at scale " << scale;
      EXPECT_NEAR(got.confidence, expected.confidence, 1e-4f) << velocity.y << " " << scale;
      EXPECT_NEAR(got.measures.froude_speed, expected.measures.froude_speed, 1e-4f);
    }
  }
}

// Measures of one run-like clip at `speed` m/s with flight, for the reference leg length.
ClipMeasures RunLikeClip(float speed, uint32_t first) {
  ClipMeasures m;
  m.range = {first, first + 10};
  m.speed = speed;
  m.leg_length = kReferenceLegLength;
  m.froude_speed = speed / std::sqrt(kGravity * kReferenceLegLength);
  m.flight_fraction = m.stride_flight_fraction = 0.3f;
  return m;
}

std::vector<ClipMeasures> RunLikeSession(std::initializer_list<float> speeds, float jitter) {
  std::vector<ClipMeasures> clips;
  uint32_t i = 0;
  for (const float speed : speeds) {
    for (const float d : {-jitter, 0.0f, jitter, 0.5f * jitter}) {
      clips.push_back(RunLikeClip(speed + d, 10 * i++));
    }
  }
  return clips;
}

TEST(SessionGaits, SplitInTwoIsOtsusCut) {
  const std::vector<float> values = {1.0f, 1.1f, 0.9f, 3.0f, 3.1f, 2.9f, 3.0f};
  const TwoGroupSplit split = SplitInTwo(values);
  EXPECT_EQ(split.low, 3u);
  EXPECT_EQ(split.high, 4u);
  EXPECT_NEAR(split.threshold, 2.0f, 1e-5f);  // midway between 1.1 and 2.9
  EXPECT_NEAR(split.low_mean, 1.0f, 1e-5f);
  EXPECT_NEAR(split.high_mean, 3.0f, 1e-5f);
  EXPECT_NEAR(split.gap, 2.0f, 1e-5f);
  EXPECT_EQ(SplitInTwo(std::vector<float>{2.0f, 2.0f, 2.0f}).gap, 0.0f);
  EXPECT_EQ(SplitInTwo(std::vector<float>{1.0f}).gap, 0.0f);
}

// A dash is a run that is fast for the session: the same 3.3 m/s clip dashes beside 2.5 m/s
// runs and runs beside 4.5 m/s dashes.
TEST(SessionGaits, TheSessionSplitsRunsFromDashes) {
  const auto symbol_of = [](const std::vector<ClipMeasures>& session, float speed) {
    const std::vector<LabelProposal> labels = LabelSession(session);
    for (size_t i = 0; i < session.size(); ++i) {
      if (std::abs(session[i].speed - speed) < 1e-4f) return labels[i].symbol;
    }
    return std::string("(not found)");
  };
  const std::vector<ClipMeasures> slow = RunLikeSession({2.5f, 3.3f}, 0.08f);
  const SessionGaits gaits = AnalyseSessionGaits(slow);
  EXPECT_EQ(gaits.run_groups, RunGroups::kSplit);
  EXPECT_EQ(gaits.run_like, 8u);
  EXPECT_EQ(symbol_of(slow, 2.5f), "run");
  EXPECT_EQ(symbol_of(slow, 3.3f), "dash");
  const std::vector<ClipMeasures> fast = RunLikeSession({3.3f, 4.5f}, 0.08f);
  EXPECT_EQ(AnalyseSessionGaits(fast).run_groups, RunGroups::kSplit);
  EXPECT_EQ(symbol_of(fast, 3.3f), "run");
  EXPECT_EQ(symbol_of(fast, 4.5f), "dash");
  for (const LabelProposal& p : LabelSession(slow)) {
    EXPECT_GE(p.confidence, 0.5f);
    EXPECT_LE(p.confidence, 1.0f);
  }
  // Log speeds: the split does not move when every body (and speed) is scaled.
  std::vector<ClipMeasures> scaled = slow;
  for (ClipMeasures& m : scaled) m.froude_speed *= 1.7f;
  const std::vector<LabelProposal> a = LabelSession(slow), b = LabelSession(scaled);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].symbol, b[i].symbol) << i;
  // Walks and idle clips of the session take no part in the run/dash split.
  std::vector<ClipMeasures> with_walks = slow;
  for (uint32_t i = 0; i < 6; ++i) {
    ClipMeasures walk = RunLikeClip(1.2f + 0.05f * static_cast<float>(i), 500 + 10 * i);
    walk.flight_fraction = walk.stride_flight_fraction = 0.0f;
    with_walks.push_back(walk);
  }
  EXPECT_EQ(AnalyseSessionGaits(with_walks).run_like, 8u);
  EXPECT_EQ(symbol_of(with_walks, 3.3f), "dash");
  EXPECT_EQ(symbol_of(with_walks, 1.2f), "walk");
}

// One group of run-like clips: clearly slow is run, clearly fast dash, in between the rules say
// they cannot tell, with a confidence below 0.5.
TEST(SessionGaits, OneGroupBetweenTheBandsIsUndecided) {
  const std::vector<ClipMeasures> middle = RunLikeSession({2.9f}, 0.08f);
  EXPECT_EQ(AnalyseSessionGaits(middle).run_groups, RunGroups::kUndecided);
  for (const LabelProposal& p : LabelSession(middle)) {
    EXPECT_EQ(p.symbol, "run/dash?");
    EXPECT_TRUE(IsUndecidedLabel(p.symbol));
    EXPECT_EQ(LabelCandidates(p.symbol), (std::vector<std::string>{"run", "dash"}));
    EXPECT_LT(p.confidence, 0.5f);
    EXPECT_FLOAT_EQ(p.confidence, RuleOptions{}.undecided_confidence);
  }
  EXPECT_EQ(AnalyseSessionGaits(RunLikeSession({2.0f}, 0.08f)).run_groups, RunGroups::kAllRun);
  EXPECT_EQ(LabelSession(RunLikeSession({2.0f}, 0.08f)).front().symbol, "run");
  EXPECT_EQ(AnalyseSessionGaits(RunLikeSession({4.6f}, 0.08f)).run_groups, RunGroups::kAllDash);
  EXPECT_EQ(LabelSession(RunLikeSession({4.6f}, 0.08f)).front().symbol, "dash");
  // Two groups too small to trust (fewer than min_group_clips each) are one group, and so are
  // two groups whose speeds differ by less than min_speed_ratio.
  std::vector<ClipMeasures> few = {RunLikeClip(2.6f, 0), RunLikeClip(2.65f, 10),
                                   RunLikeClip(3.2f, 20), RunLikeClip(3.25f, 30)};
  EXPECT_EQ(AnalyseSessionGaits(few).run_groups, RunGroups::kUndecided);
  RuleOptions pairs;
  pairs.min_group_clips = 2;
  EXPECT_EQ(AnalyseSessionGaits(few, pairs).run_groups, RunGroups::kSplit);
  EXPECT_EQ(AnalyseSessionGaits(RunLikeSession({2.8f, 3.1f}, 0.02f)).run_groups,
            RunGroups::kUndecided);
  // A run whose first three strides accelerate is one gait: the slow group is under
  // min_group_fraction of the clips.
  std::vector<ClipMeasures> accelerating = RunLikeSession({2.2f, 2.2f, 2.2f, 2.2f}, 0.05f);
  for (const float speed : {1.2f, 1.3f, 1.4f}) {
    accelerating.push_back(RunLikeClip(speed, static_cast<uint32_t>(1000 * speed)));
  }
  EXPECT_EQ(AnalyseSessionGaits(accelerating).run_groups, RunGroups::kAllRun);
  EXPECT_EQ(AnalyseSessionGaits(std::vector<ClipMeasures>{}).run_groups, RunGroups::kNone);
}

// "dataset-1_walk-back_happy_001" → "walk-back".
std::string ContentOf(const std::filesystem::path& file) {
  const std::string stem = file.stem().string();
  const size_t a = stem.find('_'), b = stem.find('_', a + 1);
  return stem.substr(a + 1, b - a - 1);
}

const std::vector<std::string> kClasses = {"walk", "walk-back", "walk-left", "walk-right",
                                           "run",  "dash",      "idle"};

struct Confusion {
  std::map<std::string, std::map<std::string, int>> counts;  // content → rule label → clips
  int clips = 0, correct = 0, files = 0;
  double Accuracy() const { return clips ? static_cast<double>(correct) / clips : 0.0; }
  double Recall(const std::string& content) const {
    int n = 0;
    const auto it = counts.find(content);
    if (it == counts.end()) return 0.0;
    for (const auto& [label, count] : it->second) n += count;
    return n ? static_cast<double>(it->second.count(content) ? it->second.at(content) : 0) / n
             : 0.0;
  }
  void Print(const char* title) const {
    std::printf("%s: rows file content, columns rule label (half cycles of %d files)\n%-11s", title,
                files, "");
    for (const auto& c : kClasses) std::printf("%11s", c.c_str());
    std::printf("\n");
    for (const auto& row : kClasses) {
      if (row == "idle") continue;
      std::printf("%-11s", row.c_str());
      for (const auto& col : kClasses) {
        const auto it = counts.find(row);
        const int n = it != counts.end() && it->second.count(col) ? it->second.at(col) : 0;
        std::printf("%11d", n);
      }
      std::printf("\n");
    }
    std::printf("accuracy %d / %d = %.3f\n", correct, clips, Accuracy());
  }
};

// "dataset-1_walk-back_happy_001" → "happy".
std::string StyleOf(const std::filesystem::path& file) {
  const std::string stem = file.stem().string();
  const size_t a = stem.find('_'), b = stem.find('_', a + 1), c = stem.find('_', b + 1);
  return stem.substr(b + 1, c - b - 1);
}

// Every Bandai Namco locomotion file → half cycles → rule labels, against the file's content.
// A style's files are one capture session (LabelSession over all their half cycles).
Confusion BandaiConfusion(const RuleOptions& options) {
  Confusion confusion;
  struct SessionClips {
    std::vector<ClipMeasures> measures;
    std::vector<std::string> contents, files;
  };
  std::map<std::string, SessionClips> sessions;
  for (const auto& file : test::SampleBvhFiles()) {
    if (file.parent_path().filename() != "bandai1") continue;
    const std::string content = ContentOf(file);
    if (std::find(kClasses.begin(), kClasses.end() - 1, content) == kClasses.end() - 1) continue;
    auto take = test::LoadTake(file);
    EXPECT_TRUE(take.ok()) << file;
    if (!take.ok()) continue;
    auto feet = FindFootJoints(take->skeleton);
    auto contacts = feet.ok() ? DetectContacts(*take, *feet) : Result<Contacts>(feet.error());
    auto track = feet.ok() ? ComputeBodyTrack(*take, *feet) : Result<BodyTrack>(feet.error());
    EXPECT_TRUE(contacts.ok() && track.ok()) << file;
    if (!contacts.ok() || !track.ok()) continue;
    EXPECT_NEAR(track->leg_length, 0.80f, 0.05f) << file;  // Bandai's skeleton: 0.80 m legs
    std::vector<ClipRange> ranges;
    for (const HalfCycle& h : SegmentHalfCycles(*contacts, take->motion.frame_time())) {
      ranges.push_back(h.range);
    }
    SessionClips& session = sessions[StyleOf(file)];
    for (const ClipMeasures& m : MeasureClips(*track, *contacts, ranges)) {
      session.measures.push_back(m);
      session.contents.push_back(content);
      session.files.push_back(file.stem().string());
    }
    ++confusion.files;
  }
  for (const auto& [style, session] : sessions) {
    const std::vector<LabelProposal> labels = LabelSession(session.measures, options);
    for (size_t i = 0; i < labels.size(); ++i) {
      const LabelProposal& p = labels[i];
      ++confusion.counts[session.contents[i]][p.symbol];
      ++confusion.clips;
      confusion.correct += p.symbol == session.contents[i];
      EXPECT_GE(p.confidence, IsUndecidedLabel(p.symbol) ? 0.0f : 0.5f);
      EXPECT_LE(p.confidence, 1.0f);
      if (std::getenv("MOGRA_RULES_VERBOSE")) {
        const ClipMeasures& m = p.measures;
        std::printf(
            "%-40s [%4u,%4u) %-10s v %.2f Fr^0.5 %.2f flight %.2f dir %6.1f heading %6.1f "
            "conf %.2f\n",
            session.files[i].c_str(), p.range.first, p.range.end, p.symbol.c_str(), m.speed,
            m.froude_speed, m.flight_fraction, m.direction_degrees, m.heading_degrees,
            p.confidence);
      }
    }
  }
  return confusion;
}

// Bandai Namco's walk-left and walk-right are forward walks towards the capture volume's +X and
// -X (the pelvis faces the way it goes, within 25°), so only the capture-frame reference can
// name them; with the body's facing they are walks, as the paper's root frame would have it.
TEST(Rules, BandaiLocomotionAccuracyInTheCaptureFrame) {
  RuleOptions options;
  options.reference = DirectionReference::kCaptureZ;
  const Confusion c = BandaiConfusion(options);
  if (c.files == 0) GTEST_SKIP() << "no Bandai Namco files under " << test::SamplesDir();
  c.Print("capture frame (+Z forward)");
  EXPECT_EQ(c.files, 105);
  // Measured 979 / 995 = 0.984 of half cycles (0.956 with the fixed m/s thresholds before
  // the session split). Walks are perfect; 10 runs without flight at 1.5-1.9 m/s (sad, tired)
  // are called walk, 5 dashes of styles whose dash is barely faster than its run (active,
  // chimpira, masculinity, musical) run, and the one run of "normal", a style without dashes,
  // is undecided (run/dash?). 0.96 leaves room for rounding changes, not for a regression.
  EXPECT_GE(c.Accuracy(), 0.96);
  for (const char* content : {"walk", "walk-back", "walk-left", "walk-right"}) {
    EXPECT_GE(c.Recall(content), 0.98) << content;
  }
  EXPECT_GE(c.Recall("run"), 0.88);   // measured 0.904 (0.678 before)
  EXPECT_GE(c.Recall("dash"), 0.92);  // measured 0.950
}

TEST(Rules, BandaiLocomotionAccuracyInTheBodyFrame) {
  const Confusion c = BandaiConfusion(RuleOptions{});
  if (c.files == 0) GTEST_SKIP() << "no Bandai Namco files under " << test::SamplesDir();
  c.Print("body frame (facing forward)");
  // Walk, walk-back, run and dash do not depend on the reference; walk-left/right become walks
  // (measured 111 / 119 and 118 / 119; the others are half cycles at a bend of the path).
  EXPECT_GE(c.Recall("walk"), 0.95);
  EXPECT_GE(c.Recall("walk-back"), 0.95);
  for (const char* content : {"walk-left", "walk-right"}) {
    const auto& row = c.counts.at(content);
    int all = 0;
    for (const auto& [label, n] : row) all += n;
    EXPECT_GE(row.count("walk") ? row.at("walk") : 0, 0.9 * all) << content;
  }
}

}  // namespace
}  // namespace mogra
