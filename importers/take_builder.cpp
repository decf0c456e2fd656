#include "importers/take_builder.h"

#include <cmath>
#include <unordered_set>

#include "core/euler.h"

namespace mogra {
namespace {

constexpr uint8_t kZyx[3] = {2, 1, 0};  // Zrotation Yrotation Xrotation

bool FitsFloat(const glm::dvec3& v) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(v[i]) || std::fabs(v[i]) > 1e30) return false;
  }
  return true;
}

bool Finite(const glm::dquat& q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}

Error JointError(const std::vector<NodeJoint>& joints, size_t j, const std::string& what) {
  return MakeError(ErrorCode::kInvalidInput,
                   "joint " + std::to_string(j) + " '" + joints[j].name + "': " + what);
}

// The angle equal to `degrees` modulo 360 that is nearest `previous`.
double Unwrap(double degrees, double previous) {
  return degrees - 360.0 * std::round((degrees - previous) / 360.0);
}

}  // namespace

std::vector<std::string> MakeJointNames(const std::vector<std::string>& names,
                                        std::vector<std::string>& warnings) {
  std::vector<std::string> out;
  out.reserve(names.size());
  std::unordered_set<std::string> taken(names.begin(), names.end());
  std::unordered_set<std::string> used;
  for (size_t i = 0; i < names.size(); ++i) {
    // What a BVH name cannot hold: braces and control characters (a line break would end it),
    // and blanks at either end (the BVH reader trims them).
    std::string name = names[i];
    for (char& c : name) {
      const auto byte = static_cast<unsigned char>(c);
      if (c == '{' || c == '}' || byte < 0x20 || byte == 0x7f) c = '_';
    }
    const size_t first = name.find_first_not_of(' ');
    name = first == std::string::npos ? std::string() : name.substr(first);
    while (!name.empty() && name.back() == ' ') name.pop_back();
    const bool cleaned = name != names[i];
    if (name.empty()) name = "joint" + std::to_string(i);
    if (used.count(name)) {
      for (int k = 2;; ++k) {
        std::string candidate = name + "~" + std::to_string(k);
        if (!used.count(candidate) && !taken.count(candidate)) {
          name = std::move(candidate);
          break;
        }
      }
    }
    if (name != names[i]) {
      const char* why = names[i].empty() ? "no name"
                        : cleaned ? "braces, control characters or blanks at an end, which a BVH "
                                    "name cannot hold"
                                  : "the name is repeated";
      warnings.push_back("joint " + std::to_string(i) + ": '" + names[i] + "' renamed '" + name +
                         "' (" + why + ")");
    }
    used.insert(name);
    out.push_back(std::move(name));
  }
  return out;
}

Result<Take> BuildTake(const std::vector<NodeJoint>& joints, const NodePoses& poses,
                       TakeSource source) {
  const size_t n = joints.size();
  if (n == 0) return MakeError(ErrorCode::kInvalidInput, "the skeleton has no joints");
  const uint32_t frames = std::max<uint32_t>(poses.frames, 1);
  const bool rest_only = poses.frames == 0;
  if (!rest_only && (poses.translations.size() != static_cast<size_t>(frames) * n ||
                     poses.rotations.size() != static_cast<size_t>(frames) * n)) {
    return MakeError(ErrorCode::kInternal, "poses do not match the skeleton");
  }
  if (!(poses.frame_time > 0.0) || !std::isfinite(poses.frame_time)) {
    return MakeError(ErrorCode::kInvalidInput, "the frame time must be a positive number");
  }
  auto translation = [&](uint32_t f, size_t j) {
    return rest_only ? joints[j].rest_translation : poses.translations[f * n + j];
  };
  auto rotation = [&](uint32_t f, size_t j) {
    return rest_only ? joints[j].rest_rotation : poses.rotations[f * n + j];
  };

  RawSkeleton raw;
  raw.joints.resize(n);
  std::vector<bool> animated(n, false);
  for (size_t j = 0; j < n; ++j) {
    const NodeJoint& joint = joints[j];
    if (j == 0 ? joint.parent != -1 : (joint.parent < 0 || static_cast<size_t>(joint.parent) >= j))
      return JointError(joints, j, "joints are not in parents-first order");
    if (!FitsFloat(joint.rest_translation))
      return JointError(joints, j, "translation out of range");
    animated[j] = j == 0;
    for (uint32_t f = 0; f < frames; ++f) {
      const glm::dvec3 t = translation(f, j);
      if (!FitsFloat(t)) {
        return JointError(joints, j, "translation out of range in frame " + std::to_string(f));
      }
      if (!Finite(rotation(f, j))) {
        return JointError(joints, j, "rotation not finite in frame " + std::to_string(f));
      }
      const glm::dvec3 d = t - joint.rest_translation;
      if (std::fabs(d.x) > kTranslationTolerance || std::fabs(d.y) > kTranslationTolerance ||
          std::fabs(d.z) > kTranslationTolerance)
        animated[j] = true;
    }
    RawJoint& out = raw.joints[j];
    out.name = joint.name;
    out.parent = joint.parent;
    out.offset = joint.rest_translation;
    if (animated[j]) {
      out.channels = {ChannelType::kXposition, ChannelType::kYposition, ChannelType::kZposition};
    }
    out.channels.push_back(ChannelType::kZrotation);
    out.channels.push_back(ChannelType::kYrotation);
    out.channels.push_back(ChannelType::kXrotation);
  }
  auto skeleton = Skeleton::Build(raw, 1.0);
  if (!skeleton) return skeleton.error();

  const uint32_t channels = skeleton->channel_count();
  std::vector<float> values(static_cast<size_t>(frames) * channels);
  std::vector<double> previous(n * 3, 0.0);
  for (uint32_t f = 0; f < frames; ++f) {
    float* row = values.data() + static_cast<size_t>(f) * channels;
    for (size_t j = 0; j < n; ++j) {
      const JointChannels& c = skeleton->channels(static_cast<uint32_t>(j));
      if (animated[j]) {
        const glm::dvec3 t = translation(f, j);
        for (int axis = 0; axis < 3; ++axis)
          row[c.first + c.position[axis]] = static_cast<float>(t[axis]);
      }
      double degrees[3];
      EulerDegreesFromQuat(glm::normalize(rotation(f, j)), kZyx, degrees);
      for (int k = 0; k < 3; ++k) {
        if (f > 0) degrees[k] = Unwrap(degrees[k], previous[j * 3 + k]);
        previous[j * 3 + k] = degrees[k];
        row[c.first + c.rotation_column[k]] = static_cast<float>(degrees[k]);
      }
    }
  }

  Take take;
  take.name = std::move(source.name);
  take.root_name = joints.front().name;
  take.source_root = source.source_root;
  take.skeleton = std::move(*skeleton);
  take.motion = Motion(frames, channels, poses.frame_time, std::move(values));
  take.units = std::move(source.units);
  take.warnings = std::move(source.warnings);
  return take;
}

}  // namespace mogra
