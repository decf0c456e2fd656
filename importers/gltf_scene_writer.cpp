// WriteSceneGlb: several characters and props in one .glb (layout in gltf_writer.h), built from
// the same pieces as the single-take writer (gltf_internal.h).
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "core/file_io.h"
#include "core/json_nesting.h"
#include "core/utf8.h"
#include "importers/gltf_internal.h"
#include "importers/gltf_writer.h"

namespace mogra {
namespace {

constexpr int kSphereRings = 12;              // latitude bands
constexpr int kSphereSegments = 24;           // longitude bands
constexpr double kFrameTimeTolerance = 1e-9;  // relative

// An unskinned UV sphere centred on the origin, wound counter-clockwise seen from outside, with
// no degenerate triangles at the poles.
gltf::MeshData Sphere(float radius) {
  gltf::MeshData mesh;
  for (int i = 0; i <= kSphereRings; ++i) {
    const double theta = std::numbers::pi * i / kSphereRings;  // 0 at +y
    for (int j = 0; j <= kSphereSegments; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / kSphereSegments;
      const glm::vec3 n(static_cast<float>(std::sin(theta) * std::cos(phi)),
                        static_cast<float>(std::cos(theta)),
                        static_cast<float>(std::sin(theta) * std::sin(phi)));
      mesh.normals.push_back(n);
      mesh.positions.push_back(radius * n);
    }
  }
  const auto vertex = [](int i, int j) {
    return static_cast<uint32_t>(i * (kSphereSegments + 1) + j);
  };
  const auto triangle = [&mesh](uint32_t a, uint32_t b, uint32_t c) {
    const glm::vec3& pa = mesh.positions[a];
    const glm::vec3 normal = glm::cross(mesh.positions[b] - pa, mesh.positions[c] - pa);
    const glm::vec3 centre = pa + mesh.positions[b] + mesh.positions[c];
    if (glm::dot(normal, centre) < 0.0f) std::swap(b, c);
    mesh.indices.insert(mesh.indices.end(), {a, b, c});
  };
  for (int i = 0; i < kSphereRings; ++i) {
    for (int j = 0; j < kSphereSegments; ++j) {
      const uint32_t a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1),
                     d = vertex(i, j + 1);
      if (i > 0) triangle(a, b, d);                 // the top band's upper edge is the pole
      if (i + 1 < kSphereRings) triangle(b, c, d);  // the bottom band's lower edge too
    }
  }
  return mesh;
}

using Json = nlohmann::json;

// Extras from a JSON object text; an empty text (or "{}") gives null: no "extras" written.
Result<Json> ParseExtras(const std::string& text, const std::string& owner) {
  if (text.empty()) return Json();
  if (Status nesting = CheckJsonNesting(text, "glTF scene export: the extras of " + owner);
      !nesting) {
    return nesting.error();
  }
  Json json;
  try {
    json = Json::parse(text);
  } catch (const std::exception& e) {
    return MakeError(ErrorCode::kInvalidInput,
                     "glTF scene export: the extras of " + owner + " are not JSON: " + e.what());
  }
  if (!json.is_object()) {
    return MakeError(ErrorCode::kInvalidInput,
                     "glTF scene export: the extras of " + owner + " must be a JSON object");
  }
  if (json.empty()) return Json();
  return json;
}

// Extras to set after tinygltf has written the file: tinygltf::Value cannot hold JSON null and
// writes empty arrays and objects as null, so the parsed texts go into the JSON chunk verbatim.
struct PendingExtras {
  Json scene;
  std::vector<std::pair<int, Json>> nodes;  // node index, extras
};

uint32_t ReadU32(const std::string& bytes, size_t at) {
  uint32_t value = 0;
  for (int k = 3; k >= 0; --k) value = (value << 8) | static_cast<unsigned char>(bytes[at + k]);
  return value;
}

void AppendU32(std::string& bytes, uint32_t value) {
  for (int k = 0; k < 4; ++k) bytes += static_cast<char>((value >> (8 * k)) & 0xFF);
}

// Rewrites the .glb's JSON chunk with the extras set; the binary chunk is kept as it is.
Result<std::string> InjectExtras(const std::string& glb, PendingExtras extras) {
  constexpr size_t kHeader = 12, kChunkHeader = 8;
  if (glb.size() < kHeader + kChunkHeader || ReadU32(glb, 16) != 0x4E4F534Au) {
    return MakeError(ErrorCode::kInternal, "glTF scene export: unexpected .glb from tinygltf");
  }
  const uint32_t json_length = ReadU32(glb, kHeader);
  if (kHeader + kChunkHeader + json_length > glb.size()) {
    return MakeError(ErrorCode::kInternal, "glTF scene export: truncated .glb from tinygltf");
  }
  std::string text;
  try {
    Json document = Json::parse(glb.substr(kHeader + kChunkHeader, json_length));
    if (!extras.scene.is_null()) document["scenes"][0]["extras"] = std::move(extras.scene);
    for (auto& [node, json] : extras.nodes) document["nodes"][node]["extras"] = std::move(json);
    text = document.dump();
  } catch (const std::exception& e) {
    return MakeError(ErrorCode::kInternal, std::string("glTF scene export: ") + e.what());
  }
  text.resize((text.size() + 3) & ~size_t{3}, ' ');
  const std::string_view rest = std::string_view(glb).substr(kHeader + kChunkHeader + json_length);
  const size_t total = kHeader + kChunkHeader + text.size() + rest.size();
  if (total > std::numeric_limits<uint32_t>::max()) {
    return MakeError(ErrorCode::kUnsupported,
                     "glTF scene export: the scene is too large for a .glb");
  }
  std::string out = glb.substr(0, 8);  // magic, version
  AppendU32(out, static_cast<uint32_t>(total));
  AppendU32(out, static_cast<uint32_t>(text.size()));
  AppendU32(out, 0x4E4F534Au);  // "JSON"
  out += text;
  out += rest;
  return out;
}

Error SceneError(const std::string& message) {
  return MakeError(ErrorCode::kInvalidInput, "glTF scene export: " + message);
}

// A character-level error of the shared writer, said about one character of the scene.
Error CharacterError(const Error& error, const std::string& name) {
  std::string_view message = error.message;
  constexpr std::string_view kPrefix = "glTF export: ";
  if (message.starts_with(kPrefix)) message.remove_prefix(kPrefix.size());
  return MakeError(error.code,
                   "glTF scene export: character '" + name + "': " + std::string(message));
}

Status CheckScene(std::span<const GltfCharacter> characters, std::span<const GltfProp> props,
                  double frame_time) {
  if (characters.empty() && props.empty()) return SceneError("no characters and no props");
  if (!(frame_time > 0.0 && std::isfinite(frame_time))) {
    return SceneError("the frame time must be positive, not " + std::to_string(frame_time));
  }
  for (const GltfCharacter& c : characters) {
    const std::string who = "character '" + c.name + "'";
    if (c.skeleton == nullptr) return SceneError(who + " has no skeleton");
    if (c.motion == nullptr) return SceneError(who + " has no motion");
    Status status = gltf::CheckCharacter(*c.skeleton, *c.motion);
    if (!status) return CharacterError(status.error(), c.name);
    const double ft = c.motion->frame_time();
    if (c.motion->frame_count() > 1 &&
        !(std::abs(ft - frame_time) <= kFrameTimeTolerance * frame_time)) {
      return SceneError(who + " has frame time " + std::to_string(ft) + " s, the scene " +
                        std::to_string(frame_time) + " s");
    }
  }
  for (const GltfProp& p : props) {
    const std::string who = "prop '" + p.name + "'";
    if (!(p.radius > 0.0f && std::isfinite(p.radius))) {
      return SceneError(who + " needs a positive radius");
    }
    if (p.positions.empty()) return SceneError(who + " has no positions");
    for (size_t f = 0; f < p.positions.size(); ++f) {
      const glm::vec3& x = p.positions[f];
      if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z)) {
        return SceneError(who + " has a non-finite position at frame " + std::to_string(f));
      }
    }
    if (p.positions.size() > std::numeric_limits<uint32_t>::max()) {
      return MakeError(ErrorCode::kUnsupported, "glTF scene export: " + who + " is too long");
    }
  }
  return Status::Ok();
}

// The prop's track on `frames` keys, holding its last position.
int AddPropTrack(tinygltf::Model& model, const GltfProp& prop, uint32_t frames) {
  std::vector<glm::vec3> values(frames, prop.positions.back());
  std::copy_n(prop.positions.begin(), std::min<size_t>(frames, prop.positions.size()),
              values.begin());
  return gltf::AddAccessor(model, gltf::Bytes(values), gltf::Floats(TINYGLTF_TYPE_VEC3, frames));
}

Result<std::string> BuildScene(std::span<const GltfCharacter> characters,
                               std::span<const GltfProp> props, double frame_time,
                               const GltfSceneOptions& options) {
  MOGRA_TRY(CheckScene(characters, props, frame_time));
  tinygltf::Model model = gltf::NewModel();
  const std::string scene_name = ValidUtf8(options.name);
  tinygltf::Scene scene;
  scene.name = scene_name;
  PendingExtras pending;
  Result<Json> scene_extras = ParseExtras(options.extras_json, "the scene");
  MOGRA_TRY(scene_extras);
  pending.scene = std::move(*scene_extras);

  uint32_t frames = 0;
  std::vector<int> first_joints;
  if (!characters.empty()) {
    gltf::BodyMaterials materials;
    for (const GltfCharacter& c : characters) {
      Result<Json> extras = ParseExtras(c.extras_json, "character '" + c.name + "'");
      MOGRA_TRY(extras);
      const std::string name = ValidUtf8(c.name);
      // A kit of its own: jersey and shorts materials named "<name>:jersey", "<name>:shorts";
      // skin and shoes stay shared.
      gltf::BodyMaterials own = materials;
      if (c.kit) {
        for (const auto& [surface, colour] : {std::pair{BodySurface::kJersey, c.kit->jersey},
                                              std::pair{BodySurface::kShorts, c.kit->shorts}}) {
          const auto k = static_cast<size_t>(surface);
          own.index[k] = -1;
          own.rgb[k] = {colour.r, colour.g, colour.b};
          own.name[k] = name + ":" + std::string(BodySurfaceName(surface));
        }
      }
      const gltf::CharacterNodes nodes =
          gltf::AddCharacter(model, *c.skeleton, *c.motion, name, name, own);
      for (BodySurface shared : {BodySurface::kSkin, BodySurface::kShoes}) {
        materials.index[static_cast<size_t>(shared)] = own.index[static_cast<size_t>(shared)];
      }
      if (!c.kit) materials = own;
      if (!extras->is_null()) pending.nodes.emplace_back(nodes.root, std::move(*extras));
      scene.nodes.insert(scene.nodes.end(), {nodes.root, nodes.mesh_node});
      first_joints.push_back(nodes.first_joint);
      frames = std::max(frames, c.motion->frame_count());
    }
  }
  std::vector<int> prop_nodes;
  if (!props.empty()) {
    const int material = gltf::AddMaterial(model, "prop", {1.0, 0.42, 0.05, 1.0});  // orange
    for (const GltfProp& p : props) {
      Result<Json> extras = ParseExtras(p.extras_json, "prop '" + p.name + "'");
      MOGRA_TRY(extras);
      const std::string name = ValidUtf8(p.name);
      tinygltf::Node node;
      node.name = name;
      node.mesh = gltf::AddMesh(model, gltf::Prefixed(name, "sphere"), Sphere(p.radius), material);
      const glm::vec3& x = p.positions.front();
      node.translation = {x.x, x.y, x.z};
      model.nodes.push_back(std::move(node));
      if (!extras->is_null()) {
        pending.nodes.emplace_back(static_cast<int>(model.nodes.size() - 1), std::move(*extras));
      }
      prop_nodes.push_back(static_cast<int>(model.nodes.size() - 1));
      scene.nodes.push_back(prop_nodes.back());
      frames = std::max(frames, static_cast<uint32_t>(p.positions.size()));
    }
  }
  model.scenes.push_back(std::move(scene));
  model.defaultScene = 0;
  if (!options.hold_shorter) {
    for (const GltfCharacter& c : characters) {
      if (c.motion->frame_count() != frames) {
        return SceneError("character '" + c.name + "' has " +
                          std::to_string(c.motion->frame_count()) + " frames, the scene " +
                          std::to_string(frames) + ": its last pose would be held");
      }
    }
    for (const GltfProp& p : props) {
      if (p.positions.size() != frames) {
        return SceneError("prop '" + p.name + "' has " + std::to_string(p.positions.size()) +
                          " positions, the scene " + std::to_string(frames) +
                          " frames: its last position would be held");
      }
    }
  }

  if (frames > 0) {
    Result<int> times = gltf::AddTimes(model, frames, frame_time);
    MOGRA_TRY(times);
    tinygltf::Animation animation;
    animation.name = scene_name;
    for (size_t i = 0; i < characters.size(); ++i) {
      const GltfCharacter& c = characters[i];
      Status status = gltf::AddCharacterChannels(model, animation, *times, frames, *c.skeleton,
                                                 *c.motion, first_joints[i]);
      if (!status) return CharacterError(status.error(), c.name);
    }
    for (size_t i = 0; i < props.size(); ++i) {
      gltf::AddChannel(animation, *times, AddPropTrack(model, props[i], frames), prop_nodes[i],
                       "translation");
    }
    if (!animation.channels.empty()) model.animations.push_back(std::move(animation));
  }
  Result<std::string> glb = gltf::SerializeGlb(model);
  MOGRA_TRY(glb);
  if (pending.scene.is_null() && pending.nodes.empty()) return glb;
  return InjectExtras(*glb, std::move(pending));
}

}  // namespace

Result<std::vector<unsigned char>> WriteSceneGlb(std::span<const GltfCharacter> characters,
                                                 std::span<const GltfProp> props, double frame_time,
                                                 const GltfSceneOptions& options) {
  Result<std::string> glb = BuildScene(characters, props, frame_time, options);
  if (!glb) return glb.error();
  return std::vector<unsigned char>(glb->begin(), glb->end());
}

Status WriteSceneGltfFile(const std::string& path, std::span<const GltfCharacter> characters,
                          std::span<const GltfProp> props, double frame_time,
                          const GltfSceneOptions& options) {
  Result<std::string> glb = BuildScene(characters, props, frame_time, options);
  if (!glb) return glb.error();
  return WriteFileAtomically(path, *glb);
}

}  // namespace mogra
