// glTF import (issue 20): our own export reads back exactly, the interpolations, and the errors.
#include "importers/gltf_import.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "core/fk.h"
#include "importers/capture_import.h"
#include "importers/gltf_writer.h"
#include "importers/node_animation.h"
#include "tests/importers/tiny_take.h"
#include "tests/support/sample_takes.h"

namespace mogra {
namespace {

std::span<const unsigned char> Bytes(const std::string& text) {
  return {reinterpret_cast<const unsigned char*>(text.data()), text.size()};
}

// Largest distance between the global joint positions of two takes, frame by frame; joints
// matched by name.
double MaxPositionError(const Take& a, const Take& b) {
  EXPECT_EQ(a.motion.frame_count(), b.motion.frame_count());
  const uint32_t frames = std::min(a.motion.frame_count(), b.motion.frame_count());
  std::vector<glm::vec3> pa(a.skeleton.joint_count()), pb(b.skeleton.joint_count());
  std::vector<glm::quat> ra(pa.size()), rb(pb.size());
  double worst = 0.0;
  for (uint32_t f = 0; f < frames; ++f) {
    ComputeGlobalPose(a.skeleton, a.motion.frame(f), pa, ra);
    ComputeGlobalPose(b.skeleton, b.motion.frame(f), pb, rb);
    for (uint32_t j = 0; j < a.skeleton.joint_count(); ++j) {
      const int32_t k = b.skeleton.FindJoint(a.skeleton.name(j));
      EXPECT_GE(k, 0) << a.skeleton.name(j);
      if (k < 0) return 1e9;
      worst = std::max(worst, static_cast<double>(glm::length(pa[j] - pb[static_cast<size_t>(k)])));
    }
  }
  return worst;
}

void ExpectRoundTrip(const Take& take, const std::string& name) {
  auto glb = WriteGlb(take.skeleton, take.motion, GltfOptions{take.name});
  ASSERT_TRUE(glb.ok()) << glb.error().message;
  auto back = ImportGltf(*glb, name);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->size(), 1u);
  const Take& read = back->front();
  EXPECT_EQ(read.name, take.name);
  EXPECT_EQ(read.skeleton.joint_count(), take.skeleton.joint_count());
  for (uint32_t j = 0; j < take.skeleton.joint_count(); ++j) {
    EXPECT_EQ(read.skeleton.name(j), take.skeleton.name(j));
    EXPECT_EQ(read.skeleton.parent(j), take.skeleton.parent(j));
  }
  EXPECT_NEAR(read.motion.frame_time(), take.motion.frame_time(), 1e-6);
  EXPECT_LE(MaxPositionError(take, read), 1e-5);
}

TEST(GltfImport, OwnExportReadsBackExactly) {
  ExpectRoundTrip(test::TinyTake(12), "tiny.glb");
}

TEST(GltfImport, OwnExportOfRealCapturesReadsBackWithin10Micrometres) {
  for (const char* sample :
       {"cmu/06_03.bvh", "bandai1/dataset-1_walk_normal_001.bvh", "cmu-3dsmax/131_01.bvh"}) {
    MOGRA_LOAD_SAMPLE_OR_SKIP(take, sample);
    SCOPED_TRACE(sample);
    ExpectRoundTrip(*take, "sample.glb");
  }
}

TEST(GltfImport, TextGltfAndDispatchByContents) {
  const Take take = test::TinyTake(5);
  const std::string path = ::testing::TempDir() + "/tiny_text.gltf";
  ASSERT_TRUE(WriteGltfFile(path, take.skeleton, take.motion, GltfOptions{"walk"}).ok());
  std::string text;
  {
    FILE* f = std::fopen(path.c_str(), "rb");
    ASSERT_NE(f, nullptr);
    char buffer[4096];
    size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, n);
    std::fclose(f);
  }
  auto file = ImportCapture(std::move(text), path);
  ASSERT_TRUE(file.ok()) << file.error().message;
  EXPECT_EQ(file->format, CaptureFormat::kGltf);
  ASSERT_EQ(file->takes.size(), 1u);
  EXPECT_EQ(file->takes[0].name, "walk");
  EXPECT_LE(MaxPositionError(take, file->takes[0]), 1e-5);
}

// A one-joint-chain glTF whose buffer is a base64 data URI.
std::string Base64(const std::vector<float>& floats) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string bytes(floats.size() * 4, '\0');
  std::memcpy(bytes.data(), floats.data(), bytes.size());
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t v = static_cast<uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<uint8_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<uint8_t>(bytes[i + 2]);
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

// Two joints, "root" and "child" (rest translation (0, 1, 0)); one animation "move" whose
// sampler (interpolation `interpolation`) drives the root's translation with `times` and
// `values` (3 floats per value).
std::string ChainGltf(const std::string& interpolation, const std::vector<float>& times,
                      const std::vector<float>& values, const std::string& extra_node = "") {
  std::vector<float> data = times;
  data.insert(data.end(), values.begin(), values.end());
  const size_t time_bytes = times.size() * 4, value_bytes = values.size() * 4;
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
  "nodes":[{"name":"root","children":[1])" +
         extra_node + R"(},{"name":"child","translation":[0,1,0]}],
  "skins":[{"joints":[0,1]}],
  "buffers":[{"byteLength":)" +
         std::to_string(data.size() * 4) + R"(,"uri":"data:application/octet-stream;base64,)" +
         Base64(data) + R"("}],
  "bufferViews":[{"buffer":0,"byteLength":)" +
         std::to_string(time_bytes) + R"(},{"buffer":0,"byteOffset":)" +
         std::to_string(time_bytes) + R"(,"byteLength":)" + std::to_string(value_bytes) + R"(}],
  "accessors":[{"bufferView":0,"componentType":5126,"count":)" +
         std::to_string(times.size()) +
         R"(,"type":"SCALAR","min":[0],"max":[1]},
               {"bufferView":1,"componentType":5126,"count":)" +
         std::to_string(values.size() / 3) + R"(,"type":"VEC3"}],
  "animations":[{"name":"move","channels":[{"sampler":0,"target":{"node":0,"path":"translation"}}],
                 "samplers":[{"input":0,"output":1,"interpolation":")" +
         interpolation + R"("}]}]})";
}

glm::vec3 RootAt(const Take& take, uint32_t frame) {
  std::vector<glm::vec3> p(take.skeleton.joint_count());
  std::vector<glm::quat> r(p.size());
  ComputeGlobalPose(take.skeleton, take.motion.frame(frame), p, r);
  return p[0];
}

TEST(GltfImport, LinearAndStepAreResampledAtFps) {
  const std::vector<float> times{0.0f, 1.0f};
  const std::vector<float> values{0, 0, 0, 2, 0, 0};
  GltfImportOptions options;
  options.fps = 4;
  auto linear = ImportGltf(Bytes(ChainGltf("LINEAR", times, values)), "l.gltf", options);
  ASSERT_TRUE(linear.ok()) << linear.error().message;
  const Take& l = linear->front();
  EXPECT_EQ(l.name, "move");
  ASSERT_EQ(l.motion.frame_count(), 5u);
  EXPECT_NEAR(l.motion.frame_time(), 0.25, 1e-12);
  EXPECT_NEAR(RootAt(l, 1).x, 0.5, 1e-6);
  EXPECT_NEAR(RootAt(l, 3).x, 1.5, 1e-6);
  auto step = ImportGltf(Bytes(ChainGltf("STEP", times, values)), "s.gltf", options);
  ASSERT_TRUE(step.ok()) << step.error().message;
  EXPECT_NEAR(RootAt(step->front(), 3).x, 0.0, 1e-6);
  EXPECT_NEAR(RootAt(step->front(), 4).x, 2.0, 1e-6);
}

TEST(GltfImport, CubicSplineIsEvaluatedNotItsKeys) {
  // Keys at 0 and 1 s, values 0 and 1 on x, out-tangent of key 0 = 3 (per second), in-tangent
  // of key 1 = 0: p(u) = (2u³-3u²+1)·0 + (u³-2u²+u)·3 + (-2u³+3u²)·1 + (u³-u²)·0.
  const std::vector<float> values{0, 0, 0, 0, 0, 0, 3, 0, 0,   // key 0: in, value, out
                                  0, 0, 0, 1, 0, 0, 0, 0, 0};  // key 1
  GltfImportOptions options;
  options.fps = 4;
  auto take = ImportGltf(Bytes(ChainGltf("CUBICSPLINE", {0.0f, 1.0f}, values)), "c.gltf", options);
  ASSERT_TRUE(take.ok()) << take.error().message;
  for (uint32_t f = 0; f <= 4; ++f) {
    const double u = f / 4.0;
    const double expected = (u * u * u - 2 * u * u + u) * 3 + (-2 * u * u * u + 3 * u * u);
    EXPECT_NEAR(RootAt(take->front(), f).x, expected, 1e-6) << "frame " << f;
  }
  // Not what the keys alone would give (linear: 0.25 at frame 1).
  EXPECT_GT(std::fabs(RootAt(take->front(), 1).x - 0.25), 0.1);
}

TEST(GltfImport, OwnKeyRateByDefault) {
  std::vector<float> times, values;
  for (int k = 0; k < 121; ++k) {
    times.push_back(static_cast<float>(k / 120.0));
    values.insert(values.end(), {static_cast<float>(k), 0, 0});
  }
  auto take = ImportGltf(Bytes(ChainGltf("LINEAR", times, values)), "rate.gltf");
  ASSERT_TRUE(take.ok()) << take.error().message;
  EXPECT_EQ(take->front().motion.frame_count(), 121u);
  EXPECT_DOUBLE_EQ(take->front().motion.frame_time(), 1.0 / 120.0);
  EXPECT_NEAR(RootAt(take->front(), 60).x, 60.0, 1e-4);
}

TEST(GltfImport, NonUniformScaleIsAWarning) {
  auto take = ImportGltf(
      Bytes(ChainGltf("LINEAR", {0.0f, 1.0f}, {0, 0, 0, 1, 0, 0}, R"(,"scale":[1,2,1])")),
      "scaled.gltf");
  ASSERT_TRUE(take.ok()) << take.error().message;
  ASSERT_FALSE(take->front().warnings.empty());
  EXPECT_NE(take->front().warnings[0].find("scaled.gltf:/nodes/0: scale (1, 2, 1)"),
            std::string::npos)
      << take->front().warnings[0];
}

TEST(GltfImport, UniformScaleIsFoldedIntoTranslations) {
  auto take = ImportGltf(
      Bytes(ChainGltf("LINEAR", {0.0f, 1.0f}, {0, 0, 0, 0, 0, 0}, R"(,"scale":[2,2,2])")),
      "scaled.gltf");
  ASSERT_TRUE(take.ok()) << take.error().message;
  EXPECT_TRUE(take->front().warnings.empty());
  std::vector<glm::vec3> p(2);
  std::vector<glm::quat> r(2);
  ComputeGlobalPose(take->front().skeleton, take->front().motion.frame(0), p, r);
  EXPECT_NEAR(p[1].y, 2.0, 1e-6);  // the child's (0, 1, 0) under a scale of 2
}

void ExpectError(const std::string& text, const std::string& name, const std::string& expected) {
  auto result = ImportGltf(Bytes(text), name);
  ASSERT_FALSE(result.ok()) << "expected: " << expected;
  EXPECT_NE(result.error().message.find(expected), std::string::npos) << result.error().message;
}

TEST(GltfImport, ErrorsNameTheFileAndAJsonPointer) {
  const std::string good = ChainGltf("LINEAR", {0.0f, 1.0f}, {0, 0, 0, 1, 0, 0});
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
    return s;
  };
  ExpectError(replace(R"("count":2,"type":"SCALAR")", R"("count":200,"type":"SCALAR")"), "a.gltf",
              "a.gltf:/accessors/0: 200 elements from byte 0 run past the end of buffer view 0");
  ExpectError(replace(R"({"sampler":0,)", R"({"sampler":7,)"), "b.gltf",
              "b.gltf:/animations/0/channels/0/sampler: sampler 7 does not exist");
  ExpectError(replace(R"("node":0,"path")", R"("node":9,"path")"), "c.gltf",
              "c.gltf:/animations/0/channels/0/target/node: node 9 does not exist");
  ExpectError(replace(R"("interpolation":"LINEAR")", R"("interpolation":"BOUNCY")"), "d.gltf",
              "d.gltf:/animations/0/samplers/0/interpolation: unknown interpolation 'BOUNCY'");
  ExpectError(replace(R"("children":[1])", R"("children":[5])"), "e.gltf",
              "e.gltf:/nodes/0/children/0: node 5 does not exist");
  ExpectError(replace(R"("joints":[0,1])", R"("joints":[0,0])"), "f.gltf",
              "f.gltf:/skins/0/joints");
  ExpectError(replace(R"("type":"VEC3")", R"("type":"VEC2")"), "g.gltf",
              "g.gltf:/accessors/1: expected type VEC3");
  ExpectError(replace(R"("count":2,"type":"SCALAR")", R"("count":4000000000,"type":"SCALAR")"),
              "h.gltf", "h.gltf:/accessors/0: count 4000000000 is more than mogra reads");
  ExpectError(replace(R"("name":"child",)", R"("name":"child","children":[0],)"), "i.gltf",
              "i.gltf:/nodes: node 0 is its own ancestor (a cycle)");
  ExpectError("{\"asset\":", "j.gltf", "j.gltf: not a valid glTF 2.0 file");
  ExpectError(std::string(100000, '['), "k.gltf", "k.gltf:1:65: JSON nested deeper than 64");
  ExpectError(replace(R"("skins":[{"joints":[0,1]}],)", ""), "l.gltf",
              "l.gltf:/skins: the file has no skin");
}

TEST(GltfImport, TruncatedAndDamagedGlbAreRefused) {
  const Take take = test::TinyTake(4);
  auto glb = WriteGlb(take.skeleton, take.motion);
  ASSERT_TRUE(glb.ok());
  for (size_t size :
       {size_t{3}, size_t{12}, size_t{19}, size_t{40}, glb->size() / 2, glb->size() - 1}) {
    std::vector<unsigned char> cut(glb->begin(), glb->begin() + static_cast<long>(size));
    auto result = ImportGltf(cut, "cut.glb");
    ASSERT_FALSE(result.ok()) << size;
    EXPECT_EQ(result.error().message.rfind("cut.glb:", 0), 0u) << result.error().message;
  }
  // Every byte of the JSON chunk flipped in turn: errors or takes, never a crash.
  std::vector<unsigned char> damaged = *glb;
  for (size_t i = 20; i < std::min<size_t>(damaged.size(), 2000); i += 7) {
    const unsigned char saved = damaged[i];
    damaged[i] = static_cast<unsigned char>(saved ^ 0x5a);
    (void)ImportGltf(damaged, "damaged.glb");
    damaged[i] = saved;
  }
}

// A .gltf's buffer in a file of its own folder is read; one outside it is not.
TEST(GltfImport, ExternalBuffersOnlyFromTheFilesFolder) {
  const std::string embedded = ChainGltf("LINEAR", {0.0f, 1.0f}, {0, 0, 0, 1, 0, 0});
  const size_t start = embedded.find("data:application");
  const size_t end = embedded.find('"', start);
  ASSERT_NE(start, std::string::npos);
  const std::vector<float> data{0.0f, 1.0f, 0, 0, 0, 1, 0, 0};
  const std::string folder = ::testing::TempDir() + "/gltf_external";
  std::filesystem::create_directories(folder + "/inner");
  {
    FILE* f = std::fopen((folder + "/chain.bin").c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fwrite(data.data(), sizeof(float), data.size(), f);
    std::fclose(f);
  }
  auto with_uri = [&](const std::string& uri) {
    std::string s = embedded;
    s.replace(start, end - start, uri);
    return s;
  };
  auto good = ImportGltf(Bytes(with_uri("chain.bin")), folder + "/chain.gltf");
  ASSERT_TRUE(good.ok()) << good.error().message;
  EXPECT_NEAR(RootAt(good->front(), good->front().motion.frame_count() - 1).x, 1.0, 1e-6);
  auto outside = ImportGltf(Bytes(with_uri("../chain.bin")), folder + "/inner/chain.gltf");
  EXPECT_FALSE(outside.ok());
  GltfImportOptions no_files;
  no_files.read_external_files = false;
  EXPECT_FALSE(ImportGltf(Bytes(with_uri("chain.bin")), folder + "/chain.gltf", no_files).ok());
}

TEST(NodeAnimation, SlerpTakesTheShorterArc) {
  QuatTrack track;
  track.times = {0.0, 1.0};
  const glm::dquat a = glm::angleAxis(0.1, glm::dvec3(0, 1, 0));
  const glm::dquat b = -glm::angleAxis(0.3, glm::dvec3(0, 1, 0));  // the same rotation as +
  track.values = {a, b};
  const glm::dquat mid = SampleTrack(track, 0.5);
  EXPECT_NEAR(glm::angle(mid), 0.2, 1e-9);
}

TEST(NodeAnimation, ChecksTracks) {
  const std::vector<double> times{0.0, 1.0, 1.0};
  EXPECT_EQ(CheckTrack(times, 3, Interpolation::kLinear), "key times are not increasing at key 2");
  EXPECT_EQ(CheckTrack(std::vector<double>{0.0, 1.0}, 2, Interpolation::kCubicSpline),
            "2 values for 2 keys (cubic spline: expected 3 per key)");
}

}  // namespace
}  // namespace mogra
