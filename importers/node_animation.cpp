#include "importers/node_animation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mogra {
namespace {

// Sample times this close to a key (as a fraction of the key interval) take the key's value.
constexpr double kSnap = 1e-4;

struct Segment {
  size_t key = 0;       // the segment [key, key + 1]
  double u = 0.0;       // position in it, [0, 1]
  double dt = 0.0;      // its length
  bool at_key = false;  // t is at (or outside) key `key`: its value, no interpolation
};

Segment Locate(const std::vector<double>& times, double t) {
  Segment s;
  const size_t n = times.size();
  if (n == 1 || t <= times.front()) return {0, 0.0, 0.0, true};
  if (t >= times.back()) return {n - 1, 0.0, 0.0, true};
  const size_t upper = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) -
                                           times.begin());  // in [1, n - 1]
  s.key = upper - 1;
  s.dt = times[upper] - times[s.key];
  s.u = (t - times[s.key]) / s.dt;
  if (s.u < kSnap) return {s.key, 0.0, s.dt, true};
  if (s.u > 1.0 - kSnap) return {upper, 0.0, s.dt, true};
  return s;
}

template <class T>
T Hermite(const T& p0, const T& m0, const T& p1, const T& m1, double u) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 +
         (u3 - u2) * m1;
}

glm::dquat Slerp(glm::dquat a, glm::dquat b, double u) {
  double cosine = glm::dot(a, b);
  if (cosine < 0.0) {
    b = -b;
    cosine = -cosine;
  }
  if (cosine > 0.9995) return glm::normalize(a * (1.0 - u) + b * u);
  const double angle = std::acos(std::min(cosine, 1.0));
  const double s = std::sin(angle);
  return a * (std::sin((1.0 - u) * angle) / s) + b * (std::sin(u * angle) / s);
}

glm::dquat Normalized(const glm::dquat& q) {
  const double length = glm::length(q);
  return length > 0.0 && std::isfinite(length) ? q / length : glm::dquat(1, 0, 0, 0);
}

}  // namespace

std::string CheckTrack(std::span<const double> times, size_t values, Interpolation interpolation) {
  if (times.empty()) return "no keys";
  const size_t per_key = interpolation == Interpolation::kCubicSpline ? 3 : 1;
  if (values != times.size() * per_key) {
    return std::to_string(values) + " values for " + std::to_string(times.size()) + " keys" +
           (per_key == 3 ? " (cubic spline: expected 3 per key)" : "");
  }
  for (size_t k = 0; k < times.size(); ++k) {
    if (!std::isfinite(times[k]))
      return "key " + std::to_string(k) + " has a time that is not finite";
    if (k > 0 && !(times[k] > times[k - 1])) {
      return "key times are not increasing at key " + std::to_string(k);
    }
  }
  return {};
}

glm::dvec3 SampleTrack(const Vec3Track& track, double t) {
  const Segment s = Locate(track.times, t);
  const bool cubic = track.interpolation == Interpolation::kCubicSpline;
  auto value = [&](size_t k) { return track.values[cubic ? 3 * k + 1 : k]; };
  if (s.at_key || track.interpolation == Interpolation::kStep) return value(s.key);
  if (!cubic) return value(s.key) * (1.0 - s.u) + value(s.key + 1) * s.u;
  const glm::dvec3 m0 = track.values[3 * s.key + 2] * s.dt;
  const glm::dvec3 m1 = track.values[3 * (s.key + 1)] * s.dt;
  return Hermite(value(s.key), m0, value(s.key + 1), m1, s.u);
}

glm::dquat SampleTrack(const QuatTrack& track, double t) {
  const Segment s = Locate(track.times, t);
  const bool cubic = track.interpolation == Interpolation::kCubicSpline;
  auto value = [&](size_t k) { return track.values[cubic ? 3 * k + 1 : k]; };
  if (s.at_key || track.interpolation == Interpolation::kStep) return Normalized(value(s.key));
  if (!cubic) return Slerp(Normalized(value(s.key)), Normalized(value(s.key + 1)), s.u);
  const glm::dquat m0 = track.values[3 * s.key + 2] * s.dt;
  const glm::dquat m1 = track.values[3 * (s.key + 1)] * s.dt;
  return Normalized(Hermite(value(s.key), m0, value(s.key + 1), m1, s.u));
}

Result<FrameTimes> ChooseFrameTimes(std::span<const std::span<const double>> key_times,
                                    std::optional<double> fps, uint32_t max_frames,
                                    std::string& rate_note) {
  double first = 0.0, last = 0.0;
  bool any = false;
  for (std::span<const double> times : key_times) {
    if (times.empty()) continue;
    first = any ? std::min(first, times.front()) : times.front();
    last = any ? std::max(last, times.back()) : times.back();
    any = true;
  }
  FrameTimes out;
  char note[96];
  if (fps) {
    out.frame_time = 1.0 / *fps;
    std::snprintf(note, sizeof note, "%.6g fps, set by --fps", *fps);
  } else {
    // The longest track whose keys are evenly spaced gives the rate (assimp may add a stray key
    // to one track where an FBX curve had one off the frame grid).
    std::vector<std::span<const double>> tracks(key_times.begin(), key_times.end());
    std::stable_sort(tracks.begin(), tracks.end(),
                     [](auto a, auto b) { return a.size() > b.size(); });
    double step = 0.0;
    std::span<const double> reference;
    for (std::span<const double> times : tracks) {
      if (times.size() < 2) break;
      const double candidate =
          (times.back() - times.front()) / static_cast<double>(times.size() - 1);
      bool even = candidate > 0.0 && std::isfinite(candidate);
      for (size_t k = 1; even && k < times.size(); ++k) {
        const double expected = times.front() + static_cast<double>(k) * candidate;
        if (std::fabs(times[k] - expected) > kSnap * candidate) even = false;
      }
      if (even) {
        step = candidate;
        reference = times;
        break;
      }
    }
    if (step > 0.0) {
      const double rate = 1.0 / step;
      const double whole = std::round(rate);
      out.frame_time = whole > 0.0 && std::fabs(rate - whole) <= 1e-6 * whole ? 1.0 / whole : step;
      std::snprintf(note, sizeof note, "%.6g fps, the file's own key rate", 1.0 / out.frame_time);
      if (reference.front() == first) out.keys.assign(reference.begin(), reference.end());
    } else {
      out.frame_time = 1.0 / 30.0;
      std::snprintf(note, sizeof note, "30 fps (the keys are not evenly spaced: the default)");
    }
  }
  rate_note = note;
  out.start = any ? first : 0.0;
  const double span = any ? last - first : 0.0;
  const double count = std::max(std::floor(span / out.frame_time + 1e-4) + 1.0,
                                static_cast<double>(out.keys.size()));
  if (!(count >= 1.0) || count > static_cast<double>(max_frames)) {
    return MakeError(ErrorCode::kUnsupported, "the animation lasts " + std::to_string(span) +
                                                  " s: more than " + std::to_string(max_frames) +
                                                  " frames at " + rate_note);
  }
  out.count = static_cast<uint32_t>(count);
  if (out.keys.size() > out.count) out.keys.resize(out.count);
  return out;
}

}  // namespace mogra

namespace mogra {
namespace {

constexpr double kUniformScaleTolerance = 1e-4;  // relative spread of a "uniform" scale

struct Similarity {  // x ↦ t + r · (s x)
  glm::dvec3 t{0.0};
  glm::dquat r{1, 0, 0, 0};
  double s = 1.0;
};

Similarity Compose(const Similarity& a, const Similarity& b) {
  return {a.t + a.r * (a.s * b.t), a.r * b.r, a.s * b.s};
}

double MeanScale(const glm::dvec3& scale, bool& uniform) {
  const double mean = (scale.x + scale.y + scale.z) / 3.0;
  const double spread =
      std::max({std::fabs(scale.x - mean), std::fabs(scale.y - mean), std::fabs(scale.z - mean)});
  uniform = spread <= kUniformScaleTolerance * std::max(std::fabs(mean), 1e-12);
  return mean;
}

void NoteScale(std::vector<ScaleIssue>& issues, int32_t node, const glm::dvec3& scale) {
  for (const ScaleIssue& issue : issues) {
    if (issue.node == node) return;
  }
  issues.push_back({node, scale});
}

// Places the nodes of `skeleton.placed` at time t and writes each joint's local transform.
void Pose(const NodeHierarchy& hierarchy, const NodeSkeleton& skeleton,
          const NodeAnimation* animation, double t, double metres, std::vector<Similarity>& global,
          glm::dvec3* translations, glm::dquat* rotations, std::vector<ScaleIssue>& issues) {
  for (int32_t node : skeleton.placed) {
    const SceneNode& rest = hierarchy.nodes()[static_cast<size_t>(node)];
    glm::dvec3 translation = rest.translation;
    glm::dquat rotation = rest.rotation;
    glm::dvec3 scale = rest.scale;
    if (animation) {
      if (auto it = animation->nodes.find(node); it != animation->nodes.end()) {
        if (it->second.translation) translation = SampleTrack(*it->second.translation, t);
        if (it->second.rotation) rotation = SampleTrack(*it->second.rotation, t);
        if (it->second.scale) scale = SampleTrack(*it->second.scale, t);
      }
    }
    bool uniform = true;
    const double s = MeanScale(scale, uniform);
    if (!uniform) NoteScale(issues, node, scale);
    const Similarity local{translation * metres, rotation, s};
    const int32_t p = rest.parent;
    global[static_cast<size_t>(node)] =
        p >= 0 ? Compose(global[static_cast<size_t>(p)], local) : local;
  }
  for (size_t k = 0; k < skeleton.joint_nodes.size(); ++k) {
    const int32_t node = skeleton.joint_nodes[k];
    if (node < 0) {
      translations[k] = glm::dvec3(0.0);
      rotations[k] = glm::dquat(1, 0, 0, 0);
      continue;
    }
    const Similarity& g = global[static_cast<size_t>(node)];
    const int32_t above = skeleton.joint_above[k];
    if (k == 0 || above < 0) {
      translations[k] = g.t;
      rotations[k] = glm::normalize(g.r);
      continue;
    }
    const Similarity& parent = global[static_cast<size_t>(above)];
    const glm::dquat inverse = glm::conjugate(parent.r);
    translations[k] = inverse * (g.t - parent.t);
    rotations[k] = glm::normalize(inverse * g.r);
  }
}

}  // namespace

Result<NodeHierarchy> NodeHierarchy::Build(std::vector<SceneNode> nodes) {
  NodeHierarchy h;
  const size_t n = nodes.size();
  h.depth_.assign(n, -1);
  h.children_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const int32_t p = nodes[i].parent;
    if (p >= 0 && static_cast<size_t>(p) >= n) {
      return MakeError(ErrorCode::kInvalidInput, "node " + std::to_string(i) + ": parent " +
                                                     std::to_string(p) + " does not exist");
    }
    if (p >= 0) h.children_[static_cast<size_t>(p)].push_back(static_cast<int32_t>(i));
  }
  std::vector<size_t> chain;
  for (size_t i = 0; i < n; ++i) {
    chain.clear();
    size_t node = i;
    bool cycle = false;
    while (h.depth_[node] < 0) {
      chain.push_back(node);
      if (chain.size() > n) {
        cycle = true;
        break;
      }
      if (nodes[node].parent < 0) break;
      node = static_cast<size_t>(nodes[node].parent);
    }
    if (cycle) {
      return MakeError(ErrorCode::kInvalidInput,
                       "node " + std::to_string(i) + " is its own ancestor (a cycle)");
    }
    int32_t depth = h.depth_[node] >= 0 ? h.depth_[node] : -1;
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) h.depth_[*it] = ++depth;
  }
  h.nodes_ = std::move(nodes);
  return h;
}

Result<NodeSkeleton> SelectSkeleton(const NodeHierarchy& hierarchy,
                                    std::span<const int32_t> members, const std::string& root_name,
                                    double metres, std::vector<std::string>& warnings,
                                    std::vector<ScaleIssue>& scale_issues) {
  const size_t n = hierarchy.nodes().size();
  if (members.empty()) return MakeError(ErrorCode::kInvalidInput, "the skeleton has no joints");
  std::vector<char> is_joint(n, 0);
  for (int32_t node : members) {
    if (node < 0 || static_cast<size_t>(node) >= n) {
      return MakeError(ErrorCode::kInvalidInput,
                       "joint node " + std::to_string(node) + " does not exist");
    }
    if (is_joint[static_cast<size_t>(node)]) {
      return MakeError(ErrorCode::kInvalidInput,
                       "node " + std::to_string(node) + " is listed twice");
    }
    is_joint[static_cast<size_t>(node)] = 1;
  }
  auto joint_above = [&](int32_t node) {
    for (int32_t p = hierarchy.parent(node); p >= 0; p = hierarchy.parent(p)) {
      if (is_joint[static_cast<size_t>(p)]) return p;
    }
    return -1;
  };
  std::vector<int32_t> tops;
  for (int32_t node : members) {
    if (joint_above(node) < 0) tops.push_back(node);
  }
  int32_t root = tops.front();
  if (tops.size() > 1) {
    int32_t common = tops.front();
    for (size_t k = 1; k < tops.size() && common >= 0; ++k) {
      int32_t other = tops[k];
      while (common >= 0 && other >= 0 && common != other) {
        if (hierarchy.depth(common) >= hierarchy.depth(other)) {
          common = hierarchy.parent(common);
        } else {
          other = hierarchy.parent(other);
        }
      }
      if (common != other) common = -1;
    }
    root = common;
    if (root >= 0) is_joint[static_cast<size_t>(root)] = 1;
  }
  NodeSkeleton s;
  std::vector<int32_t> stack;
  if (root >= 0) {
    stack.push_back(root);
  } else {
    s.joint_nodes.push_back(-1);
    for (auto it = tops.rbegin(); it != tops.rend(); ++it) stack.push_back(*it);
  }
  while (!stack.empty()) {
    const int32_t node = stack.back();
    stack.pop_back();
    if (is_joint[static_cast<size_t>(node)]) s.joint_nodes.push_back(node);
    const auto& children = hierarchy.children(node);
    for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(*it);
  }
  std::vector<int32_t> take_index(n, -1);
  for (size_t k = 0; k < s.joint_nodes.size(); ++k) {
    if (s.joint_nodes[k] >= 0)
      take_index[static_cast<size_t>(s.joint_nodes[k])] = static_cast<int32_t>(k);
  }
  s.placed_mask.assign(n, 0);
  for (int32_t node : s.joint_nodes) {
    for (int32_t p = node; p >= 0 && !s.placed_mask[static_cast<size_t>(p)];
         p = hierarchy.parent(p)) {
      s.placed_mask[static_cast<size_t>(p)] = 1;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    if (s.placed_mask[i]) s.placed.push_back(static_cast<int32_t>(i));
  }
  std::stable_sort(s.placed.begin(), s.placed.end(),
                   [&](int32_t a, int32_t b) { return hierarchy.depth(a) < hierarchy.depth(b); });
  std::vector<std::string> names;
  s.joints.resize(s.joint_nodes.size());
  s.joint_above.assign(s.joint_nodes.size(), -1);
  for (size_t k = 0; k < s.joint_nodes.size(); ++k) {
    const int32_t node = s.joint_nodes[k];
    if (node < 0) {
      names.push_back(root_name.empty() ? "root" : root_name);
      continue;
    }
    const std::string& name = hierarchy.nodes()[static_cast<size_t>(node)].name;
    names.push_back(name.empty() ? "node" + std::to_string(node) : name);
    if (k > 0) {
      const int32_t above = joint_above(node);
      s.joint_above[k] = above;
      s.joints[k].parent = above >= 0 ? take_index[static_cast<size_t>(above)] : 0;
    }
  }
  names = MakeJointNames(names, warnings);
  for (size_t k = 0; k < s.joints.size(); ++k) s.joints[k].name = std::move(names[k]);
  // The rest pose: the offsets.
  std::vector<Similarity> global(n);
  std::vector<glm::dvec3> t(s.joints.size());
  std::vector<glm::dquat> r(s.joints.size());
  Pose(hierarchy, s, nullptr, 0.0, metres, global, t.data(), r.data(), scale_issues);
  for (size_t k = 0; k < s.joints.size(); ++k) {
    s.joints[k].rest_translation = t[k];
    s.joints[k].rest_rotation = r[k];
  }
  return s;
}

NodePoses SampleSkeleton(const NodeHierarchy& hierarchy, const NodeSkeleton& skeleton,
                         const NodeAnimation* animation, const FrameTimes& times, double metres,
                         std::vector<ScaleIssue>& scale_issues) {
  NodePoses poses;
  const size_t joints = skeleton.joint_nodes.size();
  poses.frames = times.count;
  poses.frame_time = times.frame_time;
  poses.translations.resize(static_cast<size_t>(times.count) * joints);
  poses.rotations.resize(poses.translations.size());
  std::vector<Similarity> global(hierarchy.nodes().size());
  for (uint32_t f = 0; f < times.count; ++f) {
    const double t = times.At(f);
    Pose(hierarchy, skeleton, animation, t, metres, global, poses.translations.data() + f * joints,
         poses.rotations.data() + f * joints, scale_issues);
  }
  return poses;
}

bool AnimationMoves(const NodeAnimation& animation, const NodeSkeleton& skeleton,
                    std::vector<std::span<const double>>& key_times) {
  key_times.clear();
  for (const auto& [node, tracks] : animation.nodes) {
    if (node < 0 || static_cast<size_t>(node) >= skeleton.placed_mask.size() ||
        !skeleton.placed_mask[static_cast<size_t>(node)])
      continue;
    if (tracks.translation) key_times.emplace_back(tracks.translation->times);
    if (tracks.rotation) key_times.emplace_back(tracks.rotation->times);
    if (tracks.scale) key_times.emplace_back(tracks.scale->times);
  }
  return !key_times.empty();
}

}  // namespace mogra
