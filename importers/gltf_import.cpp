#include "importers/gltf_import.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string_view>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include "core/json_nesting.h"
#include "importers/node_animation.h"
#include "importers/take_builder.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;

// Bounds on what one file may ask for, far above any capture: an accessor's elements, the
// frames of one take and frames × joints of one take.
constexpr size_t kMaxAccessorCount = size_t{1} << 26;
constexpr uint32_t kMaxFrames = 1u << 22;
constexpr size_t kMaxSamples = size_t{1} << 24;

class GltfReader {
 public:
  GltfReader(const tinygltf::Model& model, std::string path, const GltfImportOptions& options)
      : model_(model), path_(std::move(path)), options_(options) {}

  Result<std::vector<Take>> Run();

 private:
  Error Fail(const std::string& pointer, const std::string& what,
             ErrorCode code = ErrorCode::kInvalidInput) const {
    return MakeError(code, path_ + ":" + pointer + ": " + what);
  }
  void Warn(const std::string& pointer, const std::string& what) {
    warnings_.push_back(path_ + ":" + pointer + ": " + what);
  }
  Result<std::vector<double>> ReadAccessor(int index, int type, bool normalized_ok,
                                           const std::string& user);
  Result<NodeHierarchy> ReadNodes();
  Status ReadAnimation(size_t index, NodeAnimation& out);
  void WarnScales(const std::vector<ScaleIssue>& issues, const std::string& where);
  Result<std::vector<Take>> SkinTakes(size_t skin_index, const NodeHierarchy& hierarchy,
                                      const std::vector<NodeAnimation>& animations,
                                      bool several_skins);

  const tinygltf::Model& model_;
  std::string path_;
  const GltfImportOptions& options_;
  std::vector<std::string> warnings_;
  std::vector<char> scale_warned_;
};

std::string FormatVec(const glm::dvec3& v) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.6g, %.6g, %.6g)", v.x, v.y, v.z);
  return buffer;
}

std::string Pointer(std::string_view kind, size_t index) {
  return "/" + std::string(kind) + "/" + std::to_string(index);
}

size_t ComponentSize(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

size_t Components(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    default:
      return 0;
  }
}

const char* TypeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    default:
      return "a matrix";
  }
}

double Component(const unsigned char* p, int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return std::max(static_cast<int8_t>(*p) / 127.0, -1.0);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return *p / 255.0;
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return std::max(v / 32767.0, -1.0);
    }
    default: {  // unsigned short
      uint16_t v;
      std::memcpy(&v, p, 2);
      return v / 65535.0;
    }
  }
}

Result<std::vector<double>> GltfReader::ReadAccessor(int index, int type, bool normalized_ok,
                                                     const std::string& user) {
  if (index < 0 || static_cast<size_t>(index) >= model_.accessors.size()) {
    return Fail(user, "accessor " + std::to_string(index) + " does not exist");
  }
  const std::string where = Pointer("accessors", static_cast<size_t>(index));
  const tinygltf::Accessor& accessor = model_.accessors[static_cast<size_t>(index)];
  if (accessor.sparse.isSparse) {
    return Fail(where, "sparse accessors are not supported", ErrorCode::kUnsupported);
  }
  if (accessor.type != type) {
    return Fail(where, std::string("expected type ") + TypeName(type) + " (used by " + user +
                           "), found " + TypeName(accessor.type));
  }
  const int component = accessor.componentType;
  const bool is_float = component == TINYGLTF_COMPONENT_TYPE_FLOAT;
  if (!is_float && !(normalized_ok && accessor.normalized && ComponentSize(component) > 0 &&
                     component != TINYGLTF_COMPONENT_TYPE_FLOAT)) {
    return Fail(where, std::string("expected FLOAT components") +
                           (normalized_ok ? " or normalized integers" : "") + " (used by " + user +
                           "), found component type " + std::to_string(component));
  }
  const size_t count = accessor.count;
  const size_t components = Components(type);
  if (count > kMaxAccessorCount) {
    return Fail(where, "count " + std::to_string(count) + " is more than mogra reads (" +
                           std::to_string(kMaxAccessorCount) + ")");
  }
  std::vector<double> out;
  if (accessor.bufferView < 0) {  // all zeros (glTF 2.0 §3.6.2.1)
    out.assign(count * components, 0.0);
    return out;
  }
  if (static_cast<size_t>(accessor.bufferView) >= model_.bufferViews.size()) {
    return Fail(where, "buffer view " + std::to_string(accessor.bufferView) + " does not exist");
  }
  const tinygltf::BufferView& view = model_.bufferViews[static_cast<size_t>(accessor.bufferView)];
  const std::string view_where = Pointer("bufferViews", static_cast<size_t>(accessor.bufferView));
  if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model_.buffers.size()) {
    return Fail(view_where, "buffer " + std::to_string(view.buffer) + " does not exist");
  }
  const std::vector<unsigned char>& data = model_.buffers[static_cast<size_t>(view.buffer)].data;
  const uint64_t view_offset = view.byteOffset, view_length = view.byteLength;
  if (view_offset > data.size() || view_length > data.size() - view_offset) {
    return Fail(view_where, "bytes [" + std::to_string(view_offset) + ", " +
                                std::to_string(view_offset + view_length) +
                                ") are outside buffer " + std::to_string(view.buffer) + " (" +
                                std::to_string(data.size()) + " bytes)");
  }
  const uint64_t element = ComponentSize(component) * components;
  const uint64_t stride = view.byteStride ? view.byteStride : element;
  if (stride < element || stride > 252) {
    return Fail(view_where, "byte stride " + std::to_string(stride) + " does not fit elements of " +
                                std::to_string(element) + " bytes");
  }
  const uint64_t offset = accessor.byteOffset;
  if (count > 0 &&
      (offset > view_length || (count - 1) * stride + element > view_length - offset)) {
    return Fail(where, std::to_string(count) + " elements from byte " + std::to_string(offset) +
                           " run past the end of buffer view " +
                           std::to_string(accessor.bufferView) + " (" +
                           std::to_string(view_length) + " bytes)");
  }
  out.resize(count * components);
  const unsigned char* base = data.data() + view_offset + offset;
  const size_t size = ComponentSize(component);
  for (size_t i = 0; i < count; ++i) {
    const unsigned char* p = base + i * stride;
    for (size_t c = 0; c < components; ++c)
      out[i * components + c] = Component(p + c * size, component);
  }
  for (double v : out) {
    if (!std::isfinite(v)) return Fail(where, "holds a value that is not finite");
  }
  return out;
}

// Rotation and scale of a 3x3 linear map given by its columns; false when it shears.
bool Decompose(const glm::dmat3& m, glm::dquat& rotation, glm::dvec3& scale) {
  glm::dmat3 r = m;
  for (int c = 0; c < 3; ++c) {
    scale[c] = glm::length(m[c]);
    if (!(scale[c] > 0.0)) return false;
    r[c] = m[c] / scale[c];
  }
  if (glm::determinant(r) < 0.0) {  // a mirror: one negative scale
    scale.x = -scale.x;
    r[0] = -r[0];
  }
  const bool orthogonal = std::fabs(glm::dot(r[0], r[1])) < 1e-4 &&
                          std::fabs(glm::dot(r[0], r[2])) < 1e-4 &&
                          std::fabs(glm::dot(r[1], r[2])) < 1e-4;
  rotation = glm::normalize(glm::quat_cast(r));
  return orthogonal;
}

Result<NodeHierarchy> GltfReader::ReadNodes() {
  const size_t n = model_.nodes.size();
  std::vector<SceneNode> nodes(n);
  for (size_t i = 0; i < n; ++i) {
    const tinygltf::Node& node = model_.nodes[i];
    const std::string where = Pointer("nodes", i);
    nodes[i].name = node.name;
    for (size_t k = 0; k < node.children.size(); ++k) {
      const int child = node.children[k];
      if (child < 0 || static_cast<size_t>(child) >= n) {
        return Fail(where + "/children/" + std::to_string(k),
                    "node " + std::to_string(child) + " does not exist");
      }
      if (nodes[static_cast<size_t>(child)].parent != -1 || static_cast<size_t>(child) == i) {
        return Fail(where + "/children/" + std::to_string(k),
                    "node " + std::to_string(child) + " has more than one parent");
      }
      nodes[static_cast<size_t>(child)].parent = static_cast<int32_t>(i);
    }
    SceneNode& rest = nodes[i];
    if (!node.matrix.empty()) {
      if (node.matrix.size() != 16) return Fail(where + "/matrix", "expected 16 numbers");
      glm::dmat3 linear;
      for (int c = 0; c < 3; ++c) {
        for (int r = 0; r < 3; ++r) {
          linear[c][r] = node.matrix[static_cast<size_t>(c) * 4 + static_cast<size_t>(r)];
        }
      }
      rest.translation = {node.matrix[12], node.matrix[13], node.matrix[14]};
      if (!Decompose(linear, rest.rotation, rest.scale)) {
        Warn(where + "/matrix",
             "shears or collapses an axis: imported as its nearest rotation and scale");
      }
    } else {
      if (!node.translation.empty()) {
        if (node.translation.size() != 3) return Fail(where + "/translation", "expected 3 numbers");
        rest.translation = {node.translation[0], node.translation[1], node.translation[2]};
      }
      if (!node.rotation.empty()) {
        if (node.rotation.size() != 4) return Fail(where + "/rotation", "expected 4 numbers");
        rest.rotation =
            glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
        const double length = glm::length(rest.rotation);
        if (!(length > 0.0) || !std::isfinite(length)) {
          return Fail(where + "/rotation", "is not a rotation (a zero or non-finite quaternion)");
        }
        rest.rotation /= length;
      }
      if (!node.scale.empty()) {
        if (node.scale.size() != 3) return Fail(where + "/scale", "expected 3 numbers");
        rest.scale = {node.scale[0], node.scale[1], node.scale[2]};
      }
    }
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(rest.translation[a]) || !std::isfinite(rest.scale[a])) {
        return Fail(where, "has a transform that is not finite");
      }
    }
  }
  auto hierarchy = NodeHierarchy::Build(std::move(nodes));
  if (!hierarchy) return Fail("/nodes", hierarchy.error().message);
  return hierarchy;
}

Status GltfReader::ReadAnimation(size_t index, NodeAnimation& out) {
  const tinygltf::Animation& animation = model_.animations[index];
  const std::string where = Pointer("animations", index);
  out.name = animation.name;
  for (size_t c = 0; c < animation.channels.size(); ++c) {
    const tinygltf::AnimationChannel& channel = animation.channels[c];
    const std::string channel_where = where + "/channels/" + std::to_string(c);
    const std::string& path = channel.target_path;
    if (path == "weights") continue;        // morph targets: not a skeleton's motion
    if (channel.target_node < 0) continue;  // a target set by an extension mogra does not read
    if (static_cast<size_t>(channel.target_node) >= model_.nodes.size()) {
      return Fail(channel_where + "/target/node",
                  "node " + std::to_string(channel.target_node) + " does not exist");
    }
    if (path != "translation" && path != "rotation" && path != "scale") {
      return Fail(channel_where + "/target/path", "unknown path '" + path + "'");
    }
    if (channel.sampler < 0 || static_cast<size_t>(channel.sampler) >= animation.samplers.size()) {
      return Fail(channel_where + "/sampler",
                  "sampler " + std::to_string(channel.sampler) + " does not exist");
    }
    const tinygltf::AnimationSampler& sampler =
        animation.samplers[static_cast<size_t>(channel.sampler)];
    const std::string sampler_where = where + "/samplers/" + std::to_string(channel.sampler);
    Interpolation interpolation;
    if (sampler.interpolation.empty() || sampler.interpolation == "LINEAR") {
      interpolation = Interpolation::kLinear;
    } else if (sampler.interpolation == "STEP") {
      interpolation = Interpolation::kStep;
    } else if (sampler.interpolation == "CUBICSPLINE") {
      interpolation = Interpolation::kCubicSpline;
    } else {
      return Fail(sampler_where + "/interpolation",
                  "unknown interpolation '" + sampler.interpolation + "'");
    }
    auto times = ReadAccessor(sampler.input, TINYGLTF_TYPE_SCALAR, false, sampler_where + "/input");
    if (!times) return times.error();
    const bool rotation = path == "rotation";
    auto values = ReadAccessor(sampler.output, rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3,
                               rotation, sampler_where + "/output");
    if (!values) return values.error();
    const size_t per = rotation ? 4 : 3;
    if (std::string problem = CheckTrack(*times, values->size() / per, interpolation);
        !problem.empty()) {
      return Fail(sampler_where, problem);
    }
    NodeTrackSet& tracks = out.nodes[channel.target_node];
    if (rotation) {
      QuatTrack& track = out.quat_tracks.emplace_back();
      track.times = std::move(*times);
      track.interpolation = interpolation;
      track.values.resize(values->size() / 4);
      for (size_t k = 0; k < track.values.size(); ++k) {
        const double* v = values->data() + 4 * k;
        track.values[k] = glm::dquat(v[3], v[0], v[1], v[2]);
      }
      tracks.rotation = &track;
    } else {
      Vec3Track& track = out.vec3_tracks.emplace_back();
      track.times = std::move(*times);
      track.interpolation = interpolation;
      track.values.resize(values->size() / 3);
      for (size_t k = 0; k < track.values.size(); ++k) {
        const double* v = values->data() + 3 * k;
        track.values[k] = {v[0], v[1], v[2]};
      }
      (path == "translation" ? tracks.translation : tracks.scale) = &track;
    }
  }
  return Status::Ok();
}

void GltfReader::WarnScales(const std::vector<ScaleIssue>& issues, const std::string& where) {
  for (const ScaleIssue& issue : issues) {
    if (scale_warned_[static_cast<size_t>(issue.node)]) continue;
    scale_warned_[static_cast<size_t>(issue.node)] = 1;
    const double mean = (issue.scale.x + issue.scale.y + issue.scale.z) / 3.0;
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.6g", mean);
    Warn(where.empty() ? Pointer("nodes", static_cast<size_t>(issue.node)) : where,
         "scale " + FormatVec(issue.scale) + " of node " + std::to_string(issue.node) + " '" +
             model_.nodes[static_cast<size_t>(issue.node)].name +
             "' is not uniform: mogra stores no scale, so its mean " + buffer +
             " is used and positions below it are approximate");
  }
}

Result<std::vector<Take>> GltfReader::SkinTakes(size_t skin_index, const NodeHierarchy& hierarchy,
                                                const std::vector<NodeAnimation>& animations,
                                                bool several_skins) {
  const tinygltf::Skin& skin = model_.skins[skin_index];
  const std::string where = Pointer("skins", skin_index);
  if (skin.joints.empty()) return Fail(where + "/joints", "the skin has no joints");
  const double metres = options_.metres_per_unit.value_or(1.0);
  std::vector<std::string> renamed;
  std::vector<ScaleIssue> issues;
  std::vector<int32_t> members(skin.joints.begin(), skin.joints.end());
  auto skeleton = SelectSkeleton(hierarchy, members, skin.name, metres, renamed, issues);
  if (!skeleton) return Fail(where + "/joints", skeleton.error().message);
  WarnScales(issues, "");
  const std::string unit_method =
      options_.metres_per_unit ? "set by --scale" : "glTF: metres by specification";
  auto source_for = [&](std::string name, const std::string& note) {
    TakeSource source;
    source.name = std::move(name);
    source.units.metres_per_unit = metres;
    source.units.unit = std::string(LengthUnitName(metres));
    source.units.method = unit_method;
    source.units.method += "; ";
    source.units.method += note;
    source.warnings = warnings_;
    const std::string prefix = path_ + ":" + where + ": ";
    for (const std::string& w : renamed) source.warnings.push_back(prefix + w);
    return source;
  };

  const std::string stem = fs::path(path_).stem().string();
  std::vector<Take> takes;
  std::vector<std::span<const double>> key_times;
  for (size_t a = 0; a < animations.size(); ++a) {
    const NodeAnimation& animation = animations[a];
    if (!AnimationMoves(animation, *skeleton, key_times)) continue;
    const std::string anim_where = Pointer("animations", a);
    std::string rate_note;
    const uint32_t max_frames =
        static_cast<uint32_t>(std::min<size_t>(kMaxFrames, kMaxSamples / skeleton->joints.size()));
    auto frame_times = ChooseFrameTimes(key_times, options_.fps, max_frames, rate_note);
    if (!frame_times) {
      return Fail(anim_where, frame_times.error().message, frame_times.error().code);
    }
    issues.clear();
    const NodePoses poses =
        SampleSkeleton(hierarchy, *skeleton, &animation, *frame_times, metres, issues);
    WarnScales(issues, anim_where);
    std::string name = animation.name.empty()
                           ? (animations.size() > 1 ? stem + "#" + std::to_string(a) : stem)
                           : animation.name;
    if (several_skins) {
      name += "#" + (skin.name.empty() ? std::to_string(skin_index) : skin.name);
    }
    auto take = BuildTake(skeleton->joints, poses, source_for(std::move(name), rate_note));
    if (!take) return Fail(where, take.error().message, take.error().code);
    takes.push_back(std::move(*take));
  }
  if (takes.empty()) {  // no animation moves it: its rest pose
    NodePoses rest;
    rest.frame_time = 1.0 / 30.0;
    auto take = BuildTake(skeleton->joints, rest,
                          source_for(skin.name.empty() ? stem : skin.name,
                                     "the rest pose (no animation drives the skin)"));
    if (!take) return Fail(where, take.error().message, take.error().code);
    takes.push_back(std::move(*take));
  }
  return takes;
}

Result<std::vector<Take>> GltfReader::Run() {
  auto hierarchy = ReadNodes();
  if (!hierarchy) return hierarchy.error();
  scale_warned_.assign(model_.nodes.size(), 0);
  std::vector<NodeAnimation> animations(model_.animations.size());
  for (size_t a = 0; a < animations.size(); ++a) MOGRA_TRY(ReadAnimation(a, animations[a]));
  if (model_.skins.empty()) {
    return MakeError(ErrorCode::kInvalidInput,
                     path_ + ":/skins: the file has no skin, so no skeleton to import");
  }
  // Skins with the same joints (one per mesh of a character) are one skeleton.
  std::vector<std::vector<int>> seen;
  std::vector<size_t> skins;
  for (size_t s = 0; s < model_.skins.size(); ++s) {
    std::vector<int> joints = model_.skins[s].joints;
    std::sort(joints.begin(), joints.end());
    if (std::find(seen.begin(), seen.end(), joints) != seen.end()) continue;
    seen.push_back(std::move(joints));
    skins.push_back(s);
  }
  std::vector<Take> takes;
  for (size_t s : skins) {
    auto more = SkinTakes(s, *hierarchy, animations, skins.size() > 1);
    if (!more) return more.error();
    for (Take& take : *more) {
      take.source_root = static_cast<uint32_t>(takes.size());
      takes.push_back(std::move(take));
    }
  }
  return takes;
}

// ---- tinygltf set-up ------------------------------------------------------------------------

bool SkipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int,
               const unsigned char*, int, void*) {
  return true;  // images are never decoded: a skeleton needs none
}

struct FileAccess {
  fs::path folder;
  bool allowed = false;
};

// External files (a .gltf's buffers and images) only from the .gltf's folder, by a relative
// path without "..", and only regular files.
bool ResolveExternal(const std::string& name, const FileAccess& access, fs::path& out) {
  if (!access.allowed || name.empty()) return false;
  const fs::path relative(name);
  if (relative.is_absolute()) return false;
  for (const fs::path& part : relative) {
    if (part == "..") return false;
  }
  out = access.folder / relative;
  std::error_code ec;
  return fs::is_regular_file(out, ec);
}

std::string ExpandPath(const std::string& path, void*) {
  return path;
}

bool Exists(const std::string& name, void* user) {
  fs::path resolved;
  return ResolveExternal(name, *static_cast<FileAccess*>(user), resolved);
}

bool ReadExternal(std::vector<unsigned char>* out, std::string* err, const std::string& name,
                  void* user) {
  fs::path resolved;
  if (!ResolveExternal(name, *static_cast<FileAccess*>(user), resolved)) {
    if (err) *err += "external file '" + name + "' is not a file in the .gltf's folder\n";
    return false;
  }
  std::ifstream in(resolved, std::ios::binary);
  std::error_code ec;
  const auto size = fs::file_size(resolved, ec);
  if (!in || ec || size > (uint64_t{1} << 31)) {
    if (err) *err += "cannot read external file '" + name + "'\n";
    return false;
  }
  out->resize(static_cast<size_t>(size));
  in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(size));
  return static_cast<bool>(in);
}

bool NoWrite(std::string*, const std::string&, const std::vector<unsigned char>&, void*) {
  return false;
}

uint32_t ReadU32(const unsigned char* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}

// The GLB container checked before tinygltf sees it; `json` is the JSON chunk.
Status CheckGlb(std::span<const unsigned char> bytes, const std::string& path,
                std::string_view& json) {
  auto fail = [&](const std::string& what) {
    return MakeError(ErrorCode::kInvalidInput, path + ": GLB " + what);
  };
  if (bytes.size() < 20) {
    return fail("header: the file is " + std::to_string(bytes.size()) +
                " bytes, too short for a header");
  }
  if (ReadU32(bytes.data() + 4) != 2) {
    return fail("header: version " + std::to_string(ReadU32(bytes.data() + 4)) + ", expected 2");
  }
  const uint32_t length = ReadU32(bytes.data() + 8);
  if (length != bytes.size()) {
    return fail("header: declares " + std::to_string(length) + " bytes, the file has " +
                std::to_string(bytes.size()) + " (truncated?)");
  }
  const uint32_t json_length = ReadU32(bytes.data() + 12);
  if (ReadU32(bytes.data() + 16) != 0x4E4F534Au)
    return fail("byte 16: the first chunk is not JSON");
  if (json_length > bytes.size() - 20) {
    return fail("byte 12: the JSON chunk (" + std::to_string(json_length) +
                " bytes) runs past the end of the file");
  }
  json = std::string_view(reinterpret_cast<const char*>(bytes.data()) + 20, json_length);
  size_t offset = 20 + static_cast<size_t>(json_length);
  offset = (offset + 3) & ~size_t{3};
  if (offset < bytes.size()) {
    if (bytes.size() - offset < 8)
      return fail("byte " + std::to_string(offset) + ": a chunk header is cut off");
    const uint32_t bin_length = ReadU32(bytes.data() + offset);
    if (ReadU32(bytes.data() + offset + 4) == 0x004E4942u &&
        bin_length > bytes.size() - offset - 8) {
      return fail("byte " + std::to_string(offset) + ": the BIN chunk (" +
                  std::to_string(bin_length) + " bytes) runs past the end of the file");
    }
  }
  return Status::Ok();
}

std::string FirstLine(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

}  // namespace

bool LooksLikeGlb(std::span<const unsigned char> bytes) {
  return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
}

Result<std::vector<Take>> ImportGltf(std::span<const unsigned char> bytes, const std::string& path,
                                     const GltfImportOptions& options) {
  if (options.fps && !(*options.fps > 0.0 && std::isfinite(*options.fps))) {
    return MakeError(ErrorCode::kInvalidInput, "--fps must be a positive number");
  }
  if (bytes.size() > std::numeric_limits<uint32_t>::max()) {
    return MakeError(ErrorCode::kUnsupported, path + ": a glTF file over 4 GiB (glTF's own limit)");
  }
  const bool binary = LooksLikeGlb(bytes);
  std::string_view json;
  if (binary) {
    MOGRA_TRY(CheckGlb(bytes, path, json));
  } else {
    json = std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  }
  MOGRA_TRY(CheckJsonNesting(json, path));
  try {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(&SkipImage, nullptr);
    FileAccess access{fs::path(path).parent_path(), options.read_external_files && !binary};
    if (access.folder.empty()) access.folder = ".";
    tinygltf::FsCallbacks callbacks{&Exists, &ExpandPath, &ReadExternal, &NoWrite, &access};
    loader.SetFsCallbacks(callbacks);
    tinygltf::Model model;
    std::string error, warning;
    const bool loaded = binary
                            ? loader.LoadBinaryFromMemory(&model, &error, &warning, bytes.data(),
                                                          static_cast<unsigned>(bytes.size()), "")
                            : loader.LoadASCIIFromString(&model, &error, &warning, json.data(),
                                                         static_cast<unsigned>(json.size()), "");
    if (!loaded) {
      return MakeError(ErrorCode::kInvalidInput,
                       path + ": not a valid glTF 2.0 file: " +
                           (error.empty() ? std::string("tinygltf refused it") : FirstLine(error)));
    }
    GltfReader reader(model, path, options);
    return reader.Run();
  } catch (const std::exception& e) {
    return MakeError(ErrorCode::kInvalidInput, path + ": not a valid glTF 2.0 file: " + e.what());
  }
}

}  // namespace mogra
