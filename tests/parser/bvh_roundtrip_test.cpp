// ParseBvh → BuildTakes → WriteBvh (in the take's own file units) → ParseBvh gives back the
// original file: same hierarchy and channel layout, offsets and channel values within 1e-4 of
// the original file units, same frame count and frame time.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "importers/bvh_writer.h"
#include "tests/parser/bvh_test_util.h"
#include "tests/support/test_support.h"

namespace mogra::parser_test {
namespace {

constexpr double kTolerance = 1e-4;

void ExpectNearVector(const glm::dvec3& actual, const glm::dvec3& expected,
                      const std::string& what) {
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(actual[k], expected[k], kTolerance) << what << " axis " << k;
  }
}

// Skeleton `index` of `original` against the single skeleton of `again`.
void ExpectSameTake(const RawBvh& original, size_t index, const RawBvh& again) {
  ASSERT_EQ(again.skeletons.size(), 1u);
  const auto& a = original.skeletons[index].joints;
  const auto& b = again.skeletons[0].joints;
  ASSERT_EQ(b.size(), a.size());
  uint32_t channels = 0;
  for (size_t j = 0; j < a.size(); ++j) {
    ASSERT_EQ(b[j].name, a[j].name) << "joint " << j;
    EXPECT_EQ(b[j].parent, a[j].parent) << a[j].name;
    EXPECT_EQ(b[j].channels, a[j].channels) << a[j].name;
    ExpectNearVector(b[j].offset, a[j].offset, a[j].name + " offset");
    ASSERT_EQ(b[j].end_sites.size(), a[j].end_sites.size()) << a[j].name;
    for (size_t e = 0; e < a[j].end_sites.size(); ++e) {
      ExpectNearVector(b[j].end_sites[e], a[j].end_sites[e], a[j].name + " end site");
    }
    channels += static_cast<uint32_t>(a[j].channels.size());
  }
  ASSERT_EQ(again.channel_count, channels);
  ASSERT_EQ(again.frame_count, original.frame_count);
  EXPECT_NEAR(again.frame_time, original.frame_time, 1e-9);
  // Every value; report the first difference and how many there are, not each one.
  const uint32_t first = original.first_column[index];
  size_t differences = 0;
  std::string first_difference;
  double worst = 0.0;
  for (uint32_t f = 0; f < original.frame_count; ++f) {
    for (uint32_t c = 0; c < channels; ++c) {
      const float want =
          original.values[static_cast<size_t>(f) * original.channel_count + first + c];
      const float got = again.values[static_cast<size_t>(f) * channels + c];
      const double error = std::abs(static_cast<double>(got) - want);
      worst = std::max(worst, error);
      if (error > kTolerance && differences++ == 0) {
        first_difference = "frame " + std::to_string(f + 1) + " column " + std::to_string(c) +
                           ": " + std::to_string(got) + " instead of " + std::to_string(want);
      }
    }
  }
  EXPECT_EQ(differences, 0u) << "first: " << first_difference << "; largest error " << worst;
}

// Builds the takes of `original`, writes each back in its own file units and compares.
void ExpectRoundTrip(const RawBvh& original, const std::string& stem,
                     const BvhImportOptions& options = {}) {
  auto takes = BuildTakes(original, stem, options);
  ASSERT_TRUE(takes.ok()) << takes.error().message;
  ASSERT_EQ(takes->size(), original.skeletons.size());
  for (size_t i = 0; i < takes->size(); ++i) {
    const Take& take = (*takes)[i];
    SCOPED_TRACE(take.name + " in " + take.units.unit);
    const std::string text = WriteBvh(take.skeleton, take.motion, take.units.metres_per_unit);
    auto again = ParseBvh(text, stem + "-rewritten.bvh");
    ASSERT_TRUE(again.ok()) << again.error().message;
    ExpectSameTake(original, i, *again);
  }
}

TEST(BvhRoundTrip, SampleFiles) {
  const auto files = test::SampleBvhFiles();
  if (files.empty()) GTEST_SKIP() << "no sample corpus at " << test::SamplesDir();
  std::map<std::string, int> per_unit;
  for (const auto& path : files) {
    SCOPED_TRACE(path.string());
    auto raw = ReadBvhFile(path.string());
    ASSERT_TRUE(raw.ok()) << raw.error().message;
    ExpectRoundTrip(*raw, path.stem().string());
    auto takes = BuildTakes(*raw, path.stem().string());
    ASSERT_TRUE(takes.ok());
    ++per_unit[(*takes)[0].units.unit];
    if (HasFailure()) break;  // one broken file is enough to read
  }
  int total = 0;
  for (const auto& [unit, count] : per_unit) total += count;
  EXPECT_EQ(total, static_cast<int>(files.size()));
}

TEST(BvhRoundTrip, TinyFileDetected) {
  auto raw = ParseBvh(test::TinyBvh(6), "tiny.bvh");
  ASSERT_TRUE(raw.ok()) << raw.error().message;
  ExpectRoundTrip(*raw, "tiny");
}

TEST(BvhRoundTrip, TinyFileWithScaleOverride) {
  auto raw = ParseBvh(test::TinyBvh(6), "tiny.bvh");
  ASSERT_TRUE(raw.ok()) << raw.error().message;
  BvhImportOptions options;
  options.metres_per_unit = 0.025;
  ExpectRoundTrip(*raw, "tiny", options);

  auto takes = BuildTakes(*raw, "tiny", options);
  ASSERT_TRUE(takes.ok());
  const Take& take = (*takes)[0];
  EXPECT_EQ(take.units.metres_per_unit, 0.025);
  EXPECT_EQ(take.units.unit, "custom");
  EXPECT_EQ(take.units.method, "set by --scale (0.025 m per unit)");
  // Written in metres, positions and offsets are the file's times 0.025; rotations unchanged.
  auto metres = ParseBvh(WriteBvh(take.skeleton, take.motion, 1.0), "metres.bvh");
  ASSERT_TRUE(metres.ok()) << metres.error().message;
  EXPECT_NEAR(metres->skeletons[0].joints[4].offset.y, -45 * 0.025, 1e-6);
  for (uint32_t f = 0; f < raw->frame_count; ++f) {
    for (uint32_t c = 0; c < raw->channel_count; ++c) {
      const size_t i = static_cast<size_t>(f) * raw->channel_count + c;
      const double scale = c < 3 ? 0.025 : 1.0;
      EXPECT_NEAR(metres->values[i], raw->values[i] * scale, 1e-6)
          << "frame " << f << " column " << c;
    }
  }
}

TEST(BvhRoundTrip, SeveralRootsOneFilePerTake) {
  const std::string text =
      "HIERARCHY\nROOT A\n{\nOFFSET 1 2 3\nCHANNELS 4 Yrotation Xposition Zposition Xrotation\n"
      "JOINT A1\n{\nOFFSET 0 30 0\nCHANNELS 2 Xrotation Yposition\nEnd Site\n{\nOFFSET 0 4 "
      "0\n}\n}\n"
      "JOINT A2\n{\nOFFSET 0 -40 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "End Site\n{\nOFFSET 0 -50 10\n}\n}\n}\n"
      "ROOT B\n{\nOFFSET 0 0 0\nCHANNELS 3 Zposition Xposition Yposition\n"
      "JOINT B1\n{\nOFFSET 5 0 0\nEnd Site\n{\nOFFSET 5 0 0\n}\n}\n}\n"
      "MOTION\nFrames: 3\nFrame Time: 0.0166667\n"
      "10 11.5 -12 13 14 15.25 16 -17 18 19 20 21\n"
      "-10 -11.5 12 -13 -14 -15.25 -16 17 -18 -19 -20 -21\n"
      "0.001 0.002 0.003 0.004 0.005 0.006 0.007 0.008 0.009 0.01 0.011 0.012\n";
  auto raw = ParseBvh(text, "two.bvh");
  ASSERT_TRUE(raw.ok()) << raw.error().message;
  ASSERT_EQ(raw->skeletons.size(), 2u);
  ExpectRoundTrip(*raw, "two");
  BvhImportOptions options;
  options.metres_per_unit = 0.3048;
  ExpectRoundTrip(*raw, "two", options);
}

// Bug: "OFFSET 0 1e39 0" parses (a finite double) but the take built in metres holds an
// infinite float offset, which WriteBvh writes as "inf" and ParseBvh then rejects.
TEST(BvhRoundTrip, OffsetBeyondFloatRange) {
  const std::string text =
      "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\nJOINT B\n{\nOFFSET 0 1e39 0\n"
      "End Site\n{\nOFFSET 0 1 0\n}\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n5\n";
  auto raw = ParseBvh(text, "huge.bvh");
  if (!raw.ok()) {
    EXPECT_EQ(raw.error().message.rfind("huge.bvh:8:10: ", 0), 0u) << raw.error().message;
    return;
  }
  BvhImportOptions options;
  options.metres_per_unit = 1.0;
  auto takes = BuildTakes(*raw, "huge", options);
  if (!takes.ok()) {
    EXPECT_NE(takes.error().message.find("'B'"), std::string::npos) << takes.error().message;
    return;
  }
  ExpectRoundTrip(*raw, "huge", options);
}

// Bug: "JOINT B{{" reads as the joint "B{" (the last brace opens the block), but WriteBvh writes
// it back as "JOINT B{" followed by "{", which reads as the joint "B" and a stray '{'.
TEST(BvhRoundTrip, JointNameEndingInBrace) {
  const std::string text =
      "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\nJOINT B{{\nOFFSET 0 1 0\n"
      "End Site\n{\nOFFSET 0 1 0\n}\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n5\n";
  auto raw = ParseBvh(text, "brace.bvh");
  if (!raw.ok()) {
    EXPECT_EQ(raw.error().message.rfind("brace.bvh:6:", 0), 0u) << raw.error().message;
    return;
  }
  ASSERT_EQ(raw->skeletons[0].joints.size(), 2u);
  EXPECT_EQ(raw->skeletons[0].joints[1].name, "B{");
  BvhImportOptions options;
  options.metres_per_unit = 0.01;
  ExpectRoundTrip(*raw, "brace", options);
}

TEST(BvhRoundTrip, TenThousandDeepChain) {
  auto raw = ParseBvh(DeepChainBvh(10000), "deep.bvh");
  ASSERT_TRUE(raw.ok()) << raw.error().message;
  BvhImportOptions options;
  options.metres_per_unit = 0.01;
  ExpectRoundTrip(*raw, "deep", options);
}

}  // namespace
}  // namespace mogra::parser_test
