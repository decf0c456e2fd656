#include "core/skeleton.h"

#include "core/text.h"

#include <cmath>
#include <unordered_set>

namespace mogra {
namespace {

constexpr std::string_view kChannelNames[6] = {"Xposition", "Yposition", "Zposition",
                                               "Xrotation", "Yrotation", "Zrotation"};

bool IsFinite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

Error JointError(const RawJoint& joint, size_t index, const std::string& what) {
  return MakeError(ErrorCode::kInvalidInput,
                   "joint " + std::to_string(index) + " '" + joint.name + "': " + what);
}

JointChannels CompileChannels(const RawJoint& joint, uint32_t first) {
  JointChannels out;
  out.first = first;
  out.count = static_cast<uint8_t>(joint.channels.size());
  for (size_t k = 0; k < joint.channels.size(); ++k) {
    const ChannelType type = joint.channels[k];
    if (IsPosition(type)) {
      out.position[AxisOf(type)] = static_cast<int8_t>(k);
    } else {
      out.rotation_axis[out.rotation_count] = static_cast<uint8_t>(AxisOf(type));
      out.rotation_column[out.rotation_count] = static_cast<uint8_t>(k);
      ++out.rotation_count;
    }
  }
  return out;
}

}  // namespace

std::string_view ChannelTypeName(ChannelType type) {
  return kChannelNames[static_cast<uint8_t>(type)];
}

std::optional<ChannelType> ParseChannelType(std::string_view name) {
  for (uint8_t i = 0; i < 6; ++i) {
    if (EqualsIgnoreCase(name, kChannelNames[i])) return static_cast<ChannelType>(i);
  }
  return std::nullopt;
}

Status Validate(const RawSkeleton& raw) {
  if (raw.joints.empty()) return MakeError(ErrorCode::kInvalidInput, "skeleton has no joints");
  std::unordered_set<std::string_view> names;
  names.reserve(raw.joints.size());
  for (size_t i = 0; i < raw.joints.size(); ++i) {
    const RawJoint& joint = raw.joints[i];
    if (joint.name.empty()) return JointError(joint, i, "empty name");
    if (!names.insert(joint.name).second) return JointError(joint, i, "duplicate joint name");
    if (i == 0 && joint.parent != -1)
      return JointError(joint, i, "the first joint must be the root");
    if (i > 0 && (joint.parent < 0 || static_cast<size_t>(joint.parent) >= i)) {
      return JointError(joint, i, "parent must be an earlier joint");
    }
    if (joint.channels.size() > kMaxChannelsPerJoint) {
      return JointError(joint, i, "more than 6 channels");
    }
    unsigned seen = 0;
    for (ChannelType type : joint.channels) {
      const unsigned bit = 1u << static_cast<uint8_t>(type);
      if (seen & bit) {
        return JointError(joint, i, "channel " + std::string(ChannelTypeName(type)) + " repeated");
      }
      seen |= bit;
    }
    if (!IsFinite(joint.offset)) return JointError(joint, i, "offset is not finite");
    for (const glm::dvec3& site : joint.end_sites) {
      if (!IsFinite(site)) return JointError(joint, i, "end site offset is not finite");
    }
  }
  return Status::Ok();
}

Result<Skeleton> Skeleton::Build(const RawSkeleton& raw, double metres_per_unit) {
  MOGRA_TRY(Validate(raw));
  if (!(metres_per_unit > 0.0) || !std::isfinite(metres_per_unit)) {
    return MakeError(ErrorCode::kInvalidInput, "unit scale must be a positive number");
  }
  Skeleton s;
  const size_t n = raw.joints.size();
  s.names_.reserve(n);
  s.parents_.reserve(n);
  s.offsets_.reserve(n);
  s.channels_.reserve(n);
  for (const RawJoint& joint : raw.joints) {
    // Offsets are stored as float metres: the scaled value must fit one.
    const glm::dvec3 scaled = joint.offset * metres_per_unit;
    bool fits = IsFinite(glm::dvec3(glm::vec3(scaled)));
    for (const glm::dvec3& site : joint.end_sites)
      fits = fits && IsFinite(glm::dvec3(glm::vec3(site * metres_per_unit)));
    if (!fits) {
      return JointError(joint, s.names_.size(),
                        "offset out of range for a 32-bit float once scaled to metres");
    }
    s.names_.push_back(joint.name);
    s.parents_.push_back(joint.parent);
    s.offsets_.push_back(glm::vec3(joint.offset * metres_per_unit));
    s.channels_.push_back(CompileChannels(joint, s.channel_count_));
    for (ChannelType type : joint.channels) {
      s.column_types_.push_back(type);
      s.column_joint_.push_back(static_cast<uint32_t>(s.names_.size() - 1));
    }
    s.channel_count_ += static_cast<uint32_t>(joint.channels.size());
    for (const glm::dvec3& site : joint.end_sites) {
      s.end_sites_.push_back(
          EndSite{static_cast<uint32_t>(s.names_.size() - 1), glm::vec3(site * metres_per_unit)});
    }
  }
  return s;
}

std::span<const ChannelType> Skeleton::channel_types(uint32_t joint) const {
  const JointChannels& c = channels_[joint];
  return {column_types_.data() + c.first, c.count};
}

int32_t Skeleton::FindJoint(std::string_view name) const {
  for (size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return static_cast<int32_t>(i);
  }
  return -1;
}

std::string Skeleton::ChannelName(uint32_t column) const {
  return names_[column_joint_[column]] + "." + std::string(ChannelTypeName(column_types_[column]));
}

RawSkeleton Skeleton::ToRaw(double metres_per_unit) const {
  RawSkeleton raw;
  raw.joints.resize(names_.size());
  const double inverse = 1.0 / metres_per_unit;
  for (size_t i = 0; i < names_.size(); ++i) {
    RawJoint& joint = raw.joints[i];
    joint.name = names_[i];
    joint.parent = parents_[i];
    joint.offset = glm::dvec3(offsets_[i]) * inverse;
    const auto types = channel_types(static_cast<uint32_t>(i));
    joint.channels.assign(types.begin(), types.end());
  }
  for (const EndSite& site : end_sites_) {
    raw.joints[site.parent].end_sites.push_back(glm::dvec3(site.offset) * inverse);
  }
  return raw;
}

}  // namespace mogra
