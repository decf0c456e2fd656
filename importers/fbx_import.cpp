#include "importers/fbx_import.h"

#include <assimp/config.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

#include <glm/mat3x3.hpp>

#include "importers/fbx_preflight.h"
#include "importers/node_animation.h"
#include "importers/take_builder.h"

// assimp 5.2's FBX parser leaks a few tokens when it gives up on a malformed file (found by
// mogra_fuzz_fbx: 360 bytes in 9 objects, all allocated inside libassimp). Under AddressSanitizer
// (make test-asan, the fuzz build) LeakSanitizer would fail every run that meets such a file;
// these leaks are assimp's, so they are suppressed there, and only there. One of them is the
// zlib stream assimp opens for a compressed array that then fails to inflate (7,160 bytes from
// inflateInit2_): its stack, unwound fast, stops inside libz before reaching libassimp (with
// fast_unwind_on_malloc=0 the libassimp rule alone suppresses it), hence the libz rule; mogra
// itself inflates with libdeflate, never zlib.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MOGRA_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(MOGRA_ASAN)
extern "C" const char* __lsan_default_suppressions();   // NOLINT(bugprone-reserved-identifier)
extern "C" const char* __lsan_default_suppressions() {  // NOLINT(bugprone-reserved-identifier)
  return "leak:libassimp.so\nleak:libz.so\n";
}
#endif

// Debian builds assimp with its assertions on, and a malformed FBX can fail one inside assimp's
// FBX converter (found by mogra_fuzz_fbx: "!keys.empty()", FBXConverter.cpp:3456), which calls
// Assimp::aiAssertViolation and aborts the process. This definition takes its place (the
// executable's, or the Python module's, exported: it preempts libassimp's own) and throws
// instead: assimp's importer catches the exception and fails that file with the message, so
// `mogra import` reports "not an FBX file assimp can read: assimp assertion failed: …".
namespace Assimp {
// NOLINTNEXTLINE(readability-identifier-naming): assimp's name
[[gnu::visibility("default")]] void aiAssertViolation(const char* expression, const char* file,
                                                      int line);
// NOLINTNEXTLINE(readability-identifier-naming)
void aiAssertViolation(const char* expression, const char* file, int line) {
  throw std::runtime_error(std::string("assimp assertion failed: ") + expression + " (" + file +
                           ":" + std::to_string(line) + ")");
}
}  // namespace Assimp

namespace mogra {
namespace {

constexpr uint32_t kMaxFrames = 1u << 22;
constexpr size_t kMaxSamples = size_t{1} << 24;
constexpr std::string_view kHelperTag = "_$AssimpFbx$_";

std::string FormatVec(const glm::dvec3& v) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.6g, %.6g, %.6g)", v.x, v.y, v.z);
  return buffer;
}

// The bone a helper node belongs to ("Hips_$AssimpFbx$_PreRotation" → "Hips"), or the name.
std::string_view BoneName(std::string_view name) {
  const size_t tag = name.find(kHelperTag);
  return tag == std::string_view::npos ? name : name.substr(0, tag);
}

std::string_view HelperKind(std::string_view name) {
  const size_t tag = name.find(kHelperTag);
  return tag == std::string_view::npos ? std::string_view() : name.substr(tag + kHelperTag.size());
}

template <class T>
bool Metadata(const aiScene& scene, const char* key, T& out) {
  return scene.mMetaData && scene.mMetaData->Get(key, out);
}

// UnitScaleFactor may be stored as a float or a double.
std::optional<double> UnitScale(const aiScene& scene) {
  double d = 0.0;
  float f = 0.0f;
  if (!scene.mMetaData) return std::nullopt;
  for (unsigned i = 0; i < scene.mMetaData->mNumProperties; ++i) {
    if (std::string_view(scene.mMetaData->mKeys[i].C_Str()) != "UnitScaleFactor") continue;
    const aiMetadataEntry& entry = scene.mMetaData->mValues[i];
    if (entry.mType == AI_DOUBLE && entry.mData) {
      d = *static_cast<const double*>(entry.mData);
      return d;
    }
    if (entry.mType == AI_FLOAT && entry.mData) {
      f = *static_cast<const float*>(entry.mData);
      return static_cast<double>(f);
    }
  }
  return std::nullopt;
}

int32_t InheritType(const aiNode& node) {
  int32_t type = 1;
  if (node.mMetaData) node.mMetaData->Get("InheritType", type);
  return type;
}

class FbxReader {
 public:
  FbxReader(const aiScene& scene, std::string path, const FbxImportOptions& options)
      : scene_(scene), path_(std::move(path)), options_(options) {}
  Result<std::vector<Take>> Run();

 private:
  Error Fail(const std::string& where, const std::string& what,
             ErrorCode code = ErrorCode::kInvalidInput) const {
    return MakeError(code, path_ + ": " + where + ": " + what);
  }
  Result<glm::dquat> AxisRotation();
  Status ReadNodes(const glm::dquat& axes);
  Status ReadAnimation(unsigned index, NodeAnimation& out);
  Status CheckChain(const NodeSkeleton& skeleton, const std::vector<ScaleIssue>& issues,
                    const std::string& where);

  const aiScene& scene_;
  std::string path_;
  const FbxImportOptions& options_;
  std::vector<SceneNode> nodes_;
  std::vector<const aiNode*> ai_nodes_;
  std::unordered_map<std::string, int32_t> by_name_;
  std::vector<std::string> shared_names_;
  std::vector<std::string> warnings_;
};

Result<glm::dquat> FbxReader::AxisRotation() {
  int32_t up = 1, up_sign = 1, front = 2, front_sign = 1, coord = 0, coord_sign = 1;
  Metadata(scene_, "UpAxis", up);
  Metadata(scene_, "UpAxisSign", up_sign);
  Metadata(scene_, "FrontAxis", front);
  Metadata(scene_, "FrontAxisSign", front_sign);
  Metadata(scene_, "CoordAxis", coord);
  Metadata(scene_, "CoordAxisSign", coord_sign);
  auto valid = [](int32_t axis) { return axis >= 0 && axis <= 2; };
  if (!valid(up) || !valid(front) || !valid(coord) || up == front || up == coord ||
      front == coord) {
    return Fail("GlobalSettings", "the axis system (UpAxis " + std::to_string(up) + ", FrontAxis " +
                                      std::to_string(front) + ", CoordAxis " +
                                      std::to_string(coord) + ") names an axis twice");
  }
  // Rows of the map from file axes to mogra's: X = coord, Y = up, Z = front.
  glm::dmat3 m(0.0);
  m[coord][0] = coord_sign < 0 ? -1.0 : 1.0;
  m[up][1] = up_sign < 0 ? -1.0 : 1.0;
  m[front][2] = front_sign < 0 ? -1.0 : 1.0;
  if (glm::determinant(m) < 0.0) {
    return Fail("GlobalSettings",
                "a left-handed axis system (UpAxis " + std::to_string(up) + ", FrontAxis " +
                    std::to_string(front) + ", CoordAxis " + std::to_string(coord) +
                    " with their signs) is not supported",
                ErrorCode::kUnsupported);
  }
  return glm::normalize(glm::quat_cast(m));
}

Status FbxReader::ReadNodes(const glm::dquat& axes) {
  if (!scene_.mRootNode) return Fail("RootNode", "the scene has no root node");
  // Node 0: the axis conversion, above assimp's root node.
  SceneNode top;
  top.name = "(axes)";
  top.rotation = axes;
  nodes_.push_back(top);
  ai_nodes_.push_back(nullptr);
  std::vector<std::pair<const aiNode*, int32_t>> stack{{scene_.mRootNode, 0}};
  while (!stack.empty()) {
    auto [node, parent] = stack.back();
    stack.pop_back();
    if (nodes_.size() > (size_t{1} << 22)) return Fail("RootNode", "more than 4 million nodes");
    SceneNode out;
    out.name = node->mName.C_Str();
    out.parent = parent;
    const aiMatrix4x4& m = node->mTransformation;
    glm::dmat3 linear;
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < 3; ++r) linear[c][r] = m[r][c];
    }
    out.translation = {m.a4, m.b4, m.c4};
    // Rotation and scale from the columns; a shear is refused once the node is known to place
    // a bone (CheckChain): a mesh node may shear.
    bool finite = std::isfinite(out.translation.x) && std::isfinite(out.translation.y) &&
                  std::isfinite(out.translation.z);
    glm::dmat3 rotation = linear;
    for (int c = 0; c < 3; ++c) {
      out.scale[c] = glm::length(linear[c]);
      finite = finite && std::isfinite(out.scale[c]);
      if (out.scale[c] > 0.0) rotation[c] = linear[c] / out.scale[c];
    }
    if (!finite) return Fail("node '" + out.name + "'", "a transform that is not finite");
    if (glm::determinant(rotation) < 0.0) {
      out.scale.x = -out.scale.x;
      rotation[0] = -rotation[0];
    }
    const bool shear = std::fabs(glm::dot(rotation[0], rotation[1])) > 1e-4 ||
                       std::fabs(glm::dot(rotation[0], rotation[2])) > 1e-4 ||
                       std::fabs(glm::dot(rotation[1], rotation[2])) > 1e-4;
    out.rotation = glm::normalize(glm::quat_cast(rotation));
    if (shear) out.scale = glm::dvec3(std::nan(""));  // marks it; refused if it places a bone
    const int32_t index = static_cast<int32_t>(nodes_.size());
    if (!by_name_.emplace(out.name, index).second) shared_names_.push_back(out.name);
    nodes_.push_back(std::move(out));
    ai_nodes_.push_back(node);
    for (unsigned c = node->mNumChildren; c-- > 0;) {
      if (node->mChildren && node->mChildren[c]) stack.emplace_back(node->mChildren[c], index);
    }
  }
  return Status::Ok();
}

Status FbxReader::ReadAnimation(unsigned index, NodeAnimation& out) {
  const aiAnimation& animation = *scene_.mAnimations[index];
  out.name = animation.mName.C_Str();
  const std::string where = "animation stack '" + out.name + "'";
  const double ticks = animation.mTicksPerSecond > 0.0 ? animation.mTicksPerSecond : 1.0;
  for (unsigned c = 0; c < animation.mNumChannels; ++c) {
    const aiNodeAnim* channel = animation.mChannels ? animation.mChannels[c] : nullptr;
    if (!channel) continue;
    const std::string name = channel->mNodeName.C_Str();
    const auto found = by_name_.find(name);
    if (found == by_name_.end()) {
      return Fail(where, "moves bone '" + name + "', which is not in the file (a missing bone)");
    }
    if (std::find(shared_names_.begin(), shared_names_.end(), name) != shared_names_.end()) {
      return Fail(where, "moves '" + name + "', a name several nodes share (which one is meant?)");
    }
    NodeTrackSet& tracks = out.nodes[found->second];
    // assimp's keys are linear; equal times (a key repeated) keep the last value.
    auto times_ok = [&](auto* keys, unsigned count, std::vector<double>& times, auto&& take) {
      times.clear();
      for (unsigned k = 0; k < count; ++k) {
        const double t = keys[k].mTime / ticks;
        if (!std::isfinite(t)) return false;
        if (!times.empty() && t <= times.back()) {
          if (t < times.back()) return false;
          take(k, true);
          continue;
        }
        times.push_back(t);
        take(k, false);
      }
      return !times.empty();
    };
    auto vec3 = [&](const aiVectorKey* keys, unsigned count,
                    const char* what) -> Result<const Vec3Track*> {
      if (!keys || count == 0) return static_cast<const Vec3Track*>(nullptr);
      Vec3Track& track = out.vec3_tracks.emplace_back();
      if (!times_ok(keys, count, track.times, [&](unsigned k, bool replace) {
            const glm::dvec3 v(keys[k].mValue.x, keys[k].mValue.y, keys[k].mValue.z);
            if (replace) {
              track.values.back() = v;
            } else {
              track.values.push_back(v);
            }
          })) {
        return Fail(where, std::string(what) + " keys of '" + name + "' go back in time");
      }
      return &track;
    };
    auto position = vec3(channel->mPositionKeys, channel->mNumPositionKeys, "translation");
    if (!position) return position.error();
    auto scaling = vec3(channel->mScalingKeys, channel->mNumScalingKeys, "scale");
    if (!scaling) return scaling.error();
    tracks.translation = *position;
    tracks.scale = *scaling;
    if (channel->mRotationKeys && channel->mNumRotationKeys > 0) {
      QuatTrack& track = out.quat_tracks.emplace_back();
      const aiQuatKey* keys = channel->mRotationKeys;
      if (!times_ok(keys, channel->mNumRotationKeys, track.times, [&](unsigned k, bool replace) {
            const glm::dquat q(keys[k].mValue.w, keys[k].mValue.x, keys[k].mValue.y,
                               keys[k].mValue.z);
            if (replace) {
              track.values.back() = q;
            } else {
              track.values.push_back(q);
            }
          })) {
        return Fail(where, "rotation keys of '" + name + "' go back in time");
      }
      tracks.rotation = &track;
    }
  }
  return Status::Ok();
}

// The refusals of fbx_import.h about the nodes that place the bones.
Status FbxReader::CheckChain(const NodeSkeleton& skeleton, const std::vector<ScaleIssue>& issues,
                             const std::string& where) {
  for (const ScaleIssue& issue : issues) {
    std::string node = where;
    node += "node '";
    node += nodes_[static_cast<size_t>(issue.node)].name;
    node += "'";
    if (std::isnan(issue.scale.x)) {
      return Fail(node,
                  "its transform shears: refused, mogra's joints are rotations and translations",
                  ErrorCode::kUnsupported);
    }
    return Fail(node,
                "non-uniform scale " + FormatVec(issue.scale) +
                    " in the bone chain: refused (mogra stores no scale, and assimp composes it "
                    "without FBX's inherit types, so the bones below would be misplaced)",
                ErrorCode::kUnsupported);
  }
  for (int32_t node : skeleton.placed) {
    const aiNode* ai = ai_nodes_[static_cast<size_t>(node)];
    if (!ai) continue;
    const std::string& name = nodes_[static_cast<size_t>(node)].name;
    const std::string_view kind = HelperKind(name);
    if (kind.substr(0, 9) == "Geometric") {
      return Fail("node '" + std::string(BoneName(name)) + "'",
                  "a geometric transform (" + std::string(kind) +
                      ") above a bone: refused (assimp passes it to the child bones, FBX does not)",
                  ErrorCode::kUnsupported);
    }
    const int32_t inherit = InheritType(*ai);
    if (inherit == 1) continue;
    for (int32_t p = nodes_[static_cast<size_t>(node)].parent; p > 0;
         p = nodes_[static_cast<size_t>(p)].parent) {
      const glm::dvec3& s = nodes_[static_cast<size_t>(p)].scale;
      if (std::fabs(s.x - 1.0) > 1e-6 || std::fabs(s.y - 1.0) > 1e-6 ||
          std::fabs(s.z - 1.0) > 1e-6) {
        return Fail("node '" + name + "'",
                    std::string("inherit type ") + (inherit == 0 ? "RrSs (0)" : "Rrs (2)") +
                        " under the scaled node '" + nodes_[static_cast<size_t>(p)].name +
                        "': refused (assimp ignores inherit types)",
                    ErrorCode::kUnsupported);
      }
    }
  }
  return Status::Ok();
}

Result<std::vector<Take>> FbxReader::Run() {
  auto axes = AxisRotation();
  if (!axes) return axes.error();
  MOGRA_TRY(ReadNodes(*axes));
  std::vector<NodeAnimation> animations(scene_.mNumAnimations);
  for (unsigned a = 0; a < scene_.mNumAnimations; ++a) {
    if (!scene_.mAnimations || !scene_.mAnimations[a]) continue;
    MOGRA_TRY(ReadAnimation(a, animations[a]));
  }
  // The bones: what a stack moves and what a mesh binds, helpers standing for their bone.
  std::vector<char> is_bone(nodes_.size(), 0);
  auto mark = [&](const std::string& name, const std::string& by) -> Status {
    const auto found = by_name_.find(std::string(BoneName(name)));
    if (found == by_name_.end()) {
      return Fail(by, "binds bone '" + name + "', which is not in the file (a missing bone)");
    }
    if (std::find(shared_names_.begin(), shared_names_.end(), found->first) !=
        shared_names_.end()) {
      return Fail(by, "names bone '" + found->first + "', a name several nodes share");
    }
    // A moving null (Blender's armature object, a MotionBuilder reference) is above the bones:
    // folded into them, not a joint.
    const aiNode* ai = ai_nodes_[static_cast<size_t>(found->second)];
    bool is_null = false;
    if (ai && ai->mMetaData && ai->mMetaData->Get("IsNull", is_null) && is_null) {
      return Status::Ok();
    }
    is_bone[static_cast<size_t>(found->second)] = 1;
    return Status::Ok();
  };
  for (const NodeAnimation& animation : animations) {
    for (const auto& [node, tracks] : animation.nodes) {
      if (node == 1) continue;  // assimp's root node moved: a transform above the skeleton
      MOGRA_TRY(
          mark(nodes_[static_cast<size_t>(node)].name, "animation stack '" + animation.name + "'"));
    }
  }
  for (unsigned m = 0; m < scene_.mNumMeshes; ++m) {
    const aiMesh* mesh = scene_.mMeshes ? scene_.mMeshes[m] : nullptr;
    if (!mesh) continue;
    for (unsigned b = 0; b < mesh->mNumBones; ++b) {
      if (mesh->mBones && mesh->mBones[b]) {
        MOGRA_TRY(mark(mesh->mBones[b]->mName.C_Str(),
                       "mesh '" + std::string(mesh->mName.C_Str()) + "'"));
      }
    }
  }
  // Bones that neither move nor bind (a still finger, a leaf): FBX skeleton nodes (not null,
  // no mesh) below a bone, helpers skipped; every skeleton node when nothing moves or binds (a
  // rig in its rest pose). Parents come before children in nodes_.
  const bool still = std::find(is_bone.begin(), is_bone.end(), 1) == is_bone.end();
  for (size_t i = 2; i < nodes_.size(); ++i) {
    const aiNode* ai = ai_nodes_[i];
    if (is_bone[i] || !ai || ai->mNumMeshes > 0 || !HelperKind(nodes_[i].name).empty()) continue;
    bool is_null = true;
    if (!ai->mMetaData || !ai->mMetaData->Get("IsNull", is_null) || is_null) continue;
    int32_t p = nodes_[i].parent;
    while (p > 1 && !HelperKind(nodes_[static_cast<size_t>(p)].name).empty()) {
      p = nodes_[static_cast<size_t>(p)].parent;
    }
    if (still || (p > 1 && is_bone[static_cast<size_t>(p)])) is_bone[i] = 1;
  }
  std::vector<int32_t> members;
  for (size_t i = 2; i < nodes_.size(); ++i) {
    if (is_bone[i]) members.push_back(static_cast<int32_t>(i));
  }
  if (members.empty()) {
    return MakeError(ErrorCode::kInvalidInput,
                     path_ +
                         ": no bones: no animation stack moves a node, no mesh binds one, and "
                         "no node is a skeleton node");
  }
  auto hierarchy = NodeHierarchy::Build(nodes_);
  if (!hierarchy) return Fail("RootNode", hierarchy.error().message);

  const std::optional<double> unit = UnitScale(scene_);
  const double metres = options_.metres_per_unit.value_or(
      unit && *unit > 0.0 && std::isfinite(*unit) ? *unit / 100.0 : 0.01);
  std::string unit_method;
  if (options_.metres_per_unit) {
    unit_method = "set by --scale";
  } else {
    char buffer[128];
    std::snprintf(buffer, sizeof buffer, "FBX UnitScaleFactor %.9g (%.9g m per unit)%s",
                  unit.value_or(1.0), metres, unit ? "" : ", absent: centimetres");
    unit_method = buffer;
  }
  std::vector<std::string> renamed;
  std::vector<ScaleIssue> issues;
  auto skeleton = SelectSkeleton(*hierarchy, members, "root", metres, renamed, issues);
  if (!skeleton) return Fail("RootNode", skeleton.error().message);
  MOGRA_TRY(CheckChain(*skeleton, issues, ""));
  for (const std::string& w : renamed) warnings_.push_back(path_ + ": " + w);

  const std::string stem = std::filesystem::path(path_).stem().string();
  auto source_for = [&](std::string name, const std::string& note) {
    TakeSource source;
    source.name = std::move(name);
    source.units.metres_per_unit = metres;
    source.units.unit = std::string(LengthUnitName(metres));
    source.units.method = unit_method + "; " + note;
    source.warnings = warnings_;
    return source;
  };
  std::vector<Take> takes;
  std::vector<std::span<const double>> key_times;
  for (size_t a = 0; a < animations.size(); ++a) {
    const NodeAnimation& animation = animations[a];
    if (!AnimationMoves(animation, *skeleton, key_times)) continue;
    const std::string where = "animation stack '" + animation.name + "'";
    std::string rate_note;
    const uint32_t max_frames =
        static_cast<uint32_t>(std::min<size_t>(kMaxFrames, kMaxSamples / skeleton->joints.size()));
    auto frame_times = ChooseFrameTimes(key_times, options_.fps, max_frames, rate_note);
    if (!frame_times) return Fail(where, frame_times.error().message, frame_times.error().code);
    issues.clear();
    const NodePoses poses =
        SampleSkeleton(*hierarchy, *skeleton, &animation, *frame_times, metres, issues);
    MOGRA_TRY(CheckChain(*skeleton, issues, where + ", "));
    std::string name =
        animations.size() > 1
            ? stem + "#" + (animation.name.empty() ? std::to_string(a) : animation.name)
            : stem;
    auto take = BuildTake(skeleton->joints, poses, source_for(std::move(name), rate_note));
    if (!take) return Fail(where, take.error().message, take.error().code);
    take->source_root = static_cast<uint32_t>(takes.size());
    takes.push_back(std::move(*take));
  }
  if (takes.empty()) {
    NodePoses rest;
    rest.frame_time = 1.0 / 30.0;
    auto take =
        BuildTake(skeleton->joints, rest, source_for(stem, "the rest pose (no animation stack)"));
    if (!take) return Fail("RootNode", take.error().message, take.error().code);
    takes.push_back(std::move(*take));
  }
  return takes;
}

}  // namespace

Result<std::vector<Take>> TakesFromAssimpScene(const aiScene& scene, const std::string& path,
                                               const FbxImportOptions& options) {
  if (options.fps && !(*options.fps > 0.0 && std::isfinite(*options.fps))) {
    return MakeError(ErrorCode::kInvalidInput, "--fps must be a positive number");
  }
  try {
    FbxReader reader(scene, path, options);
    return reader.Run();
  } catch (const std::exception& e) {
    return MakeError(ErrorCode::kInvalidInput, path + ": " + e.what());
  }
}

Result<std::vector<Take>> ImportFbx(std::span<const unsigned char> bytes, const std::string& path,
                                    const FbxImportOptions& options) {
  if (bytes.empty()) return MakeError(ErrorCode::kInvalidInput, path + ": an empty file");
  MOGRA_TRY(PreflightFbx(bytes, path));
  try {
    Assimp::Importer importer;
    importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, true);
    importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_MATERIALS, false);
    importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_TEXTURES, false);
    importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_CAMERAS, false);
    importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_LIGHTS, false);
    const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, "fbx");
    if (!scene) {
      const char* why = importer.GetErrorString();
      return MakeError(ErrorCode::kInvalidInput,
                       path + ": not an FBX file assimp can read: " +
                           (why && *why ? std::string(why) : std::string("no reason given")));
    }
    return TakesFromAssimpScene(*scene, path, options);
  } catch (const std::exception& e) {
    return MakeError(ErrorCode::kInvalidInput,
                     path + ": not an FBX file assimp can read: " + e.what());
  }
}

}  // namespace mogra
