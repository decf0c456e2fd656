#include "importers/gltf_writer.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <map>
#include <span>
#include <sstream>
#include <string_view>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include "core/file_io.h"
#include "core/fk.h"
#include "core/skeleton_tree.h"
#include "core/utf8.h"
#include "importers/gltf_internal.h"

namespace mogra::gltf {
namespace {

void AddJointNodes(tinygltf::Model& model, const Skeleton& skeleton, std::string_view prefix) {
  const auto first = static_cast<int>(model.nodes.size());
  model.nodes.resize(model.nodes.size() + skeleton.joint_count());
  for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
    tinygltf::Node& node = model.nodes[first + j];
    node.name = Prefixed(prefix, ValidUtf8(skeleton.name(j)));
    const glm::vec3& t = skeleton.offset(j);
    if (t != glm::vec3(0.0f)) node.translation = {t.x, t.y, t.z};
    const int32_t p = skeleton.parent(j);
    if (p >= 0) model.nodes[first + p].children.push_back(first + static_cast<int>(j));
  }
}

int AddIndices(tinygltf::Model& model, const std::vector<uint32_t>& indices, size_t vertices) {
  AccessorSpec spec{TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, indices.size(),
                    TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER};
  if (vertices > std::numeric_limits<uint16_t>::max()) {
    return AddAccessor(model, Bytes(indices), spec);
  }
  const std::vector<uint16_t> narrow(indices.begin(), indices.end());
  spec.component_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  return AddAccessor(model, Bytes(narrow), spec);
}

tinygltf::Primitive AddPrimitive(tinygltf::Model& model, const MeshData& mesh, int material) {
  const size_t n = mesh.positions.size();
  auto [lo, hi] = Bounds(mesh.positions);
  const int vertex = TINYGLTF_TARGET_ARRAY_BUFFER;
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.attributes["POSITION"] =
      AddAccessor(model, Bytes(mesh.positions), Floats(TINYGLTF_TYPE_VEC3, n, vertex),
                  std::move(lo), std::move(hi));
  primitive.attributes["NORMAL"] =
      AddAccessor(model, Bytes(mesh.normals), Floats(TINYGLTF_TYPE_VEC3, n, vertex));
  if (!mesh.joints.empty()) {
    primitive.attributes["JOINTS_0"] =
        AddAccessor(model, Bytes(mesh.joints),
                    {TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, n, vertex});
    primitive.attributes["WEIGHTS_0"] =
        AddAccessor(model, Bytes(mesh.weights), Floats(TINYGLTF_TYPE_VEC4, n, vertex));
  }
  primitive.indices = AddIndices(model, mesh.indices, n);
  primitive.material = material;
  return primitive;
}

// Inverse bind matrices: the inverse of each joint's global transform in the bind pose.
int AddInverseBindMatrices(tinygltf::Model& model, const BodyMesh& body) {
  std::vector<float> matrices;
  matrices.reserve(body.bind_positions.size() * 16);
  for (size_t j = 0; j < body.bind_positions.size(); ++j) {
    const glm::mat3 r = glm::mat3_cast(glm::conjugate(glm::normalize(body.bind_rotations[j])));
    const glm::vec3 t = -(r * body.bind_positions[j]);
    // Column-major, as glTF stores MAT4.
    matrices.insert(matrices.end(), {r[0][0], r[0][1], r[0][2], 0, r[1][0], r[1][1], r[1][2], 0,
                                     r[2][0], r[2][1], r[2][2], 0, t.x, t.y, t.z, 1});
  }
  return AddAccessor(model, Bytes(matrices),
                     Floats(TINYGLTF_TYPE_MAT4, body.bind_positions.size()));
}

// The body as one mesh: one primitive per surface shown, all sharing the vertex accessors.
int AddBodyMesh(tinygltf::Model& model, const std::string& name, const BodyMesh& body,
                BodyMaterials& materials) {
  const size_t n = body.positions.size();
  auto [lo, hi] = Bounds(body.positions);
  const int vertex = TINYGLTF_TARGET_ARRAY_BUFFER;
  std::map<std::string, int> attributes;
  attributes["POSITION"] =
      AddAccessor(model, Bytes(body.positions), Floats(TINYGLTF_TYPE_VEC3, n, vertex),
                  std::move(lo), std::move(hi));
  attributes["NORMAL"] =
      AddAccessor(model, Bytes(body.normals), Floats(TINYGLTF_TYPE_VEC3, n, vertex));
  attributes["JOINTS_0"] =
      AddAccessor(model, Bytes(body.joints),
                  {TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, n, vertex});
  attributes["WEIGHTS_0"] =
      AddAccessor(model, Bytes(body.weights), Floats(TINYGLTF_TYPE_VEC4, n, vertex));
  tinygltf::Mesh mesh;
  mesh.name = name;
  for (size_t k = 0; k < kBodySurfaceCount; ++k) {
    if (body.triangles[k].empty()) continue;
    tinygltf::Primitive primitive;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    primitive.attributes = attributes;
    primitive.indices = AddIndices(model, body.triangles[k], n);
    primitive.material = BodyMaterial(model, materials, static_cast<BodySurface>(k));
    mesh.primitives.push_back(std::move(primitive));
  }
  model.meshes.push_back(std::move(mesh));
  return static_cast<int>(model.meshes.size() - 1);
}

// Frame f of the motion, or its last frame past the end.
std::span<const float> HeldFrame(const Motion& motion, uint32_t f) {
  return motion.frame(std::min(f, motion.frame_count() - 1));
}

// Unit quaternions whose sign follows the previous frame, so LINEAR interpolation (which does
// not take the short way by itself in every viewer) never swings the long way round.
Result<int> AddRotations(tinygltf::Model& model, const Skeleton& skeleton, const Motion& motion,
                         uint32_t joint, uint32_t frames) {
  std::vector<float> values;
  values.reserve(static_cast<size_t>(frames) * 4);
  glm::quat previous(1.0f, 0.0f, 0.0f, 0.0f);
  for (uint32_t f = 0; f < frames; ++f) {
    glm::quat q = LocalRotation(skeleton, joint, HeldFrame(motion, f));
    const float length = glm::length(q);
    if (!(length > 0.0f) || !std::isfinite(length)) {
      return MakeError(ErrorCode::kInvalidInput, "glTF export: joint '" + skeleton.name(joint) +
                                                     "' has a non-finite rotation at frame " +
                                                     std::to_string(f));
    }
    q /= length;
    if (f > 0 && glm::dot(q, previous) < 0.0f) q = -q;
    previous = q;
    values.insert(values.end(), {q.x, q.y, q.z, q.w});
  }
  return AddAccessor(model, Bytes(values), Floats(TINYGLTF_TYPE_VEC4, frames));
}

Result<int> AddTranslations(tinygltf::Model& model, const Skeleton& skeleton, const Motion& motion,
                            uint32_t joint, uint32_t frames) {
  std::vector<float> values;
  values.reserve(static_cast<size_t>(frames) * 3);
  for (uint32_t f = 0; f < frames; ++f) {
    const glm::vec3 t = LocalTranslation(skeleton, joint, HeldFrame(motion, f));
    if (!std::isfinite(t.x) || !std::isfinite(t.y) || !std::isfinite(t.z)) {
      return MakeError(ErrorCode::kInvalidInput, "glTF export: joint '" + skeleton.name(joint) +
                                                     "' has a non-finite position at frame " +
                                                     std::to_string(f));
    }
    values.insert(values.end(), {t.x, t.y, t.z});
  }
  return AddAccessor(model, Bytes(values), Floats(TINYGLTF_TYPE_VEC3, frames));
}

}  // namespace

int AddAccessor(tinygltf::Model& model, std::span<const unsigned char> bytes,
                const AccessorSpec& spec, std::vector<double> min, std::vector<double> max) {
  std::vector<unsigned char>& data = model.buffers[0].data;
  data.resize((data.size() + 3) & ~size_t{3}, 0);  // views start 4-byte aligned
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = bytes.size();
  view.target = spec.target;
  data.insert(data.end(), bytes.begin(), bytes.end());
  model.bufferViews.push_back(std::move(view));

  tinygltf::Accessor accessor;
  accessor.bufferView = static_cast<int>(model.bufferViews.size() - 1);
  accessor.componentType = spec.component_type;
  accessor.type = spec.type;
  accessor.count = spec.count;
  accessor.minValues = std::move(min);
  accessor.maxValues = std::move(max);
  model.accessors.push_back(std::move(accessor));
  return static_cast<int>(model.accessors.size() - 1);
}

tinygltf::Model NewModel() {
  tinygltf::Model model;
  model.asset.generator = "mogra";
  model.asset.version = "2.0";
  model.buffers.emplace_back();
  return model;
}

std::string Prefixed(std::string_view prefix, std::string_view name) {
  if (prefix.empty()) return std::string(name);
  std::string out(prefix);
  out += ':';
  out += name;
  return out;
}

std::pair<std::vector<double>, std::vector<double>> Bounds(std::span<const glm::vec3> points) {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
  for (const glm::vec3& p : points) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  return {{lo.x, lo.y, lo.z}, {hi.x, hi.y, hi.z}};
}

int AddMaterial(tinygltf::Model& model, const std::string& name, const std::vector<double>& rgba) {
  tinygltf::Material material;
  material.name = name;
  material.pbrMetallicRoughness.baseColorFactor = rgba;
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = 0.8;
  model.materials.push_back(std::move(material));
  return static_cast<int>(model.materials.size() - 1);
}

int AddMesh(tinygltf::Model& model, const std::string& name, const MeshData& data, int material) {
  tinygltf::Mesh mesh;
  mesh.name = name;
  mesh.primitives.push_back(AddPrimitive(model, data, material));
  model.meshes.push_back(std::move(mesh));
  return static_cast<int>(model.meshes.size() - 1);
}

int BodyMaterial(tinygltf::Model& model, BodyMaterials& materials, BodySurface surface) {
  int& index = materials.index[static_cast<size_t>(surface)];
  if (index >= 0) return index;
  const auto& rgb = materials.rgb[static_cast<size_t>(surface)];
  const std::string& name = materials.name[static_cast<size_t>(surface)];
  index = AddMaterial(model, name.empty() ? std::string(BodySurfaceName(surface)) : name,
                      {rgb[0], rgb[1], rgb[2], 1.0});
  return index;
}

CharacterNodes AddCharacter(tinygltf::Model& model, const Skeleton& skeleton, const Motion& motion,
                            const std::string& root_name, std::string_view prefix,
                            BodyMaterials& materials) {
  CharacterNodes nodes;
  nodes.first_joint = static_cast<int>(model.nodes.size());
  AddJointNodes(model, skeleton, prefix);
  const BodyMesh body = BuildBodyMesh(skeleton, motion);
  const int mesh = AddBodyMesh(model, Prefixed(prefix, "body"), body, materials);

  tinygltf::Skin skin;
  skin.name = Prefixed(prefix, "skeleton");
  skin.skeleton = nodes.first_joint;
  skin.inverseBindMatrices = AddInverseBindMatrices(model, body);
  skin.joints.resize(skeleton.joint_count());
  for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
    skin.joints[j] = nodes.first_joint + static_cast<int>(j);
  }
  model.skins.push_back(std::move(skin));

  // A scene root of its own: a skinned mesh ignores its parents' transforms, so the validator
  // warns (NODE_SKINNED_MESH_NON_ROOT) when it has any, even an identity.
  tinygltf::Node mesh_node;
  mesh_node.name = Prefixed(prefix, "body");
  mesh_node.mesh = mesh;
  mesh_node.skin = static_cast<int>(model.skins.size() - 1);
  model.nodes.push_back(std::move(mesh_node));
  nodes.mesh_node = static_cast<int>(model.nodes.size() - 1);

  tinygltf::Node root;
  root.name = root_name;
  root.children = {nodes.first_joint};
  model.nodes.push_back(std::move(root));
  nodes.root = static_cast<int>(model.nodes.size() - 1);
  return nodes;
}

Result<int> AddTimes(tinygltf::Model& model, uint32_t frames, double frame_time) {
  if (frames > 1 && !(frame_time > 0.0 && std::isfinite(frame_time))) {
    return MakeError(ErrorCode::kInvalidInput, "glTF export needs a positive frame time");
  }
  std::vector<float> times(frames);
  for (uint32_t f = 0; f < frames; ++f) {
    times[f] = static_cast<float>(f * frame_time);
    // glTF key times must strictly increase; float32 runs out of resolution on very long takes.
    if (f > 0 && !(times[f] > times[f - 1])) {
      return MakeError(ErrorCode::kUnsupported,
                       "glTF export: frame " + std::to_string(f) +
                           " has the same 32-bit float time as the previous frame");
    }
  }
  return AddAccessor(model, Bytes(times), Floats(TINYGLTF_TYPE_SCALAR, frames), {times.front()},
                     {times.back()});
}

void AddChannel(tinygltf::Animation& animation, int input, int output, int node, const char* path) {
  tinygltf::AnimationSampler sampler;
  sampler.input = input;
  sampler.output = output;
  sampler.interpolation = "LINEAR";
  animation.samplers.push_back(std::move(sampler));
  tinygltf::AnimationChannel channel;
  channel.sampler = static_cast<int>(animation.samplers.size() - 1);
  channel.target_node = node;
  channel.target_path = path;
  animation.channels.push_back(std::move(channel));
}

Status AddCharacterChannels(tinygltf::Model& model, tinygltf::Animation& animation, int times,
                            uint32_t frames, const Skeleton& skeleton, const Motion& motion,
                            int first_joint) {
  if (motion.frame_count() == 0) return Status::Ok();
  for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
    const int node = first_joint + static_cast<int>(j);
    Result<int> rotations = AddRotations(model, skeleton, motion, j, frames);
    MOGRA_TRY(rotations);
    AddChannel(animation, times, *rotations, node, "rotation");
    if (!skeleton.channels(j).has_position()) continue;
    Result<int> translations = AddTranslations(model, skeleton, motion, j, frames);
    MOGRA_TRY(translations);
    AddChannel(animation, times, *translations, node, "translation");
  }
  return Status::Ok();
}

Status CheckCharacter(const Skeleton& skeleton, const Motion& motion) {
  if (skeleton.joint_count() == 0) {
    return MakeError(ErrorCode::kInvalidInput, "glTF export: the skeleton has no joints");
  }
  if (motion.channel_count() != skeleton.channel_count()) {
    return MakeError(ErrorCode::kInvalidInput,
                     "glTF export: the motion has " + std::to_string(motion.channel_count()) +
                         " channels but the skeleton " + std::to_string(skeleton.channel_count()));
  }
  // JOINTS_0 is written as UNSIGNED_SHORT.
  if (skeleton.joint_count() > std::numeric_limits<uint16_t>::max()) {
    return MakeError(ErrorCode::kUnsupported, "glTF export supports at most 65535 joints");
  }
  return Status::Ok();
}

namespace {

// tinygltf reports failures through nlohmann::json exceptions; none may leave this module.
Result<std::string> Serialize(tinygltf::Model& model, bool binary) {
  try {
    std::ostringstream stream(std::ios::out | std::ios::binary);
    tinygltf::TinyGLTF writer;
    // To a stream, tinygltf writes a text file's buffers as data: URIs: one self-contained .gltf.
    if (!writer.WriteGltfSceneToStream(&model, stream, /*prettyPrint=*/!binary,
                                       /*writeBinary=*/binary) ||
        !stream) {
      return MakeError(ErrorCode::kInternal, "glTF export: tinygltf could not write the model");
    }
    return std::move(stream).str();
  } catch (const std::exception& e) {
    return MakeError(ErrorCode::kInternal, std::string("glTF export: ") + e.what());
  }
}

}  // namespace

Result<std::string> SerializeGlb(tinygltf::Model& model) {
  std::vector<unsigned char>& data = model.buffers[0].data;
  data.resize((data.size() + 3) & ~size_t{3}, 0);
  // GLB chunk lengths are 32-bit; leave room for the JSON chunk and headers.
  if (data.size() > std::numeric_limits<uint32_t>::max() / 2) {
    return MakeError(ErrorCode::kUnsupported, "glTF export: the take is too large for a .glb");
  }
  return Serialize(model, true);
}

Result<std::string> SerializeEmbeddedGltf(tinygltf::Model& model) {
  return Serialize(model, false);
}

}  // namespace mogra::gltf

namespace mogra {
namespace {

Result<std::string> BuildGltf(const Skeleton& skeleton, const Motion& motion,
                              const GltfOptions& options, bool binary) {
  MOGRA_TRY(gltf::CheckCharacter(skeleton, motion));
  tinygltf::Model model = gltf::NewModel();
  const std::string name = ValidUtf8(options.name);
  gltf::BodyMaterials materials;
  const gltf::CharacterNodes nodes =
      gltf::AddCharacter(model, skeleton, motion, name, "", materials);
  tinygltf::Scene scene;
  scene.name = name;
  scene.nodes = {nodes.root, nodes.mesh_node};
  model.scenes.push_back(std::move(scene));
  model.defaultScene = 0;

  if (motion.frame_count() > 0) {  // an accessor cannot be empty
    Result<int> times = gltf::AddTimes(model, motion.frame_count(), motion.frame_time());
    MOGRA_TRY(times);
    tinygltf::Animation animation;
    animation.name = name;
    MOGRA_TRY(gltf::AddCharacterChannels(model, animation, *times, motion.frame_count(), skeleton,
                                         motion, nodes.first_joint));
    model.animations.push_back(std::move(animation));
  }
  return binary ? gltf::SerializeGlb(model) : gltf::SerializeEmbeddedGltf(model);
}

}  // namespace

bool IsGltfTextPath(const std::string& path) {
  if (path.size() < 5) return false;
  std::string extension = path.substr(path.size() - 5);
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension == ".gltf";
}

Result<std::vector<unsigned char>> WriteGlb(const Skeleton& skeleton, const Motion& motion,
                                            const GltfOptions& options) {
  Result<std::string> glb = BuildGltf(skeleton, motion, options, true);
  if (!glb) return glb.error();
  return std::vector<unsigned char>(glb->begin(), glb->end());
}

Status WriteGltfFile(const std::string& path, const Skeleton& skeleton, const Motion& motion,
                     const GltfOptions& options) {
  Result<std::string> bytes = BuildGltf(skeleton, motion, options, !IsGltfTextPath(path));
  if (!bytes) return bytes.error();
  return WriteFileAtomically(path, *bytes);
}

}  // namespace mogra
