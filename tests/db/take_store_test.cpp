// OpenEXR take store: round trip, frame-range reads, header attributes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "core/file_io.h"
#include "db/sha256.h"
#include "db/skeleton_json.h"
#include "db/take_store.h"
#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

Take TinyTake(int frames) {
  auto raw = ParseBvh(test::TinyBvh(frames), "tiny.bvh");
  EXPECT_TRUE(raw.ok()) << raw.error().message;
  auto takes = BuildTakes(*raw, "tiny");
  EXPECT_TRUE(takes.ok());
  return std::move(takes->front());
}

TakeEncoding FrameScanlines(int level = 1) {
  TakeEncoding encoding;
  encoding.layout = TakeLayout::kFrameScanlines;
  encoding.level = level;
  return encoding;
}

std::string WriteExr(const test::TempDir& dir, const Take& take, const TakeFileHeader& header) {
  auto encoded = EncodeTakeExr(take.skeleton, take.motion, header);
  EXPECT_TRUE(encoded.ok()) << encoded.error().message;
  const std::string path = (dir / "take.exr").string();
  EXPECT_TRUE(WriteFileAtomically(path, *encoded).ok());
  return path;
}

TEST(TakeStore, RoundTripIsBitExact) {
  test::TempDir dir;
  const Take take = TinyTake(50);
  const std::string json = SkeletonToJson(take.skeleton);
  const std::string path = WriteExr(dir, take, {take.motion.frame_time(), 0.01, "abc123", json});

  auto info = ReadTakeExrInfo(path);
  ASSERT_TRUE(info.ok()) << info.error().message;
  EXPECT_EQ(info->frames, 50u);
  EXPECT_DOUBLE_EQ(info->header.frame_time, take.motion.frame_time());
  EXPECT_DOUBLE_EQ(info->header.unit_scale, 0.01);
  EXPECT_EQ(info->header.source_sha256, "abc123");
  EXPECT_EQ(info->header.skeleton_json, json);
  ASSERT_EQ(info->channel_names.size(), take.skeleton.channel_count());
  EXPECT_NE(std::find(info->channel_names.begin(), info->channel_names.end(), "Hips.Xposition"),
            info->channel_names.end());
  EXPECT_NE(std::find(info->channel_names.begin(), info->channel_names.end(), "LeftFoot.Yrotation"),
            info->channel_names.end());

  std::vector<float> values;
  ASSERT_TRUE(ReadTakeExrFrames(path, take.skeleton, 0, 50, values).ok());
  ASSERT_EQ(values.size(), take.motion.values().size());
  EXPECT_EQ(Sha256Hex(values), Sha256Hex(take.motion.values()));
}

TEST(TakeStore, FrameRangeReadsExactlyThoseFrames) {
  test::TempDir dir;
  const Take take = TinyTake(100);
  const std::string path = WriteExr(dir, take, {take.motion.frame_time(), 0.01, "x", "{}"});
  // Ranges that start and end inside ZIP blocks (16 scanlines each).
  for (auto [first, end] :
       std::vector<std::pair<uint32_t, uint32_t>>{{0, 1}, {5, 37}, {16, 32}, {99, 100}, {3, 100}}) {
    std::vector<float> values;
    ASSERT_TRUE(ReadTakeExrFrames(path, take.skeleton, first, end, values).ok());
    ASSERT_EQ(values.size(), static_cast<size_t>(end - first) * take.skeleton.channel_count());
    for (uint32_t f = first; f < end; ++f) {
      for (uint32_t c = 0; c < take.skeleton.channel_count(); ++c) {
        ASSERT_EQ(values[(f - first) * take.skeleton.channel_count() + c], take.motion.at(f, c))
            << f << "," << c;
      }
    }
  }
}

TEST(TakeStore, RejectsRangesOutsideTheTake) {
  test::TempDir dir;
  const Take take = TinyTake(10);
  const std::string path = WriteExr(dir, take, {take.motion.frame_time(), 0.01, "x", "{}"});
  std::vector<float> values;
  const Status status = ReadTakeExrFrames(path, take.skeleton, 5, 11, values);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.error().message.find("outside the take's 10 frames"), std::string::npos)
      << status.error().message;
  EXPECT_FALSE(ReadTakeExrFrames(path, take.skeleton, 4, 4, values).ok());
}

TEST(TakeStore, LongJointNamesSurvive) {
  RawSkeleton raw;
  raw.joints.push_back({std::string(120, 'H'),
                        -1,
                        {0, 0, 0},
                        {ChannelType::kXposition, ChannelType::kZrotation},
                        {}});
  raw.joints.push_back(
      {"mixamorig:LeftUpLeg with a long name", 0, {0.1, -0.1, 0}, {ChannelType::kXrotation}, {}});
  auto skeleton = Skeleton::Build(raw);
  ASSERT_TRUE(skeleton.ok());
  const Motion motion(3, 3, 0.01, {1, 2, 3, 4, 5, 6, 7, 8, 9});
  auto encoded = EncodeTakeExr(*skeleton, motion, {0.01, 1.0, "x", "{}"});
  ASSERT_TRUE(encoded.ok()) << encoded.error().message;
  test::TempDir dir;
  const std::string path = (dir / "long.exr").string();
  ASSERT_TRUE(WriteFileAtomically(path, *encoded).ok());
  std::vector<float> values;
  ASSERT_TRUE(ReadTakeExrFrames(path, *skeleton, 0, 3, values).ok());
  EXPECT_EQ(values, (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
}

TEST(TakeStore, CorruptFileIsAnErrorNotACrash) {
  test::TempDir dir;
  const Take take = TinyTake(40);
  const std::string path = WriteExr(dir, take, {take.motion.frame_time(), 0.01, "x", "{}"});
  std::string bytes = test::ReadTextFile(path);
  for (size_t cut : {bytes.size() / 2, size_t{10}}) {
    test::WriteTextFile(path, bytes.substr(0, cut));
    std::vector<float> values;
    const Status status = ReadTakeExrFrames(path, take.skeleton, 0, 40, values);
    EXPECT_FALSE(status.ok()) << "cut at " << cut;
    if (!status.ok()) {
      EXPECT_NE(status.error().message.find(path), std::string::npos);
    }
  }
  test::WriteTextFile(path, "not an exr file at all");
  EXPECT_FALSE(ReadTakeExrInfo(path).ok());
}

// Layout 1's chunks are built by hand (db/take_exr_encode.cpp); Imf::InputFile must decode them
// bit-exactly at every level, including a last chunk shorter than 16 scanlines.
TEST(TakeStore, EveryZipLevelDecodesThroughImf) {
  test::TempDir dir;
  const Take take = TinyTake(37);
  for (int level : {0, 1, 6, 12}) {
    auto encoded =
        EncodeTakeExr(take.skeleton, take.motion, {take.motion.frame_time(), 0.01, "x", "{}"},
                      FrameScanlines(level));
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    const std::string path = (dir / ("level" + std::to_string(level) + ".exr")).string();
    ASSERT_TRUE(WriteFileAtomically(path, *encoded).ok());
    std::vector<float> values;
    ASSERT_TRUE(ReadTakeExrFrames(path, take.skeleton, 0, 37, values).ok()) << level;
    EXPECT_EQ(Sha256Hex(values), Sha256Hex(take.motion.values())) << "level " << level;
  }
}

// Random bit patterns do not deflate: layout 1 stores those chunks raw, which readers tell by
// size.
TEST(TakeStore, IncompressibleChunksAreStoredRaw) {
  RawSkeleton raw;
  raw.joints.push_back({"Hips",
                        -1,
                        {0, 0, 0},
                        {ChannelType::kXposition, ChannelType::kYposition, ChannelType::kZposition,
                         ChannelType::kZrotation, ChannelType::kXrotation, ChannelType::kYrotation},
                        {}});
  auto skeleton = Skeleton::Build(raw);
  ASSERT_TRUE(skeleton.ok());
  const uint32_t frames = 50;
  std::vector<float> values(frames * 6);
  uint32_t state = 12345;
  for (float& v : values) {
    do {
      state = state * 1664525u + 1013904223u;
      std::memcpy(&v, &state, sizeof v);
    } while (!std::isfinite(v));
  }
  const Motion motion(frames, 6, 0.01, values);
  auto encoded = EncodeTakeExr(*skeleton, motion, {0.01, 1.0, "x", "{}"}, FrameScanlines());
  ASSERT_TRUE(encoded.ok()) << encoded.error().message;
  EXPECT_GT(encoded->size(), values.size() * sizeof(float));  // nothing was compressed
  test::TempDir dir;
  const std::string path = (dir / "noise.exr").string();
  ASSERT_TRUE(WriteFileAtomically(path, *encoded).ok());
  std::vector<float> back;
  ASSERT_TRUE(ReadTakeExrFrames(path, *skeleton, 0, frames, back).ok());
  EXPECT_EQ(std::memcmp(back.data(), values.data(), values.size() * sizeof(float)), 0);
}

TEST(TakeStore, ZipLevelOutsideTheRangeIsAnError) {
  const Take take = TinyTake(5);
  for (int level : {-1, 13}) {
    for (TakeLayout layout : {TakeLayout::kFrameScanlines, TakeLayout::kChannelChunks}) {
      TakeEncoding encoding;
      encoding.layout = layout;
      encoding.level = level;
      auto encoded = EncodeTakeExr(take.skeleton, take.motion,
                                   {take.motion.frame_time(), 0.01, "x", "{}"}, encoding);
      ASSERT_FALSE(encoded.ok());
      EXPECT_NE(encoded.error().message.find("level " + std::to_string(level) + " is outside 0-12"),
                std::string::npos)
          << encoded.error().message;
    }
  }
}

TEST(SkeletonJson, RoundTripIsExact) {
  const Take take = TinyTake(2);
  auto back = SkeletonFromJson(SkeletonToJson(take.skeleton));
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->joint_count(), take.skeleton.joint_count());
  for (uint32_t j = 0; j < back->joint_count(); ++j) {
    EXPECT_EQ(back->name(j), take.skeleton.name(j));
    EXPECT_EQ(back->parent(j), take.skeleton.parent(j));
    EXPECT_EQ(back->offset(j), take.skeleton.offset(j));
    EXPECT_TRUE(std::equal(back->channel_types(j).begin(), back->channel_types(j).end(),
                           take.skeleton.channel_types(j).begin(),
                           take.skeleton.channel_types(j).end()));
  }
  ASSERT_EQ(back->end_sites().size(), take.skeleton.end_sites().size());
  EXPECT_FALSE(SkeletonFromJson("{\"joints\": [").ok());
}

}  // namespace
}  // namespace mogra
