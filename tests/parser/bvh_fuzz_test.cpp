// Deterministic mutation fuzzing of the BVH reader.
//
// Each mutant either parses (then BuildTakes succeeds or fails cleanly, and every built take
// written back with WriteBvh parses again) or fails with "<name>:<line>:<col>: <message>" where
// line and column point inside the mutant. Nothing may crash: run it under ASan and UBSan.
#include <gtest/gtest.h>

#include <array>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "importers/bvh_writer.h"
#include "tests/parser/bvh_test_util.h"
#include "tests/support/test_support.h"

namespace mogra::parser_test {
namespace {

// kNumber rewrites one character of a number (digit, sign, point or exponent), so that many
// mutants still parse and exercise BuildTakes and WriteBvh.
enum Mutation { kFlip, kTruncate, kInsert, kDuplicateLine, kDeleteLine, kNumber, kMutationCount };

const std::array<std::string, 20> kTokens = {
    "{",      "}",         "JOINT", "nan",      "1e999",  std::string(1, '\0'), "\r",
    "\n",     " ",         "-",     "End Site", "ROOT X", "CHANNELS 7",         "MOTION",
    "OFFSET", "Frames: 3", "1e-45", "+",        "\t",     "\xEF\xBB\xBF"};

struct Stats {
  int mutants = 0, parsed = 0, rejected = 0, build_failed = 0, rewritten = 0;
  std::array<int, kMutationCount> applied{};
};

std::string JoinLines(const std::vector<std::string_view>& lines) {
  std::string out;
  for (std::string_view line : lines) out += line;
  return out;
}

std::string Mutate(const std::string& text, std::mt19937& rng, Stats& stats) {
  std::string out = text;
  const int mutations = std::uniform_int_distribution<int>(1, 3)(rng);
  for (int m = 0; m < mutations; ++m) {
    const auto kind =
        static_cast<Mutation>(std::uniform_int_distribution<int>(0, kMutationCount - 1)(rng));
    ++stats.applied[kind];
    auto position = [&](size_t size) {
      return std::uniform_int_distribution<size_t>(0, size)(rng);
    };
    switch (kind) {
      case kFlip: {
        if (out.empty()) break;
        const size_t at = position(out.size() - 1);
        if (rng() % 2) {
          out[at] = static_cast<char>(out[at] ^ (1 << (rng() % 8)));
        } else {
          out[at] = static_cast<char>(rng() & 0xff);
        }
        break;
      }
      case kTruncate:
        out.resize(position(out.size()));
        break;
      case kInsert: {
        std::string token = kTokens[rng() % kTokens.size()];
        if (rng() % 2) token = " " + token + " ";
        out.insert(position(out.size()), token);
        break;
      }
      case kDuplicateLine:
      case kDeleteLine: {
        auto lines = SplitLines(out);
        const size_t at = position(lines.size() - 1);
        if (kind == kDuplicateLine) {
          lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(at), lines[at]);
        } else {
          lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(at));
        }
        out = JoinLines(lines);
        break;
      }
      case kNumber: {
        const size_t start = position(out.size());
        const size_t at = out.find_first_of("0123456789", start);
        if (at == std::string::npos) break;
        static const char kReplacements[] = "0123456789012345678901234567890123456789-.e";
        out[at] = kReplacements[rng() % (sizeof kReplacements - 1)];
        break;
      }
      case kMutationCount:
        break;
    }
  }
  return out;
}

// "mutant.bvh:L:C: message" with L and C inside `text`.
void ExpectLocatedMessage(const std::string& text, const std::string& message) {
  const std::string name = "mutant.bvh:";
  ASSERT_EQ(message.compare(0, name.size(), name), 0) << message;
  const char* p = message.data() + name.size();
  const char* end = message.data() + message.size();
  size_t line = 0, column = 0;
  auto [after_line, ec1] = std::from_chars(p, end, line);
  ASSERT_TRUE(ec1 == std::errc() && after_line < end && *after_line == ':') << message;
  auto [after_column, ec2] = std::from_chars(after_line + 1, end, column);
  ASSERT_TRUE(ec2 == std::errc()) << message;
  ASSERT_GE(end - after_column, 3) << message;
  ASSERT_EQ(std::string(after_column, 2), ": ") << message;
  const auto lines = SplitLines(text);
  ASSERT_GE(line, 1u) << message;
  ASSERT_LE(line, lines.size()) << message;
  const std::string_view this_line = lines[line - 1];
  // A terminated line ends at its terminator; the last line may be pointed one past its end.
  const size_t max_column = line == lines.size() ? this_line.size() + 1 : this_line.size();
  ASSERT_GE(column, 1u) << message;
  ASSERT_LE(column, max_column) << message;
}

void CheckMutant(const std::string& text, Stats& stats) {
  ++stats.mutants;
  auto raw = ParseBvh(text, "mutant.bvh");
  if (!raw.ok()) {
    ++stats.rejected;
    EXPECT_EQ(raw.error().code, ErrorCode::kInvalidInput);
    ExpectLocatedMessage(text, raw.error().message);
    return;
  }
  ++stats.parsed;
  ASSERT_FALSE(raw->skeletons.empty());
  ASSERT_EQ(raw->skeletons.size(), raw->first_column.size());
  ASSERT_EQ(raw->values.size(), static_cast<size_t>(raw->frame_count) * raw->channel_count);
  auto takes = BuildTakes(*raw, "mutant");
  if (!takes.ok()) {
    ++stats.build_failed;
    EXPECT_FALSE(takes.error().message.empty());
    return;
  }
  ASSERT_EQ(takes->size(), raw->skeletons.size());
  for (const Take& take : *takes) {
    // A take without channels cannot be written as a file of its own (nothing to animate).
    if (take.skeleton.channel_count() == 0) continue;
    const std::string again = WriteBvh(take.skeleton, take.motion, take.units.metres_per_unit);
    auto reparsed = ParseBvh(again, "rewritten.bvh");
    ASSERT_TRUE(reparsed.ok()) << reparsed.error().message << "\nmutant:\n" << text;
    ASSERT_EQ(reparsed->skeletons.size(), 1u);
    EXPECT_EQ(reparsed->skeletons[0].joints.size(), take.skeleton.joint_count());
    EXPECT_EQ(reparsed->frame_count, take.motion.frame_count());
    EXPECT_EQ(reparsed->channel_count, take.skeleton.channel_count());
    ++stats.rewritten;
  }
}

void Fuzz(const std::string& base, uint32_t seed, int iterations, Stats& stats) {
  std::mt19937 rng(seed);
  for (int i = 0; i < iterations; ++i) {
    const std::string mutant = Mutate(base, rng, stats);
    SCOPED_TRACE("iteration " + std::to_string(i));
    CheckMutant(mutant, stats);
    if (testing::Test::HasFatalFailure()) return;
  }
}

void ExpectBroadCoverage(const Stats& stats, int iterations) {
  std::printf("%d mutants: %d parsed (%d rewritten, %d failed to build), %d rejected\n",
              stats.mutants, stats.parsed, stats.rewritten, stats.build_failed, stats.rejected);
  EXPECT_EQ(stats.mutants, iterations);
  EXPECT_GT(stats.parsed, 0);
  EXPECT_GT(stats.rejected, iterations / 4);
  EXPECT_GT(stats.rewritten, 0);
  for (int kind = 0; kind < kMutationCount; ++kind) EXPECT_GT(stats.applied[kind], 0) << kind;
}

TEST(BvhFuzz, TinyFile) {
  const std::string base = test::TinyBvh(4);
  ASSERT_TRUE(ParseBvh(base, "base.bvh").ok());
  Stats stats;
  Fuzz(base, 1, 2500, stats);
  ExpectBroadCoverage(stats, 2500);
}

TEST(BvhFuzz, TinyFileWithCrLf) {
  std::string base;
  for (char c : test::TinyBvh(2)) base += c == '\n' ? std::string("\r\n") : std::string(1, c);
  ASSERT_TRUE(ParseBvh(base, "base.bvh").ok());
  Stats stats;
  Fuzz(base, 2, 500, stats);
  ExpectBroadCoverage(stats, 500);
}

// The first 200 lines of a real file, with "Frames:" corrected to the frame lines kept.
std::string FirstLines(const std::string& text, size_t count) {
  auto lines = SplitLines(text);
  if (lines.size() > count) lines.resize(count);
  size_t frames_line = lines.size(), frames = 0;
  bool in_frames = false;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind("Frames:", 0) == 0) frames_line = i;
    if (in_frames && lines[i].find_first_not_of(" \t\r\n") != std::string_view::npos) ++frames;
    if (lines[i].rfind("Frame Time:", 0) == 0) in_frames = true;
  }
  if (frames_line == lines.size() || frames == 0) return {};
  std::string out;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (i != frames_line) {
      out += lines[i];
      continue;
    }
    const size_t terminator = lines[i].find_first_of("\r\n");
    out += "Frames: " + std::to_string(frames) + std::string(lines[i].substr(terminator));
  }
  return out;
}

TEST(BvhFuzz, RealSampleFiles) {
  const auto files = test::SampleBvhFiles();
  if (files.empty()) GTEST_SKIP() << "no sample corpus at " << test::SamplesDir();
  // One file per line-ending dialect where available: CRLF (misc/), mixed CR/LF (cmu/).
  std::vector<std::filesystem::path> chosen;
  for (const char* folder : {"misc", "cmu", "bandai1"}) {
    for (const auto& path : files) {
      if (path.parent_path().filename() == folder) {
        chosen.push_back(path);
        break;
      }
    }
  }
  if (chosen.empty()) chosen.push_back(files.front());
  uint32_t seed = 100;
  for (const auto& path : chosen) {
    SCOPED_TRACE(path.string());
    const std::string base = FirstLines(test::ReadTextFile(path), 200);
    ASSERT_FALSE(base.empty()) << "no frame lines in the first 200 lines";
    auto parsed = ParseBvh(base, "base.bvh");
    ASSERT_TRUE(parsed.ok()) << parsed.error().message;
    Stats stats;
    Fuzz(base, seed++, 400, stats);
    ExpectBroadCoverage(stats, 400);
  }
}

}  // namespace
}  // namespace mogra::parser_test
