// Keyframed node channels (glTF samplers, FBX curves as assimp gives them) sampled at a frame
// rate.
//
// A track is key times (seconds, strictly increasing) and values, interpolated as glTF 2.0
// specifies (§3.11 "Animations", Appendix C "Interpolation"):
//   kStep         the value of the last key at or before t;
//   kLinear       lerp for translations and scales; slerp for rotations, along the shorter arc;
//   kCubicSpline  the Hermite spline of glTF: three values per key (in-tangent, value,
//                 out-tangent), tangents scaled by the key interval; rotations normalised after.
// Before the first key a track holds its first value, after the last its last value. A sample
// time within 1e-4 of a key interval from a key takes that key's value exactly, so that frames
// sampled at a file's own key times (float seconds) reproduce its keys bit for bit.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "core/result.h"
#include "importers/take_builder.h"

namespace mogra {

enum class Interpolation : uint8_t { kStep, kLinear, kCubicSpline };

struct Vec3Track {
  std::vector<double> times;
  std::vector<glm::dvec3> values;  // one per key; three per key for kCubicSpline
  Interpolation interpolation = Interpolation::kLinear;
};

struct QuatTrack {
  std::vector<double> times;
  std::vector<glm::dquat> values;  // as Vec3Track
  Interpolation interpolation = Interpolation::kLinear;
};

// Empty when the track is well formed; otherwise what is wrong ("times are not increasing at key
// 12", "3 values for 2 keys", …), for the caller to prefix with the file location.
std::string CheckTrack(std::span<const double> times, size_t values, Interpolation interpolation);

glm::dvec3 SampleTrack(const Vec3Track& track, double t);
glm::dquat SampleTrack(const QuatTrack& track, double t);

// The frames at which a set of tracks is sampled: t = start + k * frame_time, k in [0, count),
// unless `keys` holds the times of the first frames (the file's own keys, when it is sampled at
// its own rate: frame k is then key k exactly, however the float key times drift from k × rate).
struct FrameTimes {
  double start = 0.0;
  double frame_time = 0.0;
  uint32_t count = 0;
  std::vector<double> keys;
  double At(uint32_t frame) const {
    return frame < keys.size() ? keys[frame] : start + frame * frame_time;
  }
};

// Frame times covering [first, last] key of `key_times` (every track's times): at `fps` when
// given; otherwise at the file's own rate when the longest track's keys are evenly spaced
// (within 1e-4 of an interval; its rate is rounded to a whole number of frames per second when
// within 1e-6 of one), else at 30 fps. `rate_note` says which ("120 fps, the file's keys").
// Fails when the frame count would pass `max_frames`.
Result<FrameTimes> ChooseFrameTimes(std::span<const std::span<const double>> key_times,
                                    std::optional<double> fps, uint32_t max_frames,
                                    std::string& rate_note);

}  // namespace mogra

// ---- Node hierarchies -------------------------------------------------------------------------
//
// glTF nodes and assimp's FBX nodes are one model: a tree of nodes, each with a rest TRS, some
// of them animated. A skeleton is a set of those nodes (a skin's joints, an FBX file's bones);
// NodeSkeleton places it: every node above the skeleton's root and every node between two of
// its joints (FBX pivots and pre-rotations, glTF helper nodes) is folded into the joints' local
// transforms, so that the take's global joint positions are the file's.

namespace mogra {

struct SceneNode {
  std::string name;
  int32_t parent = -1;
  glm::dvec3 translation{0.0};  // the file's units
  glm::dquat rotation{1, 0, 0, 0};
  glm::dvec3 scale{1.0};
};

struct NodeTrackSet {  // any of the three may be null: that part stays at rest
  const Vec3Track* translation = nullptr;
  const QuatTrack* rotation = nullptr;
  const Vec3Track* scale = nullptr;
};

struct NodeAnimation {
  std::string name;
  std::deque<Vec3Track> vec3_tracks;  // a deque: NodeTrackSet points into it
  std::deque<QuatTrack> quat_tracks;
  std::map<int32_t, NodeTrackSet> nodes;  // by node index
};

// Nodes with their parents; Build checks that no node is its own ancestor (in one pass, no
// recursion) and that parent indices exist.
class NodeHierarchy {
 public:
  static Result<NodeHierarchy> Build(std::vector<SceneNode> nodes);
  const std::vector<SceneNode>& nodes() const { return nodes_; }
  int32_t parent(int32_t node) const { return nodes_[static_cast<size_t>(node)].parent; }
  int32_t depth(int32_t node) const { return depth_[static_cast<size_t>(node)]; }
  // Children of each node, in node order.
  const std::vector<int32_t>& children(int32_t node) const {
    return children_[static_cast<size_t>(node)];
  }

 private:
  std::vector<SceneNode> nodes_;
  std::vector<int32_t> depth_;
  std::vector<std::vector<int32_t>> children_;
};

struct NodeSkeleton {
  std::vector<int32_t> joint_nodes;  // take joint k is node joint_nodes[k] (-1: a synthetic root)
  std::vector<NodeJoint> joints;     // names (the nodes'), parents, rest pose (metres)
  std::vector<char> placed_mask;     // the nodes that place the joints: the joints and above
  std::vector<int32_t> placed;       // those nodes, parents first
  std::vector<int32_t> joint_above;  // per joint: the node of its parent joint (-1 for the root)
};

// A non-uniform scale met while placing the joints: its node and value (the first per node).
struct ScaleIssue {
  int32_t node = -1;
  glm::dvec3 scale{1.0};
};

// The skeleton of `members` (node indices, no repeats): joints in depth-first order from the
// root, each joint's parent its nearest member ancestor. The root is the one member with no
// member above it, else the lowest common ancestor of those (which joins the joints), else a
// synthetic root at the origin named `root_name`. Names: the nodes' (MakeJointNames; renames
// are appended to `warnings`). `metres` scales translations.
Result<NodeSkeleton> SelectSkeleton(const NodeHierarchy& hierarchy,
                                    std::span<const int32_t> members, const std::string& root_name,
                                    double metres, std::vector<std::string>& warnings,
                                    std::vector<ScaleIssue>& scale_issues);

// The joints' local transforms at each frame of `times` under `animation` (null: the rest pose
// at every frame). A non-uniform scale is used as its mean and reported in `scale_issues`.
NodePoses SampleSkeleton(const NodeHierarchy& hierarchy, const NodeSkeleton& skeleton,
                         const NodeAnimation* animation, const FrameTimes& times, double metres,
                         std::vector<ScaleIssue>& scale_issues);

// Whether `animation` moves any node that places the skeleton's joints; the key times of those
// tracks go to `key_times`.
bool AnimationMoves(const NodeAnimation& animation, const NodeSkeleton& skeleton,
                    std::vector<std::span<const double>>& key_times);

}  // namespace mogra
