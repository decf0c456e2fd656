// Layout 2 of the take store (channel chunks): the codec bit for bit, reads at chunk boundaries,
// reads that touch only their chunks, old files still readable, the file is an ordinary EXR, and
// corrupt files are errors.
#include <gtest/gtest.h>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDeepScanLineInputFile.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "core/file_io.h"
#include "db/sha256.h"
#include "db/skeleton_json.h"
#include "db/take_chunk_codec.h"
#include "db/take_precision.h"
#include "db/take_store.h"
#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

// Decimal text with 4 decimals, like CMU files: the decimal predictor's case.
Take SmoothTake(int frames) {
  auto raw = ParseBvh(test::TinyBvh(frames), "tiny.bvh");
  EXPECT_TRUE(raw.ok()) << raw.error().message;
  auto takes = BuildTakes(*raw, "tiny");
  EXPECT_TRUE(takes.ok());
  return std::move(takes->front());
}

std::string Write(const test::TempDir& dir, const std::string& name, const Take& take,
                  const TakeEncoding& encoding = {}) {
  auto encoded = EncodeTakeExr(
      take.skeleton, take.motion,
      {take.motion.frame_time(), take.units.metres_per_unit, "x", SkeletonToJson(take.skeleton)},
      encoding);
  EXPECT_TRUE(encoded.ok()) << encoded.error().message;
  const std::string path = (dir / name).string();
  EXPECT_TRUE(WriteFileAtomically(path, *encoded).ok());
  return path;
}

bool SameBits(std::span<const float> a, std::span<const float> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

// Every kind of value a channel can hold: NaN, infinities, -0, denormals, huge and tiny values,
// sign flips, constants, decimals at several scales.
TEST(ChunkCodec, EveryBitPatternRoundTrips) {
  const uint32_t frames = 300;
  const size_t columns = 9;
  std::vector<float> values(frames * columns);
  uint32_t state = 7;
  for (uint32_t f = 0; f < frames; ++f) {
    state = state * 1664525u + 1013904223u;
    float* row = &values[f * columns];
    std::memcpy(&row[0], &state, 4);  // any bits, NaN too
    row[1] = 12.5f;                   // constant
    row[2] = static_cast<float>(std::round(std::sin(f * 0.05) * 1e4) / 1e4 * 90.0);
    row[3] = f % 7 == 0 ? -0.0f : 0.0f;                                     // signed zeros
    row[4] = f % 3 == 0 ? std::numeric_limits<float>::infinity() : 1e-40f;  // denormal
    row[5] = static_cast<float>(static_cast<float>(std::round(f * 1.37 * 100) / 100) * 0.0254);
    row[6] = f % 2 ? 3e38f : -3e38f;
    row[7] = static_cast<float>(f) * 1e-7f;
    row[8] = static_cast<float>(std::round(std::cos(f * 0.01) * 1e6) / 1e6);
  }
  std::vector<ChannelCoding> coding(columns);
  coding[5].scale = 0.0254;
  ChunkCoder coder;
  std::string chunk;
  ASSERT_TRUE(coder.Encode(values.data(), columns, columns, frames, coding.data(), chunk).ok());
  std::vector<float> back(values.size());
  ASSERT_TRUE(
      coder.Decode(chunk.data(), chunk.size(), columns, frames, coding.data(), back.data(), columns)
          .ok());
  EXPECT_TRUE(SameBits(back, values));
  // A prefix of the chunk: exactly its first rows, in every mode above.
  for (uint32_t prefix : {1u, 2u, 3u, 150u, frames - 1}) {
    std::vector<float> head(size_t{prefix} * columns);
    ASSERT_TRUE(coder
                    .Decode(chunk.data(), chunk.size(), columns, frames, coding.data(), head.data(),
                            columns, prefix)
                    .ok());
    EXPECT_TRUE(SameBits(head, std::span<const float>(values).first(head.size()))) << prefix;
  }
  // One frame, and a single column inside a wider row (the stride).
  ASSERT_TRUE(coder.Encode(values.data(), columns, 1, 1, coding.data(), chunk).ok());
  float one = 0;
  ASSERT_TRUE(coder.Decode(chunk.data(), chunk.size(), 1, 1, coding.data(), &one, 1).ok());
  EXPECT_EQ(std::memcmp(&one, values.data(), 4), 0);
}

TEST(ChunkCodec, CorruptChunksAreErrors) {
  const Take take = SmoothTake(100);
  const size_t columns = take.skeleton.channel_count();
  std::vector<ChannelCoding> coding(columns);
  ChunkCoder coder;
  std::string chunk;
  ASSERT_TRUE(
      coder.Encode(take.motion.values().data(), columns, columns, 100, coding.data(), chunk).ok());
  std::vector<float> back(100 * columns);
  // Wrong shape, truncation and flipped bytes: an error or (a flip deflate cannot see) some
  // values, never a crash or a read out of bounds (the ASan build runs this).
  EXPECT_FALSE(
      coder.Decode(chunk.data(), chunk.size(), columns, 99, coding.data(), back.data(), columns)
          .ok());
  EXPECT_FALSE(
      coder
          .Decode(chunk.data(), chunk.size() / 2, columns, 100, coding.data(), back.data(), columns)
          .ok());
  for (size_t i = 0; i < chunk.size(); i += 3) {
    std::string bad = chunk;
    bad[i] = static_cast<char>(bad[i] ^ 0x5a);
    (void)coder.Decode(bad.data(), bad.size(), columns, 100, coding.data(), back.data(), columns);
  }
}

// Quantized channels are within step / 2 (plus float rounding); constants stay exact.
TEST(ChunkCodec, QuantizedChannelsStayWithinHalfAStep) {
  const Take take = SmoothTake(200);
  const size_t columns = take.skeleton.channel_count();
  std::vector<ChannelCoding> coding(columns);
  for (ChannelCoding& c : coding) c.step = 0.01;
  ChunkCoder coder;
  std::string chunk;
  ASSERT_TRUE(
      coder.Encode(take.motion.values().data(), columns, columns, 200, coding.data(), chunk).ok());
  std::vector<float> back(200 * columns);
  ASSERT_TRUE(
      coder.Decode(chunk.data(), chunk.size(), columns, 200, coding.data(), back.data(), columns)
          .ok());
  for (size_t i = 0; i < back.size(); ++i) {
    EXPECT_LE(std::fabs(back[i] - take.motion.values()[i]), 0.005 + 1e-5) << i;
  }
}

// Chunks are kChunkFrames long: ranges that start, end or straddle their boundaries.
TEST(TakeLayout, PartialReadsAtChunkBoundaries) {
  test::TempDir dir;
  const uint32_t frames = 3 * kChunkFrames + 17;
  const Take take = SmoothTake(static_cast<int>(frames));
  const std::string path = Write(dir, "take.exr", take);
  auto info = ReadTakeExrInfo(path);
  ASSERT_TRUE(info.ok()) << info.error().message;
  EXPECT_EQ(info->layout, TakeLayout::kChannelChunks);
  EXPECT_EQ(info->frames, frames);
  EXPECT_EQ(info->chunk_frames, kChunkFrames);
  const uint32_t k = kChunkFrames;
  const std::vector<std::pair<uint32_t, uint32_t>> ranges = {{0, 1},
                                                             {0, k},
                                                             {k - 1, k},
                                                             {k - 1, k + 1},
                                                             {k, k + 1},
                                                             {k, 2 * k},
                                                             {1, 3 * k},
                                                             {3 * k, frames},
                                                             {3 * k - 1, frames},
                                                             {frames - 1, frames},
                                                             {0, frames},
                                                             {k + 5, 2 * k + 5}};
  const size_t columns = take.skeleton.channel_count();
  for (auto [first, end] : ranges) {
    std::vector<float> values;
    ASSERT_TRUE(ReadTakeExrFrames(path, take.skeleton, first, end, values).ok());
    ASSERT_EQ(values.size(), size_t{end - first} * columns);
    EXPECT_TRUE(
        SameBits(values, take.motion.values().subspan(size_t{first} * columns, values.size())))
        << "[" << first << ", " << end << ")";
  }
}

// Reads under a content key reuse decoded chunks (ReadTakeExrFrames): a key never returns
// another take's values, nor other frames of its own take, and a longer read after a shorter one
// decodes the rest.
TEST(TakeLayout, ChunksDecodedUnderAKeyAreReusedOnlyForTheirTake) {
  test::TempDir dir;
  const uint32_t frames = 2 * kChunkFrames + 40;
  const Take a = SmoothTake(static_cast<int>(frames));
  Take b = a;
  std::vector<float> shifted(a.motion.values().begin(), a.motion.values().end());
  for (float& v : shifted) v += 1.0f;
  b.motion = Motion(frames, a.motion.channel_count(), a.motion.frame_time(), std::move(shifted));
  const std::string path_a = Write(dir, "a.exr", a);
  const std::string path_b = Write(dir, "b.exr", b);
  const size_t columns = a.skeleton.channel_count();
  auto expect_range = [&](const std::string& path, const Take& take, std::string_view key,
                          uint32_t first, uint32_t end) {
    std::vector<float> values;
    ASSERT_TRUE(ReadTakeExrFrames(path, take.skeleton, first, end, values, key).ok());
    EXPECT_TRUE(
        SameBits(values, take.motion.values().subspan(size_t{first} * columns, values.size())))
        << key << " [" << first << ", " << end << ")";
  };
  expect_range(path_a, a, "a", 0, 30);
  expect_range(path_b, b, "b", 0, 30);                               // same chunk, other key
  expect_range(path_a, a, "a", 10, 20);                              // inside what is cached
  expect_range(path_a, a, "a", 25, 200);                             // past the cached prefix
  expect_range(path_a, a, "a", kChunkFrames + 3, kChunkFrames + 9);  // another chunk
  expect_range(path_b, b, "b", 0, frames);
  expect_range(path_a, a, "a", 0, frames);
  expect_range(path_a, a, {}, 0, frames);  // no key: the file itself
}

// A read touches only the chunks covering its range: with the last chunk's bytes destroyed, every
// range before it still reads, and a range reaching into it fails.
TEST(TakeLayout, ReadsTouchOnlyTheirChunks) {
  test::TempDir dir;
  const uint32_t frames = 2 * kChunkFrames + 100;
  const Take take = SmoothTake(static_cast<int>(frames));
  const std::string path = Write(dir, "take.exr", take);
  std::string bytes = test::ReadTextFile(path);
  // The file ends with the last chunk's samples: zero its last 64 bytes.
  for (size_t i = bytes.size() - 64; i < bytes.size(); ++i) bytes[i] = '\0';
  test::WriteTextFile(path, bytes);
  std::vector<float> values;
  EXPECT_TRUE(ReadTakeExrFrames(path, take.skeleton, 0, 2 * kChunkFrames, values).ok());
  EXPECT_TRUE(SameBits(values, take.motion.values().subspan(0, values.size())));
  EXPECT_FALSE(ReadTakeExrFrames(path, take.skeleton, 2 * kChunkFrames - 1, frames, values).ok());
}

// Layout 1 files (every database before layout 2) read back exactly as before, through the same
// function, and hold the same channels as layout 2.
TEST(TakeLayout, FrameScanlineFilesStillRead) {
  test::TempDir dir;
  const Take take = SmoothTake(300);
  TakeEncoding old_layout;
  old_layout.layout = TakeLayout::kFrameScanlines;
  old_layout.level = 1;
  const std::string old_path = Write(dir, "old.exr", take, old_layout);
  const std::string new_path = Write(dir, "new.exr", take);
  auto old_info = ReadTakeExrInfo(old_path);
  auto new_info = ReadTakeExrInfo(new_path);
  ASSERT_TRUE(old_info.ok() && new_info.ok());
  EXPECT_EQ(old_info->layout, TakeLayout::kFrameScanlines);
  EXPECT_EQ(new_info->layout, TakeLayout::kChannelChunks);
  EXPECT_EQ(old_info->header.skeleton_json, new_info->header.skeleton_json);
  std::vector<std::string> a = old_info->channel_names, b = new_info->channel_names;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.size(), take.skeleton.channel_count());
  std::vector<float> from_old, from_new;
  ASSERT_TRUE(ReadTakeExrFrames(old_path, take.skeleton, 10, 290, from_old).ok());
  ASSERT_TRUE(ReadTakeExrFrames(new_path, take.skeleton, 10, 290, from_new).ok());
  EXPECT_TRUE(SameBits(from_old, from_new));
  EXPECT_LT(test::ReadTextFile(new_path).size(), test::ReadTextFile(old_path).size());
}

// A skeleton other than the writer's (same channel count, other names) is refused, not misread.
TEST(TakeLayout, AnotherSkeletonIsRefused) {
  test::TempDir dir;
  const Take take = SmoothTake(50);
  const std::string path = Write(dir, "take.exr", take);
  RawSkeleton raw = take.skeleton.ToRaw();
  raw.joints[1].name = "Spine";
  auto other = Skeleton::Build(raw);
  ASSERT_TRUE(other.ok());
  std::vector<float> values;
  const Status status = ReadTakeExrFrames(path, *other, 0, 50, values);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.error().message.find("not its skeleton's"), std::string::npos)
      << status.error().message;
}

// The file is an ordinary OpenEXR deep scanline image: OpenEXR's own reader opens it and sees the
// mogra attributes.
TEST(TakeLayout, OpenExrReadsTheContainer) {
  test::TempDir dir;
  const Take take = SmoothTake(600);
  const std::string path = Write(dir, "take.exr", take);
  Imf::DeepScanLineInputFile file(path.c_str());
  const Imath::Box2i window = file.header().dataWindow();
  EXPECT_EQ(window.max.y - window.min.y + 1, 3);  // 600 frames in chunks of 256
  ASSERT_NE(file.header().findTypedAttribute<Imf::IntAttribute>("mogra.layout"), nullptr);
  EXPECT_EQ(file.header().findTypedAttribute<Imf::IntAttribute>("mogra.layout")->value(), 2);
  EXPECT_NE(file.header().findTypedAttribute<Imf::StringAttribute>("mogra.skeleton"), nullptr);
  EXPECT_NE(file.header().channels().findChannel("mogra.chunk"), nullptr);
}

TEST(TakeLayout, CorruptFilesAreErrorsNotCrashes) {
  test::TempDir dir;
  const Take take = SmoothTake(700);
  const std::string path = Write(dir, "take.exr", take);
  const std::string bytes = test::ReadTextFile(path);
  uint32_t state = 99;
  for (int trial = 0; trial < 200; ++trial) {
    std::string bad = bytes;
    for (int flips = 0; flips < 4; ++flips) {
      state = state * 1664525u + 1013904223u;
      bad[state % bad.size()] = static_cast<char>(state >> 24);
    }
    if (trial % 10 == 0) bad.resize(state % bad.size());
    test::WriteTextFile(path, bad);
    std::vector<float> values;
    (void)ReadTakeExrInfo(path);
    (void)ReadTakeExrFrames(path, take.skeleton, 0, 700, values);
  }
}

// Lossy files say so (mogra.precision), and read back within the steps' bound.
TEST(TakeLayout, LossyFilesRecordTheirBound) {
  test::TempDir dir;
  const Take take = SmoothTake(400);
  TakeEncoding lossy;
  lossy.steps = PrecisionSteps(take.skeleton, 1e-4);
  lossy.precision = 1e-4;
  const std::string path = Write(dir, "lossy.exr", take, lossy);
  auto info = ReadTakeExrInfo(path);
  ASSERT_TRUE(info.ok());
  EXPECT_DOUBLE_EQ(info->precision, 1e-4);
  std::vector<float> values;
  ASSERT_TRUE(ReadTakeExrFrames(path, take.skeleton, 0, 400, values).ok());
  const Motion back(400, take.skeleton.channel_count(), take.motion.frame_time(), values);
  // The worst-case steps (factor 1) guarantee the bound.
  EXPECT_LE(MaxFkError(take.skeleton, take.motion, back), 1e-4);
  EXPECT_FALSE(SameBits(values, take.motion.values()));
}

TEST(TakePrecision, ParsesBoundsWithUnits) {
  EXPECT_EQ(*ParsePrecision("lossless"), 0.0);
  EXPECT_DOUBLE_EQ(*ParsePrecision("lossy"), 1e-4);
  EXPECT_DOUBLE_EQ(*ParsePrecision("0.05cm"), 5e-4);
  EXPECT_DOUBLE_EQ(*ParsePrecision("0.1mm"), 1e-4);
  EXPECT_DOUBLE_EQ(*ParsePrecision("1e-4m"), 1e-4);
  for (const char* bad : {"", "fast", "-1mm", "0mm", "1parsec", "mm"}) {
    auto parsed = ParsePrecision(bad);
    ASSERT_FALSE(parsed.ok()) << bad;
    EXPECT_NE(parsed.error().message.find("expected 'lossless', 'lossy'"), std::string::npos);
  }
}

}  // namespace
}  // namespace mogra
