// Internal to mogra_importers: the glTF building blocks shared by the single-take writer
// (gltf_writer.cpp) and the scene writer (gltf_scene_writer.cpp). Not installed, not for callers
// outside importers/.
#pragma once

#include <tiny_gltf.h>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "body/body_mesh.h"
#include "core/motion.h"
#include "core/result.h"
#include "core/skeleton.h"

namespace mogra::gltf {

// Every accessor gets its own tightly packed buffer view in the one GLB buffer.
struct AccessorSpec {
  int component_type;
  int type;
  size_t count;
  int target;  // 0 (animation, skin data) or ARRAY_BUFFER / ELEMENT_ARRAY_BUFFER
};

inline AccessorSpec Floats(int type, size_t count, int target = 0) {
  return {TINYGLTF_COMPONENT_TYPE_FLOAT, type, count, target};
}

// Vertex data is copied as raw bytes, so the vectors must be packed floats.
static_assert(sizeof(glm::vec3) == 3 * sizeof(float));

template <class T>
std::span<const unsigned char> Bytes(const std::vector<T>& values) {
  return {reinterpret_cast<const unsigned char*>(values.data()), values.size() * sizeof(T)};
}

int AddAccessor(tinygltf::Model& model, std::span<const unsigned char> bytes,
                const AccessorSpec& spec, std::vector<double> min = {},
                std::vector<double> max = {});

// An empty model: asset "2.0" by "mogra", one (GLB) buffer.
tinygltf::Model NewModel();

// "prefix:name", or `name` when the prefix is empty.
std::string Prefixed(std::string_view prefix, std::string_view name);

// A triangle mesh; `joints` and `weights` (four per vertex) are empty for an unskinned mesh.
struct MeshData {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<uint16_t> joints;
  std::vector<float> weights;
  std::vector<uint32_t> indices;
};

// A matte metal-free material; returns its index.
int AddMaterial(tinygltf::Model& model, const std::string& name, const std::vector<double>& rgba);

// One mesh with one triangle primitive; returns the mesh index.
int AddMesh(tinygltf::Model& model, const std::string& name, const MeshData& data, int material);

// The materials of the body surfaces (body/body_mesh.h), created in a model on first use (named
// `name`, or the surface's name when that is empty, in the colour of `rgb`, linear) and shared by
// the characters that share this struct.
struct BodyMaterials {
  std::array<int, kBodySurfaceCount> index{-1, -1, -1, -1};
  // Matte stand-in colours, linear (glTF's baseColorFactor): warm skin (sRGB about #c6936f), a
  // light grey jersey, dark shorts, near-black shoes.
  std::array<std::array<double, 3>, kBodySurfaceCount> rgb{
      {{0.57, 0.29, 0.16}, {0.72, 0.72, 0.75}, {0.22, 0.23, 0.27}, {0.08, 0.08, 0.09}}};
  std::array<std::string, kBodySurfaceCount> name;
};
int BodyMaterial(tinygltf::Model& model, BodyMaterials& materials, BodySurface surface);

// One skinned character, appended at the end of model.nodes:
//   nodes [first_joint, first_joint + joint_count)  the joints, named Prefixed(prefix, joint);
//   node  mesh_node                                  the skinned body mesh "body" (a scene root);
//   node  root                                       named root_name, parent of the first joint.
// Adds the body mesh (BuildBodyMesh: its bind pose from `motion`; one primitive per surface,
// materials from `materials`) and the skin. The caller puts root and mesh_node in a scene.
struct CharacterNodes {
  int first_joint = 0;
  int mesh_node = 0;
  int root = 0;
};
CharacterNodes AddCharacter(tinygltf::Model& model, const Skeleton& skeleton, const Motion& motion,
                            const std::string& root_name, std::string_view prefix,
                            BodyMaterials& materials);

// The skeleton can be written and the motion matches it (kInvalidInput / kUnsupported).
Status CheckCharacter(const Skeleton& skeleton, const Motion& motion);

// Key times f × frame_time for f in [0, frames); frames > 0.
Result<int> AddTimes(tinygltf::Model& model, uint32_t frames, double frame_time);

void AddChannel(tinygltf::Animation& animation, int input, int output, int node, const char* path);

// The character's rotation and translation channels on `frames` keys (the `times` accessor),
// frames past the motion's end holding its last frame. Nothing for a motion without frames.
Status AddCharacterChannels(tinygltf::Model& model, tinygltf::Animation& animation, int times,
                            uint32_t frames, const Skeleton& skeleton, const Motion& motion,
                            int first_joint);

std::pair<std::vector<double>, std::vector<double>> Bounds(std::span<const glm::vec3> points);

// The .glb bytes; never throws.
Result<std::string> SerializeGlb(tinygltf::Model& model);
// The .gltf text: the same model as JSON, its buffer embedded as a base64 data URI; never throws.
Result<std::string> SerializeEmbeddedGltf(tinygltf::Model& model);

}  // namespace mogra::gltf
