// Skeleton: a joint hierarchy with its BVH channel layout.
//
// Two types, as in ozz-animation: `RawSkeleton` is the editable form that parsers fill in and
// tests build by hand; `Skeleton::Build` validates it and yields the immutable runtime type that
// FK, storage and export read. Joints are stored parents-first (a joint's parent has a smaller
// index), so every pass over the hierarchy is a flat loop: no recursion, whatever the depth.
//
// Units: a built Skeleton's offsets are in metres, Y up. Raw offsets are in the file's units; the
// builder multiplies them by `metres_per_unit`.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "core/result.h"

namespace mogra {

enum class ChannelType : uint8_t {
  kXposition = 0,
  kYposition = 1,
  kZposition = 2,
  kXrotation = 3,
  kYrotation = 4,
  kZrotation = 5,
};
inline constexpr int kMaxChannelsPerJoint = 6;

// "Xposition", "Zrotation", … as written in BVH files.
std::string_view ChannelTypeName(ChannelType type);
// Case-insensitive inverse of ChannelTypeName.
std::optional<ChannelType> ParseChannelType(std::string_view name);
inline bool IsPosition(ChannelType t) {
  return static_cast<uint8_t>(t) < 3;
}
inline int AxisOf(ChannelType t) {
  return static_cast<uint8_t>(t) % 3;
}  // 0=X 1=Y 2=Z

struct RawJoint {
  std::string name;
  int32_t parent = -1;                // index into RawSkeleton::joints; -1 for the root
  glm::dvec3 offset{0.0};             // from the parent, in file units
  std::vector<ChannelType> channels;  // in file order; 0 to 6, no repeats
  std::vector<glm::dvec3> end_sites;  // leaf offsets ("End Site"), in file units
};

// Exactly one root (joint 0). Parents precede children.
struct RawSkeleton {
  std::vector<RawJoint> joints;
};

// Checks the invariants Build relies on. The message names the offending joint.
Status Validate(const RawSkeleton& raw);

// Where a joint's channels sit in a frame and how they turn into a local transform.
struct JointChannels {
  uint32_t first = 0;                 // first column of this joint in a frame
  uint8_t count = 0;                  // number of channels (0..6)
  int8_t position[3] = {-1, -1, -1};  // column (relative to first) of X/Y/Z position, or -1
  uint8_t rotation_count = 0;
  uint8_t rotation_axis[3] = {0, 0, 0};    // axes in the order they apply (BVH file order)
  uint8_t rotation_column[3] = {0, 0, 0};  // columns relative to first
  bool has_position() const { return position[0] >= 0 || position[1] >= 0 || position[2] >= 0; }
};

struct EndSite {
  uint32_t parent = 0;
  glm::vec3 offset{0.0f};  // metres
};

class Skeleton {
 public:
  Skeleton() = default;
  static Result<Skeleton> Build(const RawSkeleton& raw, double metres_per_unit = 1.0);

  uint32_t joint_count() const { return static_cast<uint32_t>(names_.size()); }
  uint32_t channel_count() const { return channel_count_; }
  const std::string& name(uint32_t joint) const { return names_[joint]; }
  int32_t parent(uint32_t joint) const { return parents_[joint]; }
  const glm::vec3& offset(uint32_t joint) const { return offsets_[joint]; }  // metres
  const JointChannels& channels(uint32_t joint) const { return channels_[joint]; }
  std::span<const ChannelType> channel_types(uint32_t joint) const;
  std::span<const EndSite> end_sites() const { return end_sites_; }
  std::span<const int32_t> parents() const { return parents_; }

  // Index of the joint with this exact name, or -1.
  int32_t FindJoint(std::string_view name) const;
  // "Joint.Xrotation" for a frame column; the storage layer names EXR channels with it.
  std::string ChannelName(uint32_t column) const;
  uint32_t ChannelJoint(uint32_t column) const { return column_joint_[column]; }
  ChannelType ChannelTypeAt(uint32_t column) const { return column_types_[column]; }

  // Back to the editable form, offsets divided by `metres_per_unit` (1 gives metres).
  RawSkeleton ToRaw(double metres_per_unit = 1.0) const;

 private:
  std::vector<std::string> names_;
  std::vector<int32_t> parents_;
  std::vector<glm::vec3> offsets_;
  std::vector<JointChannels> channels_;
  std::vector<ChannelType> column_types_;  // one per frame column
  std::vector<uint32_t> column_joint_;     // one per frame column
  std::vector<EndSite> end_sites_;
  uint32_t channel_count_ = 0;
};

}  // namespace mogra
