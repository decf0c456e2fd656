#include "tests/support/sample_takes.h"

#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "tests/support/test_support.h"

namespace mogra::test {

Result<Take> LoadTake(const std::filesystem::path& path) {
  auto raw = ReadBvhFile(path.string());
  if (!raw.ok()) return raw.error();
  auto takes = BuildTakes(std::move(*raw), path.stem().string());
  if (!takes.ok()) return takes.error();
  if (takes->empty()) return MakeError(ErrorCode::kInvalidInput, path.string() + ": no take");
  return std::move(takes->front());
}

std::filesystem::path SamplePath(const std::string& relative) {
  return SamplesDir() / relative;
}

Take MovedAndTurned(const Take& take, glm::vec3 shift, float yaw_degrees) {
  RawSkeleton raw = take.skeleton.ToRaw();
  for (RawJoint& joint : raw.joints) ++joint.parent;  // the old root's -1 becomes 0
  RawJoint world;
  world.name = "World";
  world.channels = {ChannelType::kXposition, ChannelType::kYposition, ChannelType::kZposition,
                    ChannelType::kYrotation};
  raw.joints.insert(raw.joints.begin(), world);
  Take out;
  out.name = take.name + "-moved";
  auto skeleton = Skeleton::Build(raw);
  EXPECT_TRUE(skeleton.ok());
  if (!skeleton.ok()) return out;
  out.skeleton = std::move(*skeleton);
  const Motion& m = take.motion;
  std::vector<float> values;
  values.reserve(size_t{m.frame_count()} * (m.channel_count() + 4));
  for (uint32_t f = 0; f < m.frame_count(); ++f) {
    values.insert(values.end(), {shift.x, shift.y, shift.z, yaw_degrees});
    const auto frame = m.frame(f);
    values.insert(values.end(), frame.begin(), frame.end());
  }
  out.motion = Motion(m.frame_count(), m.channel_count() + 4, m.frame_time(), std::move(values));
  return out;
}

}  // namespace mogra::test
