// Segmenters: half cycles of real walks (alternating feet, plausible lengths, sorted, disjoint,
// inside the take) and the speed segmenter's cover of every sample take, plus hand-made signals
// with known answers.
#include "annotate/segment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tests/support/sample_takes.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

std::string ContentOf(const std::filesystem::path& file) {
  const std::string stem = file.stem().string();
  const size_t a = stem.find('_'), b = stem.find('_', a + 1);
  return a == std::string::npos ? std::string() : stem.substr(a + 1, b - a - 1);
}

// Contacts given as intervals on a take of `frames` frames.
Contacts MakeContacts(uint32_t frames, std::vector<ClipRange> left, std::vector<ClipRange> right) {
  Contacts c;
  c.left.in_contact.assign(frames, 0);
  c.right.in_contact.assign(frames, 0);
  for (const auto& r : left)
    std::fill(c.left.in_contact.begin() + r.first, c.left.in_contact.begin() + r.end, 1);
  for (const auto& r : right)
    std::fill(c.right.in_contact.begin() + r.first, c.right.in_contact.begin() + r.end, 1);
  c.left.intervals = std::move(left);
  c.right.intervals = std::move(right);
  return c;
}

TEST(HalfCycles, FromStrikeToTheOtherFootsStrike) {
  // 30 fps: right planted from frame 0 (no strike), left strikes at 10 and 44, right at 27 and
  // 61; then both stand from 90 to the end, two seconds after the last strike.
  const Contacts c =
      MakeContacts(200, {{10, 28}, {44, 61}, {90, 200}}, {{0, 11}, {27, 45}, {61, 200}});
  const auto cycles = SegmentHalfCycles(c, 1.0 / 30.0);
  ASSERT_EQ(cycles.size(), 4u);
  EXPECT_EQ(cycles[0].range, (ClipRange{10, 27}));
  EXPECT_EQ(cycles[0].lead, Foot::kLeft);
  EXPECT_EQ(cycles[1].range, (ClipRange{27, 44}));
  EXPECT_EQ(cycles[1].lead, Foot::kRight);
  EXPECT_EQ(cycles[2].range, (ClipRange{44, 61}));
  EXPECT_EQ(cycles[3].range, (ClipRange{61, 90}));  // the closing step, 0.97 s
  // A stricter maximum drops it.
  HalfCycleOptions strict;
  strict.max_seconds = 0.8;
  EXPECT_EQ(SegmentHalfCycles(c, 1.0 / 30.0, strict).size(), 3u);
}

TEST(HalfCycles, SameFootTwiceIsNoHalfCycle) {
  const Contacts c = MakeContacts(100, {{10, 20}, {30, 40}}, {{50, 60}});
  const auto cycles = SegmentHalfCycles(c, 1.0 / 30.0);
  ASSERT_EQ(cycles.size(), 1u);
  EXPECT_EQ(cycles[0].range, (ClipRange{30, 50}));
}

TEST(HalfCycles, RealWalksAlternateAndLastHalfASecond) {
  int files = 0;
  std::vector<double> seconds;
  for (const auto& file : test::SampleBvhFiles()) {
    if (file.parent_path().filename() != "bandai1" || ContentOf(file) != "walk") continue;
    auto take = test::LoadTake(file);
    ASSERT_TRUE(take.ok()) << take.error().message;
    auto feet = FindFootJoints(take->skeleton);
    ASSERT_TRUE(feet.ok());
    auto contacts = DetectContacts(*take, *feet);
    ASSERT_TRUE(contacts.ok());
    const double dt = take->motion.frame_time();
    const auto cycles = SegmentHalfCycles(*contacts, dt);
    EXPECT_FALSE(cycles.empty()) << file;
    for (size_t i = 0; i < cycles.size(); ++i) {
      const ClipRange r = cycles[i].range;
      EXPECT_LT(r.first, r.end) << file;
      EXPECT_LE(r.end, take->motion.frame_count()) << file;
      // The lead foot's contact starts exactly at the clip's first frame.
      const auto& lead = cycles[i].lead == Foot::kLeft ? contacts->left : contacts->right;
      EXPECT_TRUE(lead.in_contact[r.first] && (r.first == 0 || !lead.in_contact[r.first - 1]));
      if (i > 0) {
        EXPECT_LE(cycles[i - 1].range.end, r.first) << file << ": sorted, disjoint";
        if (cycles[i - 1].range.end == r.first) {
          EXPECT_NE(cycles[i - 1].lead, cycles[i].lead) << file << " at " << r.first;
        }
      }
      seconds.push_back(r.frames() * dt);
    }
    ++files;
  }
  if (files == 0) GTEST_SKIP() << "no Bandai Namco walks under " << test::SamplesDir();
  std::sort(seconds.begin(), seconds.end());
  const double median = seconds[seconds.size() / 2];
  std::printf("%zu walk half cycles in %d files: min %.3f s, median %.3f s, max %.3f s\n",
              seconds.size(), files, seconds.front(), median, seconds.back());
  EXPECT_GE(median, 0.4);
  EXPECT_LE(median, 0.8);
  // Nearly all between 0.35 and 0.9 s (slow styles walk slower than 0.8 s per step).
  const auto inside =
      std::count_if(seconds.begin(), seconds.end(), [](double s) { return s >= 0.35 && s <= 0.9; });
  EXPECT_GE(inside, static_cast<long>(0.95 * seconds.size()));
}

TEST(SpeedSegmenter, CutsAtThePausesOfAKnownSignal) {
  // 30 fps, 6 s: three gestures separated by pauses at 2 s and 4 s (frames 60 and 120).
  std::vector<float> speed(180);
  for (size_t f = 0; f < speed.size(); ++f) {
    speed[f] = static_cast<float>(std::abs(std::sin(f * 3.14159265 / 60.0)));
  }
  auto clips = SegmentSpeedSignal(speed, 1.0 / 30.0);
  ASSERT_TRUE(clips.ok()) << clips.error().message;
  ASSERT_EQ(clips->size(), 3u);
  EXPECT_EQ((*clips)[0], (ClipRange{0, 60}));
  EXPECT_EQ((*clips)[1], (ClipRange{60, 120}));
  EXPECT_EQ((*clips)[2], (ClipRange{120, 180}));
  // A maximum of 1.5 s forces more cuts; every clip stays between min and max.
  SpeedSegmentOptions short_clips;
  short_clips.max_seconds = 1.5;
  clips = SegmentSpeedSignal(speed, 1.0 / 30.0, short_clips);
  ASSERT_TRUE(clips.ok());
  for (const ClipRange& c : *clips) {
    EXPECT_GE(c.frames(), 15u);
    EXPECT_LE(c.frames(), 45u);
  }
  SpeedSegmentOptions bad;
  bad.max_seconds = 0.7;  // less than twice the minimum
  EXPECT_FALSE(SegmentSpeedSignal(speed, 1.0 / 30.0, bad).ok());
}

TEST(SpeedSegmenter, CoversEverySampleTakeWithinTheLengthLimits) {
  const auto files = test::SampleBvhFiles();
  if (files.empty()) GTEST_SKIP() << "no sample corpus at " << test::SamplesDir();
  const SpeedSegmentOptions options;
  size_t clips_total = 0;
  for (const auto& file : files) {
    auto take = test::LoadTake(file);
    ASSERT_TRUE(take.ok()) << take.error().message;
    auto feet = FindFootJoints(take->skeleton);
    ASSERT_TRUE(feet.ok());
    auto clips = SegmentBySpeed(*take, *feet, options);
    ASSERT_TRUE(clips.ok()) << clips.error().message;
    ASSERT_FALSE(clips->empty()) << file;
    const double dt = take->motion.frame_time();
    const uint32_t frames = take->motion.frame_count();
    EXPECT_EQ(clips->front().first, 0u) << file;
    EXPECT_EQ(clips->back().end, frames) << file;
    for (size_t i = 0; i < clips->size(); ++i) {
      const ClipRange c = (*clips)[i];
      if (i > 0) {
        EXPECT_EQ((*clips)[i - 1].end, c.first) << file;
      }
      EXPECT_LE(c.frames() * dt, options.max_seconds + dt) << file;
      if (frames * dt >= options.min_seconds) {
        EXPECT_GE(c.frames() * dt, options.min_seconds - dt) << file;
      }
    }
    clips_total += clips->size();
  }
  std::printf("%zu clips from %zu takes\n", clips_total, files.size());
  EXPECT_GT(clips_total, files.size());  // some takes are cut at all
}

}  // namespace
}  // namespace mogra
