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

Synthetic MakeSynthetic(uint32_t frames, glm::vec2 velocity, uint8_t left, uint8_t right) {
  Synthetic s;
  s.track.frame_time = 1.0 / 30.0;
  for (uint32_t f = 0; f < frames; ++f) {
    s.track.pelvis.push_back(velocity * static_cast<float>(f * s.track.frame_time));
    s.track.facing.push_back({0.0f, 1.0f});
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
  // Flight (no foot down) makes a run; speed above dash_speed a dash.
  EXPECT_EQ(ProposeOne(MakeSynthetic(30, {0.0f, 2.0f}, 0, 0)).symbol, "run");
  EXPECT_EQ(ProposeOne(MakeSynthetic(30, {0.0f, 5.0f}, 0, 0)).symbol, "dash");
  // Fast with a foot always down (a 30 fps capture that missed the flight) is still a run.
  EXPECT_EQ(ProposeOne(MakeSynthetic(30, {0.0f, 2.3f}, 1, 0)).symbol, "run");
  // Thresholds are overridable.
  RuleOptions strict;
  strict.idle_speed = 2.0f;
  EXPECT_EQ(ProposeOne(MakeSynthetic(30, {0.0f, 1.3f}, 1, 0), strict).symbol, "idle");
}

TEST(Rules, ConfidenceIsHalfOnAThresholdAndOneFarFromIt) {
  const LabelProposal far = ProposeOne(MakeSynthetic(30, {0.0f, 1.2f}, 1, 0));
  EXPECT_EQ(far.symbol, "walk");
  EXPECT_FLOAT_EQ(far.confidence, 1.0f);
  EXPECT_NEAR(far.speed, 1.2f, 1e-4f);
  EXPECT_NEAR(far.direction_degrees, 0.0f, 1e-3f);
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

// Every Bandai Namco locomotion file → half cycles → rule labels, against the file's content.
Confusion BandaiConfusion(const RuleOptions& options) {
  Confusion confusion;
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
    std::vector<ClipRange> ranges;
    for (const HalfCycle& h : SegmentHalfCycles(*contacts, take->motion.frame_time())) {
      ranges.push_back(h.range);
    }
    for (const LabelProposal& p : ProposeLabels(*track, *contacts, ranges, options)) {
      ++confusion.counts[content][p.symbol];
      ++confusion.clips;
      confusion.correct += p.symbol == content;
      EXPECT_GE(p.confidence, 0.5f);
      EXPECT_LE(p.confidence, 1.0f);
      if (std::getenv("MOGRA_RULES_VERBOSE")) {
        std::printf("%-40s [%4u,%4u) %-10s v %.2f flight %.2f dir %6.1f turn %6.1f conf %.2f\n",
                    file.stem().c_str(), p.range.first, p.range.end, p.symbol.c_str(), p.speed,
                    p.flight_fraction, p.direction_degrees, p.turn_degrees_per_second,
                    p.confidence);
      }
    }
    ++confusion.files;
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
  // Measured 951 / 995 = 0.956 of half cycles. The walks are all but perfect (walk 347 / 349,
  // the rest run); the loss is run versus dash: 28 of 115 run half cycles are called dash and
  // 5 of 101 dashes run, because the styles overlap in speed (RuleOptions::dash_speed), and 9
  // runs without flight at 1.5-1.9 m/s (sad, tired) are called walk. 0.93 leaves room for
  // rounding changes without letting a real regression through.
  EXPECT_GE(c.Accuracy(), 0.93);
  for (const char* content : {"walk", "walk-back", "walk-left", "walk-right"}) {
    EXPECT_GE(c.Recall(content), 0.95) << content;
  }
  EXPECT_GE(c.Recall("run"), 0.6);   // measured 0.678: the hard class
  EXPECT_GE(c.Recall("dash"), 0.9);  // measured 0.950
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
