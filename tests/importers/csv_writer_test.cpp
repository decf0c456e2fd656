#include "importers/csv_writer.h"

#include <gtest/gtest.h>

#include <charconv>
#include <sstream>
#include <string>
#include <vector>

#include "core/fk.h"
#include "core/take.h"
#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "tests/importers/tiny_take.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

using test::TinyTake;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Header fields here never hold commas, so a plain split is enough.
std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  return fields;
}

template <class T>
T Parse(const std::string& text) {
  T value{};
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  EXPECT_EQ(result.ec, std::errc()) << text;
  EXPECT_EQ(result.ptr, text.data() + text.size()) << text;
  return value;
}

TEST(CsvWriterTest, HeaderNamesEveryJointAxisInSkeletonOrder) {
  const Take take = TinyTake(2);
  const auto lines = Lines(WritePositionsCsv(take.skeleton, take.motion));
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0].rfind("frame,time,Hips.x,Hips.y,Hips.z,Chest.x,Chest.y,Chest.z,Head.x,", 0),
            0u);
  const auto header = Fields(lines[0]);
  ASSERT_EQ(header.size(), 2 + 3 * take.skeleton.joint_count());
  EXPECT_EQ(header.back(), "RightFoot.z");
}

TEST(CsvWriterTest, RowsHoldGlobalPositionsThatReadBackExactly) {
  const Take take = TinyTake(7);
  const Skeleton& skeleton = take.skeleton;
  const auto lines = Lines(WritePositionsCsv(skeleton, take.motion));
  ASSERT_EQ(lines.size(), 8u);
  std::vector<glm::vec3> positions(skeleton.joint_count());
  std::vector<glm::quat> rotations(skeleton.joint_count());
  for (uint32_t f = 0; f < 7; ++f) {
    const auto fields = Fields(lines[f + 1]);
    ASSERT_EQ(fields.size(), 2 + 3 * skeleton.joint_count());
    EXPECT_EQ(Parse<uint32_t>(fields[0]), f);
    EXPECT_EQ(Parse<double>(fields[1]), f * take.motion.frame_time());
    ComputeGlobalPose(skeleton, take.motion.frame(f), positions, rotations);
    for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
      for (int axis = 0; axis < 3; ++axis) {
        const float expected = positions[j][axis] == 0.0f ? 0.0f : positions[j][axis];
        EXPECT_EQ(Parse<float>(fields[2 + 3 * j + axis]), expected);
      }
    }
  }
  // Hips y is 100 cm in the file: metres on the way out.
  EXPECT_EQ(Fields(lines[1])[3], "1");
}

TEST(CsvWriterTest, NamesWithCommasOrQuotesAreQuoted) {
  RawSkeleton raw;
  raw.joints.push_back(RawJoint{"Left,Arm", -1, {0, 0, 0}, {ChannelType::kYrotation}, {}});
  raw.joints.push_back(RawJoint{"Say \"hi\"", 0, {0, 1, 0}, {}, {}});
  auto skeleton = Skeleton::Build(raw);
  ASSERT_TRUE(skeleton.ok()) << skeleton.error().message;
  const Motion motion(1, 1, 0.5, {90.0f});
  const auto lines = Lines(WritePositionsCsv(*skeleton, motion));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0],
            "frame,time,\"Left,Arm.x\",\"Left,Arm.y\",\"Left,Arm.z\","
            "\"Say \"\"hi\"\".x\",\"Say \"\"hi\"\".y\",\"Say \"\"hi\"\".z\"");
  EXPECT_EQ(lines[1], "0,0,0,0,0,0,1,0");
}

TEST(CsvWriterTest, LongTakesSpanSeveralFkBlocks) {
  const Take take = TinyTake(600);
  const auto lines = Lines(WritePositionsCsv(take.skeleton, take.motion));
  ASSERT_EQ(lines.size(), 601u);
  EXPECT_EQ(Fields(lines[600])[0], "599");
  // Hips x is 2·f cm in TinyBvh.
  EXPECT_EQ(Parse<float>(Fields(lines[600])[2]), static_cast<float>(599 * 2 * 0.01));
}

TEST(CsvWriterTest, FileWriteIsTheSameTextAndReportsErrors) {
  const Take take = TinyTake(3);
  test::TempDir dir;
  const auto path = dir / "tiny.csv";
  ASSERT_TRUE(WritePositionsCsvFile(path.string(), take.skeleton, take.motion).ok());
  EXPECT_EQ(test::ReadTextFile(path), WritePositionsCsv(take.skeleton, take.motion));
  EXPECT_FALSE(
      WritePositionsCsvFile((dir / "no" / "such.csv").string(), take.skeleton, take.motion).ok());
  const Motion wrong(1, 1, 0.5, {0.0f});
  const Status mismatch = WritePositionsCsvFile(path.string(), take.skeleton, wrong);
  ASSERT_FALSE(mismatch.ok());
  EXPECT_EQ(mismatch.error().code, ErrorCode::kInvalidInput);
}

}  // namespace
}  // namespace mogra
