// WriteSceneGlb: several skinned characters and a ball in one .glb (issue 6, scene.glb).
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "body/dialects.h"
#include "core/fk.h"
#include "core/take.h"
#include "importers/gltf_writer.h"
#include "tests/body/humanoid.h"
#include "tests/importers/tiny_take.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

using test::TinyTake;

tinygltf::Model Load(const std::vector<unsigned char>& glb) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string error, warning;
  EXPECT_TRUE(loader.LoadBinaryFromMemory(&model, &error, &warning, glb.data(),
                                          static_cast<unsigned>(glb.size())))
      << error;
  EXPECT_EQ(error, "");
  EXPECT_EQ(warning, "");
  return model;
}

template <class T>
std::vector<T> Read(const tinygltf::Model& model, int accessor_index) {
  const tinygltf::Accessor& accessor = model.accessors.at(accessor_index);
  const tinygltf::BufferView& view = model.bufferViews.at(accessor.bufferView);
  const size_t components = tinygltf::GetNumComponentsInType(accessor.type);
  EXPECT_EQ(sizeof(T), tinygltf::GetComponentSizeInBytes(accessor.componentType));
  std::vector<T> values(accessor.count * components);
  EXPECT_LE(values.size() * sizeof(T), view.byteLength);
  std::memcpy(values.data(),
              model.buffers[view.buffer].data.data() + view.byteOffset + accessor.byteOffset,
              values.size() * sizeof(T));
  return values;
}

// The JSON chunk of a .glb, parsed.
nlohmann::json GlbJson(const std::vector<unsigned char>& glb) {
  EXPECT_GE(glb.size(), 20u);
  if (glb.size() < 20) return {};
  uint32_t length = 0;
  std::memcpy(&length, glb.data() + 12, 4);  // little-endian, like the host
  EXPECT_EQ(length % 4, 0u);
  EXPECT_EQ(std::string(glb.begin() + 16, glb.begin() + 20), "JSON");
  uint32_t total = 0;
  std::memcpy(&total, glb.data() + 8, 4);
  EXPECT_EQ(total, glb.size());
  return nlohmann::json::parse(std::string(glb.begin() + 20, glb.begin() + 20 + length));
}

int FindNode(const tinygltf::Model& model, const std::string& name) {
  for (size_t i = 0; i < model.nodes.size(); ++i) {
    if (model.nodes[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

// The sampler animating `node`'s `path` in the only animation, or null.
const tinygltf::AnimationSampler* Sampler(const tinygltf::Model& model, int node,
                                          const std::string& path) {
  if (model.animations.size() != 1) return nullptr;
  const tinygltf::Animation& animation = model.animations[0];
  for (const tinygltf::AnimationChannel& channel : animation.channels) {
    if (channel.target_node == node && channel.target_path == path) {
      return &animation.samplers.at(channel.sampler);
    }
  }
  return nullptr;
}

// Two tiny takes of different lengths (the second displaced 3 m along x and re-posed) and a
// ball whose track is longer than both.
struct Fixture {
  Take a = TinyTake(4);
  Take b = TinyTake(6);
  std::vector<GltfCharacter> characters;
  std::vector<GltfProp> props;

  Fixture() {
    for (uint32_t f = 0; f < b.motion.frame_count(); ++f) {
      b.motion.frame(f)[0] += 3.0f;                          // Hips.Xposition, metres
      b.motion.frame(f)[4] = 10.0f * static_cast<float>(f);  // Hips.Xrotation, degrees
    }
    characters.push_back({"A1", &a.skeleton, &a.motion,
                          R"({"team": "offense", "symbols": [{"symbol": "dribble", "start": 0}]})",
                          std::nullopt});
    characters.push_back({"D<1>", &b.skeleton, &b.motion, "", std::nullopt});
    GltfProp ball;
    ball.name = "ball";
    for (int f = 0; f < 8; ++f) {
      ball.positions.emplace_back(0.1f * f, 1.0f + 0.05f * f * (7 - f), -0.2f * f);
    }
    ball.extras_json = R"({"events": [{"frame": 2, "type": "pass", "from": "A1", "to": "D<1>"}]})";
    props.push_back(std::move(ball));
  }
  double frame_time() const { return a.motion.frame_time(); }
};

TEST(GltfScene, NodesSkinsMeshesAndOneAnimation) {
  Fixture fx;
  const uint32_t joints = fx.a.skeleton.joint_count();
  auto glb = WriteSceneGlb(fx.characters, fx.props, fx.frame_time(),
                           {.name = "give_and_go", .extras_json = R"({"diagram": "give_and_go"})"});
  ASSERT_TRUE(glb.ok()) << glb.error().message;
  const tinygltf::Model model = Load(*glb);

  // Per character: joints + mesh node + root; then the ball.
  ASSERT_EQ(model.nodes.size(), 2 * (joints + 2) + 1);
  EXPECT_EQ(model.skins.size(), 2u);
  EXPECT_EQ(model.meshes.size(), 3u);
  // The body surfaces the characters show (the tiny skeleton has no arms: per-bone capsules, all
  // "jersey"), shared by both; then the ball's.
  ASSERT_EQ(model.materials.size(), 2u);
  EXPECT_EQ(model.materials[0].name, "jersey");
  EXPECT_EQ(model.materials[1].name, "prop");
  ASSERT_EQ(model.scenes.size(), 1u);
  EXPECT_EQ(model.scenes[0].name, "give_and_go");
  ASSERT_EQ(model.animations.size(), 1u);
  EXPECT_EQ(model.animations[0].name, "give_and_go");

  const std::string names[2] = {"A1", "D<1>"};
  std::vector<int> roots;
  for (int c = 0; c < 2; ++c) {
    const int first = c * static_cast<int>(joints + 2);
    for (uint32_t j = 0; j < joints; ++j) {
      EXPECT_EQ(model.nodes[first + j].name, names[c] + ":" + fx.a.skeleton.name(j));
    }
    const tinygltf::Node& mesh_node = model.nodes[first + joints];
    EXPECT_EQ(mesh_node.name, names[c] + ":body");
    EXPECT_EQ(mesh_node.skin, c);
    EXPECT_EQ(mesh_node.mesh, c);
    const tinygltf::Skin& skin = model.skins[c];
    ASSERT_EQ(skin.joints.size(), joints);
    for (uint32_t j = 0; j < joints; ++j) EXPECT_EQ(skin.joints[j], first + static_cast<int>(j));
    const int root = first + static_cast<int>(joints) + 1;
    EXPECT_EQ(model.nodes[root].name, names[c]);
    EXPECT_EQ(model.nodes[root].children, std::vector<int>{first});
    roots.push_back(root);
    // Every joint is animated (rotation), the hips also translated.
    for (uint32_t j = 0; j < joints; ++j) {
      EXPECT_NE(Sampler(model, first + static_cast<int>(j), "rotation"), nullptr);
    }
    EXPECT_NE(Sampler(model, first, "translation"), nullptr);
  }
  const int ball = FindNode(model, "ball");
  ASSERT_EQ(ball, static_cast<int>(model.nodes.size()) - 1);
  EXPECT_EQ(model.nodes[ball].mesh, 2);
  EXPECT_EQ(model.nodes[ball].skin, -1);
  EXPECT_EQ(model.meshes[2].name, "ball:sphere");
  EXPECT_EQ(model.meshes[2].primitives.at(0).material, 1);
  EXPECT_EQ(model.meshes[2].primitives.at(0).attributes.count("JOINTS_0"), 0u);
  EXPECT_EQ(model.scenes[0].nodes,
            (std::vector<int>{roots[0], roots[0] - 1, roots[1], roots[1] - 1, ball}));

  // 12 joint channels + 1 hips translation per character, 1 for the ball: one time accessor of
  // the longest track (8 frames).
  const tinygltf::Animation& animation = model.animations[0];
  EXPECT_EQ(animation.channels.size(), 2 * (joints + 1) + 1);
  for (const tinygltf::AnimationSampler& sampler : animation.samplers) {
    EXPECT_EQ(sampler.input, animation.samplers[0].input);
    EXPECT_EQ(model.accessors[sampler.output].count, 8u);
  }
  const std::vector<float> times = Read<float>(model, animation.samplers[0].input);
  ASSERT_EQ(times.size(), 8u);
  for (size_t f = 0; f < times.size(); ++f) {
    EXPECT_FLOAT_EQ(times[f], static_cast<float>(f * fx.frame_time()));
  }
}

TEST(GltfScene, BallKeyframesEqualTheInput) {
  Fixture fx;
  auto glb = WriteSceneGlb(fx.characters, fx.props, fx.frame_time());
  ASSERT_TRUE(glb.ok()) << glb.error().message;
  const tinygltf::Model model = Load(*glb);
  const int ball = FindNode(model, "ball");
  ASSERT_GE(ball, 0);
  const tinygltf::AnimationSampler* sampler = Sampler(model, ball, "translation");
  ASSERT_NE(sampler, nullptr);
  EXPECT_EQ(sampler->interpolation, "LINEAR");
  const std::vector<float> values = Read<float>(model, sampler->output);
  const std::vector<glm::vec3>& input = fx.props[0].positions;
  ASSERT_EQ(values.size(), 3 * input.size());
  for (size_t f = 0; f < input.size(); ++f) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(values[3 * f + k], input[f][k]) << f;
  }
  const std::vector<double>& rest = model.nodes[ball].translation;
  ASSERT_EQ(rest.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(static_cast<float>(rest[k]), input[0][k]);

  // The sphere has the requested radius.
  const int position =
      model.meshes.at(model.nodes[ball].mesh).primitives.at(0).attributes.at("POSITION");
  const std::vector<float> sphere = Read<float>(model, position);
  ASSERT_FALSE(sphere.empty());
  for (size_t i = 0; i + 2 < sphere.size(); i += 3) {
    const glm::vec3 p(sphere[i], sphere[i + 1], sphere[i + 2]);
    EXPECT_NEAR(glm::length(p), fx.props[0].radius, 1e-5f);
  }
}

TEST(GltfScene, ShorterMotionsHoldTheirLastPose) {
  Fixture fx;
  auto glb = WriteSceneGlb(fx.characters, fx.props, fx.frame_time());
  ASSERT_TRUE(glb.ok()) << glb.error().message;
  const tinygltf::Model model = Load(*glb);
  const uint32_t joints = fx.b.skeleton.joint_count();
  const int hips_b = static_cast<int>(joints + 2);
  const tinygltf::AnimationSampler* sampler = Sampler(model, hips_b, "translation");
  ASSERT_NE(sampler, nullptr);
  const std::vector<float> values = Read<float>(model, sampler->output);
  ASSERT_EQ(values.size(), 3u * 8);
  const Motion& motion = fx.b.motion;  // 6 frames
  for (uint32_t f = 0; f < 8; ++f) {
    const glm::vec3 t =
        LocalTranslation(fx.b.skeleton, 0, motion.frame(std::min(f, motion.frame_count() - 1)));
    for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(values[3 * f + k], t[k]) << "frame " << f;
  }
  EXPECT_FLOAT_EQ(values[0], 3.0f);  // the displacement made it through
}

// A synthesised scene asks for equal lengths: a shorter motion would be a held last pose.
TEST(GltfScene, EqualLengthsRefuseAHeldLastPose) {
  Fixture fx;
  GltfSceneOptions options;
  options.hold_shorter = false;
  auto glb = WriteSceneGlb(fx.characters, fx.props, fx.frame_time(), options);
  ASSERT_FALSE(glb.ok());
  EXPECT_NE(glb.error().message.find("its last pose would be held"), std::string::npos)
      << glb.error().message;
}

TEST(GltfScene, ExtrasRoundTrip) {
  Fixture fx;
  const std::string scene_extras =
      R"({"diagram": "give & go", "big": 4294967296, "neg": -3, "events": [], "none": {},
          "nested": {"list": [1, 2.5, true, null, "x<y", []]}})";
  auto glb = WriteSceneGlb(fx.characters, fx.props, fx.frame_time(),
                           {.name = "s", .extras_json = scene_extras});
  ASSERT_TRUE(glb.ok()) << glb.error().message;

  // Verbatim in the file, nulls and empty containers included.
  const nlohmann::json json = GlbJson(*glb);
  EXPECT_EQ(json["scenes"][0]["extras"], nlohmann::json::parse(scene_extras));
  const nlohmann::json& nodes = json["nodes"];
  const auto node_named = [&](const std::string& name) {
    for (const nlohmann::json& node : nodes) {
      if (node.value("name", "") == name) return node;
    }
    return nlohmann::json();
  };
  EXPECT_EQ(node_named("A1")["extras"], nlohmann::json::parse(fx.characters[0].extras_json));
  EXPECT_EQ(node_named("ball")["extras"], nlohmann::json::parse(fx.props[0].extras_json));
  EXPECT_FALSE(node_named("D<1>").contains("extras"));  // no text, no extras
  EXPECT_FALSE(node_named("A1:Hips").contains("extras"));

  // And through tinygltf's reader (which itself drops nulls).
  const tinygltf::Model model = Load(*glb);
  const tinygltf::Node& a1 = model.nodes.at(FindNode(model, "A1"));
  ASSERT_TRUE(a1.extras.IsObject());
  EXPECT_EQ(a1.extras.Get("team").Get<std::string>(), "offense");
  const tinygltf::Value& symbols = a1.extras.Get("symbols");
  ASSERT_TRUE(symbols.IsArray());
  ASSERT_EQ(symbols.ArrayLen(), 1u);
  EXPECT_EQ(symbols.Get(0).Get("symbol").Get<std::string>(), "dribble");
  EXPECT_EQ(symbols.Get(0).Get("start").GetNumberAsInt(), 0);
  EXPECT_EQ(model.nodes.at(FindNode(model, "D<1>")).extras.Type(), tinygltf::NULL_TYPE);
  const tinygltf::Value& event =
      model.nodes.at(FindNode(model, "ball")).extras.Get("events").Get(0);
  EXPECT_EQ(event.Get("frame").GetNumberAsInt(), 2);
  EXPECT_EQ(event.Get("to").Get<std::string>(), "D<1>");
  EXPECT_EQ(model.scenes.at(0).extras.Get("diagram").Get<std::string>(), "give & go");

  // The binary chunk survived the rewrite: the ball track still reads back.
  const int ball = FindNode(model, "ball");
  const tinygltf::AnimationSampler* sampler = Sampler(model, ball, "translation");
  ASSERT_NE(sampler, nullptr);
  const std::vector<float> values = Read<float>(model, sampler->output);
  ASSERT_EQ(values.size(), 3 * fx.props[0].positions.size());
  EXPECT_EQ(values[3 * 5 + 1], fx.props[0].positions[5].y);
}

TEST(GltfScene, EmptyExtrasObjectWritesNone) {
  Fixture fx;
  fx.characters[0].extras_json = "{}";
  auto glb =
      WriteSceneGlb(fx.characters, fx.props, fx.frame_time(), {.name = "s", .extras_json = " {} "});
  ASSERT_TRUE(glb.ok()) << glb.error().message;
  const nlohmann::json json = GlbJson(*glb);
  EXPECT_FALSE(json["scenes"][0].contains("extras"));
  for (const nlohmann::json& node : json["nodes"]) {
    EXPECT_EQ(node.contains("extras"), node.value("name", "") == "ball");
  }
}

TEST(GltfScene, PropsOnlyAndCharactersOnly) {
  Fixture fx;
  auto ball_only = WriteSceneGlb({}, fx.props, 0.04);
  ASSERT_TRUE(ball_only.ok()) << ball_only.error().message;
  const tinygltf::Model balls = Load(*ball_only);
  EXPECT_EQ(balls.nodes.size(), 1u);
  EXPECT_EQ(balls.skins.size(), 0u);
  ASSERT_EQ(balls.materials.size(), 1u);
  EXPECT_EQ(balls.materials[0].name, "prop");

  auto players = WriteSceneGlb(fx.characters, {}, fx.frame_time());
  ASSERT_TRUE(players.ok()) << players.error().message;
  const tinygltf::Model model = Load(*players);
  EXPECT_EQ(model.skins.size(), 2u);
  ASSERT_EQ(model.animations.size(), 1u);
  EXPECT_EQ(model.accessors[model.animations[0].samplers[0].input].count, 6u);  // the longest
}

TEST(GltfScene, WritesTheFileAtomically) {
  Fixture fx;
  test::TempDir dir;
  const std::string path = (dir / "scene.glb").string();
  ASSERT_TRUE(WriteSceneGltfFile(path, fx.characters, fx.props, fx.frame_time()).ok());
  const std::string bytes = test::ReadTextFile(path);
  auto glb = WriteSceneGlb(fx.characters, fx.props, fx.frame_time());
  ASSERT_TRUE(glb.ok());
  EXPECT_EQ(bytes, std::string(glb->begin(), glb->end()));
  EXPECT_EQ(bytes.substr(0, 4), "glTF");
}

void ExpectInvalid(const Result<std::vector<unsigned char>>& result, const std::string& part) {
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::kInvalidInput) << result.error().message;
  EXPECT_NE(result.error().message.find(part), std::string::npos) << result.error().message;
}

TEST(GltfScene, RejectsBadInput) {
  Fixture fx;
  const double dt = fx.frame_time();
  ExpectInvalid(WriteSceneGlb({}, {}, dt), "no characters and no props");
  ExpectInvalid(WriteSceneGlb(fx.characters, fx.props, 0.0), "frame time");
  ExpectInvalid(WriteSceneGlb(fx.characters, fx.props, -1.0), "frame time");
  ExpectInvalid(WriteSceneGlb(fx.characters, fx.props, std::nan("")), "frame time");
  ExpectInvalid(WriteSceneGlb(fx.characters, fx.props, 2 * dt), "'A1' has frame time");

  auto characters = fx.characters;
  characters[1].skeleton = nullptr;
  ExpectInvalid(WriteSceneGlb(characters, fx.props, dt), "'D<1>' has no skeleton");
  characters = fx.characters;
  characters[0].motion = nullptr;
  ExpectInvalid(WriteSceneGlb(characters, fx.props, dt), "'A1' has no motion");

  const Motion narrow(2, 3, dt, std::vector<float>(6, 0.0f));
  characters = fx.characters;
  characters[1].motion = &narrow;
  ExpectInvalid(WriteSceneGlb(characters, fx.props, dt), "character 'D<1>': the motion has 3");

  characters = fx.characters;
  characters[0].extras_json = "{\"unterminated\": ";
  ExpectInvalid(WriteSceneGlb(characters, fx.props, dt), "extras of character 'A1' are not JSON");
  characters[0].extras_json = "[1, 2]";
  ExpectInvalid(WriteSceneGlb(characters, fx.props, dt), "must be a JSON object");

  auto props = fx.props;
  props[0].positions.clear();
  ExpectInvalid(WriteSceneGlb(fx.characters, props, dt), "prop 'ball' has no positions");
  props = fx.props;
  props[0].positions[3].y = std::nanf("");
  ExpectInvalid(WriteSceneGlb(fx.characters, props, dt), "non-finite position at frame 3");
  props = fx.props;
  props[0].radius = 0.0f;
  ExpectInvalid(WriteSceneGlb(fx.characters, props, dt), "positive radius");
  props = fx.props;
  props[0].extras_json = "\"just a string\"";
  ExpectInvalid(WriteSceneGlb(fx.characters, props, dt), "extras of prop 'ball'");
  ExpectInvalid(WriteSceneGlb(fx.characters, fx.props, dt, {.name = "s", .extras_json = "nope"}),
                "extras of the scene");
  std::string deep;
  for (int i = 0; i < 100; ++i) deep += "{\"a\": ";
  deep += "1";
  for (int i = 0; i < 100; ++i) deep += "}";
  ExpectInvalid(WriteSceneGlb(fx.characters, fx.props, dt, {.name = "s", .extras_json = deep}),
                "JSON nested deeper than 64 levels");
}

TEST(GltfScene, SingleTakeLayoutIsUnchanged) {
  // The shared internals must keep WriteGlb's documented layout.
  const Take take = TinyTake(3);
  auto glb = WriteGlb(take.skeleton, take.motion, {.name = "tiny"});
  ASSERT_TRUE(glb.ok());
  const tinygltf::Model model = Load(*glb);
  const uint32_t n = take.skeleton.joint_count();
  ASSERT_EQ(model.nodes.size(), n + 2);
  for (uint32_t j = 0; j < n; ++j) EXPECT_EQ(model.nodes[j].name, take.skeleton.name(j));
  EXPECT_EQ(model.nodes[n].name, "body");
  EXPECT_EQ(model.nodes[n + 1].name, "tiny");
  EXPECT_EQ(model.skins.at(0).name, "skeleton");
  EXPECT_EQ(model.scenes.at(0).nodes,
            (std::vector<int>{static_cast<int>(n + 1), static_cast<int>(n)}));
}

// A character with a kit gets jersey and shorts materials of its own ("<name>:jersey",
// "<name>:shorts") in its colours; skin and shoes stay shared with everybody, and the characters
// without a kit share the stand-in "jersey" and "shorts".
TEST(GltfScene, KitsGiveEachCharacterItsOwnJerseyAndShorts) {
  const Skeleton skeleton = test::Humanoid(*JointNaming::Builtin().Find("cmu"));
  const Motion motion(2, skeleton.channel_count(), 1.0 / 30.0,
                      std::vector<float>(2 * skeleton.channel_count(), 0.0f));
  const GltfKit red{{0.672f, 0.020f, 0.022f}, {0.30f, 0.01f, 0.01f}};
  const GltfKit blue{{0.013f, 0.184f, 0.456f}, {0.005f, 0.08f, 0.2f}};
  const std::vector<GltfCharacter> characters = {
      {"A1", &skeleton, &motion, "", red},
      {"D1", &skeleton, &motion, "", blue},
      {"X", &skeleton, &motion, "", std::nullopt},
  };
  auto glb = WriteSceneGlb(characters, {}, motion.frame_time());
  ASSERT_TRUE(glb.ok()) << glb.error().message;
  const tinygltf::Model model = Load(*glb);
  ASSERT_EQ(model.meshes.size(), 3u);
  const auto colour_of = [&](int mesh, const std::string& name) -> std::vector<double> {
    for (const tinygltf::Primitive& primitive : model.meshes[mesh].primitives) {
      const tinygltf::Material& material = model.materials.at(primitive.material);
      if (material.name == name) return material.pbrMetallicRoughness.baseColorFactor;
    }
    ADD_FAILURE() << "mesh " << mesh << " has no material " << name;
    return {};
  };
  const auto near = [](const std::vector<double>& rgba, glm::vec3 rgb) {
    return rgba.size() == 4 && std::abs(rgba[0] - rgb.r) < 1e-6 &&
           std::abs(rgba[1] - rgb.g) < 1e-6 && std::abs(rgba[2] - rgb.b) < 1e-6;
  };
  EXPECT_TRUE(near(colour_of(0, "A1:jersey"), red.jersey));
  EXPECT_TRUE(near(colour_of(0, "A1:shorts"), red.shorts));
  EXPECT_TRUE(near(colour_of(1, "D1:jersey"), blue.jersey));
  EXPECT_TRUE(near(colour_of(1, "D1:shorts"), blue.shorts));
  colour_of(2, "jersey");
  colour_of(2, "shorts");
  // skin, shoes (shared), then two kits of two, then the stand-in jersey and shorts: 8.
  EXPECT_EQ(model.materials.size(), 8u);
  std::set<int> skin;
  for (int mesh = 0; mesh < 3; ++mesh) {
    for (const tinygltf::Primitive& primitive : model.meshes[mesh].primitives) {
      const std::string& name = model.materials.at(primitive.material).name;
      if (name == "skin" || name == "shoes") skin.insert(primitive.material);
    }
  }
  EXPECT_EQ(skin.size(), 2u);  // one skin and one shoes material for the three characters
}

}  // namespace
}  // namespace mogra
