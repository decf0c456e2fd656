// gltf_scene_sample OUT.glb [A.bvh B.bvh]: writes a two-player scene with a ball, for the
// Khronos validator test (gltf_scene_validator). Without BVH files the players are
// test::TinyBvh takes; with them, the first take of each file (e.g. two CMU basketball takes).
// The ball rides 1 m in front of player 1's root, flies a ballistic arc to player 2 and stays.
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "core/file_io.h"
#include "core/fk.h"
#include "core/take.h"
#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "importers/gltf_writer.h"
#include "tests/support/test_support.h"

namespace {

mogra::Result<mogra::Take> LoadTake(const std::string& text, const std::string& name) {
  auto raw = mogra::ParseBvh(text, name);
  if (!raw) return raw.error();
  auto takes = mogra::BuildTakes(*raw, name);
  if (!takes) return takes.error();
  return std::move(takes->front());
}

// The root's global position per frame.
std::vector<glm::vec3> RootPath(const mogra::Take& take) {
  std::vector<glm::vec3> path;
  for (uint32_t f = 0; f < take.motion.frame_count(); ++f) {
    path.push_back(mogra::LocalTranslation(take.skeleton, 0, take.motion.frame(f)));
  }
  return path;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && argc != 4) {
    std::fprintf(stderr, "usage: gltf_scene_sample OUT.glb [A.bvh B.bvh]\n");
    return 2;
  }
  std::vector<mogra::Take> takes;
  for (int i = 0; i < 2; ++i) {
    std::string text = mogra::test::TinyBvh(40 + 20 * i);
    if (argc == 4) {
      auto file = mogra::ReadWholeFile(argv[2 + i]);
      if (!file) {
        std::fprintf(stderr, "%s\n", file.error().message.c_str());
        return 1;
      }
      text = std::move(*file);
    }
    auto take = LoadTake(text, "player" + std::to_string(i + 1));
    if (!take) {
      std::fprintf(stderr, "%s\n", take.error().message.c_str());
      return 1;
    }
    takes.push_back(std::move(*take));
  }
  // Player 2 stands 4 m to the side; both must share the first take's frame time.
  const uint32_t frames_1 = takes[1].motion.frame_count();
  const uint32_t channels_1 = takes[1].motion.channel_count();
  takes[1].motion = mogra::Motion(frames_1, channels_1, takes[0].motion.frame_time(),
                                  std::move(takes[1].motion).ReleaseValues());
  const int x_column = takes[1].skeleton.channels(0).position[0];
  for (uint32_t f = 0; f < takes[1].motion.frame_count(); ++f) {
    if (x_column >= 0) takes[1].motion.frame(f)[x_column] += 4.0f;
  }
  const std::vector<glm::vec3> from = RootPath(takes[0]);
  const std::vector<glm::vec3> to = RootPath(takes[1]);
  const double dt = takes[0].motion.frame_time();

  mogra::GltfProp ball;
  ball.name = "ball";
  const size_t frames = std::max(from.size(), to.size());
  const size_t release = frames / 3, arrive = release + static_cast<size_t>(0.8 / dt);
  for (size_t f = 0; f < frames + 10; ++f) {
    const glm::vec3 a = from[std::min(f, from.size() - 1)] + glm::vec3(0, 0, 0.4f);
    const glm::vec3 b = to[std::min(f, to.size() - 1)] + glm::vec3(0, 0, 0.4f);
    if (f <= release) {
      ball.positions.push_back(a);
    } else if (f < arrive) {
      const float s = static_cast<float>(f - release) / static_cast<float>(arrive - release);
      const float t = static_cast<float>((arrive - release) * dt);
      const glm::vec3 p = a + s * (b - a);
      ball.positions.push_back(p + glm::vec3(0, 0.5f * 9.81f * s * (1 - s) * t * t, 0));
    } else {
      ball.positions.push_back(b);
    }
  }
  ball.extras_json =
      "{\"events\": [{\"type\": \"pass\", \"from\": \"A1\", \"to\": \"A2\", \"release\": " +
      std::to_string(release) + ", \"catch\": " + std::to_string(arrive) + "}]}";
  const std::vector<mogra::GltfCharacter> characters = {
      {"A1", &takes[0].skeleton, &takes[0].motion,
       R"({"team": "offense", "symbols": [{"symbol": "pass", "start": 0}]})",
       mogra::GltfKit{{0.672f, 0.020f, 0.022f}, {0.178f, 0.007f, 0.008f}}},  // its own kit
      {"A2", &takes[1].skeleton, &takes[1].motion,
       R"({"team": "offense", "symbols": [{"symbol": "catch", "start": 0}]})", std::nullopt}};
  const std::vector<mogra::GltfProp> props = {ball};
  mogra::Status status = mogra::WriteSceneGltfFile(argv[1], characters, props, dt,
                                                   {.name = "sample", .extras_json = "{}"});
  if (!status) {
    std::fprintf(stderr, "%s\n", status.error().message.c_str());
    return 1;
  }
  return 0;
}
