#include "body/body_mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <span>

#include <glm/geometric.hpp>

#include "body/body_joints.h"
#include "core/fk.h"
#include "core/skeleton_tree.h"

namespace mogra {
namespace {

constexpr float kReferenceLegLength = 0.86f;  // metres, thigh + shin of an adult: scale 1
constexpr float kMinBone = 1e-4f;             // metres; shorter bones are merged into the next
constexpr int kLimbSides = 14;
constexpr int kTorsoSides = 20;
constexpr int kHeadSides = 18;
constexpr int kNeckSides = 12;
constexpr int kBoneSides = 10;  // per-bone capsules
constexpr int kCapRings = 3;    // rings of a rounded tube end, pole excluded
const glm::vec3 kUp(0.0f, 1.0f, 0.0f);

glm::vec3 SafeNormalize(const glm::vec3& v, const glm::vec3& fallback) {
  const float length = glm::length(v);
  return length > 1e-8f && std::isfinite(length) ? v / length : fallback;
}

// Any unit vector perpendicular to the unit vector `d`.
glm::vec3 Perpendicular(const glm::vec3& d) {
  const glm::vec3 reference = std::abs(d.y) < 0.9f ? kUp : glm::vec3(1, 0, 0);
  return glm::normalize(glm::cross(reference, d));
}

// `v` without its component along the unit vector `d`, normalised (`fallback` when parallel).
glm::vec3 Orthogonal(const glm::vec3& v, const glm::vec3& d, const glm::vec3& fallback) {
  return SafeNormalize(v - glm::dot(v, d) * d, fallback);
}

// ---- Skinning along a chain of joints -----------------------------------------------------

// A polyline through joint positions; bone i (points i → i+1) moves with drivers[i + 1],
// the part before the first point with drivers[0], the part after the last with drivers.back().
// Across point j the weight goes from drivers[j] to drivers[j + 1] over [at[j] ± blend[j]].
struct SkinPath {
  std::vector<glm::vec3> points;
  std::vector<float> at;  // arc length of each point
  std::vector<uint16_t> drivers;
  std::vector<float> blend;
};

struct Influence {
  uint16_t a = 0, b = 0;
  float wb = 0.0f;  // weight of b; a gets 1 - wb
};

// `chain` runs from an ancestor down to a descendant (at least one joint). Bones shorter than
// kMinBone are merged into the next one, so that every blend zone has room.
SkinPath ChainPath(std::span<const glm::vec3> pose, std::span<const int32_t> chain,
                   uint16_t upstream, uint16_t downstream, float blend_first,
                   float blend_interior, float blend_last) {
  SkinPath path;
  path.points.push_back(pose[chain[0]]);
  path.at.push_back(0.0f);
  path.drivers.push_back(upstream);
  for (size_t k = 1; k < chain.size(); ++k) {
    const float length = glm::distance(pose[chain[k]], path.points.back());
    if (!(length >= kMinBone)) continue;
    path.points.push_back(pose[chain[k]]);
    path.at.push_back(path.at.back() + length);
    path.drivers.push_back(static_cast<uint16_t>(chain[k - 1]));
  }
  path.drivers.push_back(downstream);
  const size_t n = path.points.size() - 1;
  path.blend.assign(n + 1, blend_interior);
  path.blend.front() = blend_first;
  path.blend.back() = blend_last;
  for (size_t j = 0; j <= n; ++j) {  // zones never overlap: at most two joints per vertex
    if (j > 0) path.blend[j] = std::min(path.blend[j], 0.45f * (path.at[j] - path.at[j - 1]));
    if (j < n) path.blend[j] = std::min(path.blend[j], 0.45f * (path.at[j + 1] - path.at[j]));
  }
  return path;
}

// Arc-length parameter of `p` on the path, extrapolated before the first and after the last
// point along the end bones.
float Project(const SkinPath& path, const glm::vec3& p) {
  const size_t n = path.points.size() - 1;
  if (n == 0) return 0.0f;
  float best_distance = INFINITY, best_s = 0.0f;
  for (size_t i = 0; i < n; ++i) {
    const glm::vec3 bone = path.points[i + 1] - path.points[i];
    const float length = path.at[i + 1] - path.at[i];
    const float along = glm::dot(p - path.points[i], bone) / length;
    float clamped = std::clamp(along, 0.0f, length);
    if (i == 0 && along < 0.0f) clamped = along;
    if (i + 1 == n && along > length) clamped = along;
    const glm::vec3 nearest = path.points[i] + (clamped / length) * bone;
    const float distance = glm::distance(p, nearest);
    if (distance < best_distance) {
      best_distance = distance;
      best_s = path.at[i] + clamped;
    }
  }
  return best_s;
}

Influence Weigh(const SkinPath& path, float s) {
  const size_t n = path.at.size() - 1;
  size_t nearest = 0;
  for (size_t j = 1; j <= n; ++j) {
    if (std::abs(s - path.at[j]) < std::abs(s - path.at[nearest])) nearest = j;
  }
  const float h = path.blend[nearest];
  const float delta = s - path.at[nearest];
  if (h > 0.0f && std::abs(delta) < h) {
    const float x = (delta + h) / (2.0f * h);
    return {path.drivers[nearest], path.drivers[nearest + 1], x * x * (3.0f - 2.0f * x)};
  }
  const uint16_t driver = delta < 0.0f ? path.drivers[nearest] : path.drivers[nearest + 1];
  return {driver, driver, 0.0f};
}

// ---- Mesh assembly ------------------------------------------------------------------------

class MeshBuilder {
 public:
  explicit MeshBuilder(BodyMesh& mesh) : mesh_(mesh) {}

  uint32_t Vertex(const glm::vec3& p, const Influence& influence) {
    mesh_.positions.push_back(p);
    mesh_.normals.emplace_back(0.0f);
    if (influence.a == influence.b || influence.wb <= 0.0f || influence.wb >= 1.0f) {
      const uint16_t joint = influence.wb >= 1.0f ? influence.b : influence.a;
      mesh_.joints.insert(mesh_.joints.end(), {joint, 0, 0, 0});
      mesh_.weights.insert(mesh_.weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
    } else {
      mesh_.joints.insert(mesh_.joints.end(), {influence.a, influence.b, 0, 0});
      mesh_.weights.insert(mesh_.weights.end(), {1.0f - influence.wb, influence.wb, 0.0f, 0.0f});
    }
    return static_cast<uint32_t>(mesh_.positions.size() - 1);
  }

  // A triangle wound counter-clockwise seen from outside: `inside` is a point inside the piece
  // near the triangle (a tube's axis, a box's centre).
  void Triangle(BodySurface surface, uint32_t a, uint32_t b, uint32_t c, const glm::vec3& inside) {
    const glm::vec3& pa = mesh_.positions[a];
    glm::vec3 normal = glm::cross(mesh_.positions[b] - pa, mesh_.positions[c] - pa);
    const glm::vec3 centre = (pa + mesh_.positions[b] + mesh_.positions[c]) / 3.0f;
    if (glm::dot(normal, centre - inside) < 0.0f) {
      std::swap(b, c);
      normal = -normal;
    }
    mesh_.triangles[static_cast<size_t>(surface)].insert(
        mesh_.triangles[static_cast<size_t>(surface)].end(), {a, b, c});
    for (uint32_t v : {a, b, c}) mesh_.normals[v] += normal;  // area-weighted
  }

  void FinishNormals() {
    for (size_t v = 0; v < mesh_.normals.size(); ++v) {
      mesh_.normals[v] = SafeNormalize(mesh_.normals[v], kUp);
    }
  }

 private:
  BodyMesh& mesh_;
};

// One cross-section of a tube: an ellipse with half-axes ru along u and rv along v.
struct Ring {
  glm::vec3 centre, u, v;
  float ru = 0.0f, rv = 0.0f;
  BodySurface surface = BodySurface::kSkin;  // of the band from this ring to the next
};

// A closed tube through `rings`, with a pole vertex before the first ring and after the last.
// Every vertex of a ring takes the ring centre's weights on `path`.
void AppendTube(MeshBuilder& builder, std::span<const Ring> rings, int sides,
                const glm::vec3& first_pole, const glm::vec3& last_pole, const SkinPath& path) {
  const uint32_t pole_a = builder.Vertex(first_pole, Weigh(path, Project(path, first_pole)));
  std::vector<uint32_t> start(rings.size());
  for (size_t k = 0; k < rings.size(); ++k) {
    const Ring& r = rings[k];
    const Influence influence = Weigh(path, Project(path, r.centre));
    for (int j = 0; j < sides; ++j) {
      const double theta = 2.0 * std::numbers::pi * j / sides;
      const glm::vec3 p = r.centre + r.ru * static_cast<float>(std::cos(theta)) * r.u +
                          r.rv * static_cast<float>(std::sin(theta)) * r.v;
      const uint32_t index = builder.Vertex(p, influence);
      if (j == 0) start[k] = index;
    }
  }
  const uint32_t pole_b = builder.Vertex(last_pole, Weigh(path, Project(path, last_pole)));
  const auto at = [&](size_t k, int j) { return start[k] + static_cast<uint32_t>(j % sides); };
  for (int j = 0; j < sides; ++j) {
    builder.Triangle(rings.front().surface, pole_a, at(0, j), at(0, j + 1),
                     0.5f * (first_pole + rings.front().centre));
    for (size_t k = 0; k + 1 < rings.size(); ++k) {
      const glm::vec3 axis = 0.5f * (rings[k].centre + rings[k + 1].centre);
      builder.Triangle(rings[k].surface, at(k, j), at(k, j + 1), at(k + 1, j + 1), axis);
      builder.Triangle(rings[k].surface, at(k, j), at(k + 1, j + 1), at(k + 1, j), axis);
    }
    builder.Triangle(rings.back().surface, pole_b, at(rings.size() - 1, j + 1),
                     at(rings.size() - 1, j), 0.5f * (last_pole + rings.back().centre));
  }
}

// A convex hexahedron: corners 0-3 one face, 4-7 the opposite one in the same order; rigid to
// `joint`. Four vertices per face, so that its normals stay flat.
void AppendBox(MeshBuilder& builder, const std::array<glm::vec3, 8>& c, uint16_t joint,
               BodySurface surface) {
  glm::vec3 centre(0.0f);
  for (const glm::vec3& p : c) centre += p / 8.0f;
  const int faces[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4},
                           {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  for (const auto& face : faces) {
    uint32_t v[4];
    for (int k = 0; k < 4; ++k) v[k] = builder.Vertex(c[face[k]], {joint, joint, 0.0f});
    builder.Triangle(surface, v[0], v[1], v[2], centre);
    builder.Triangle(surface, v[0], v[2], v[3], centre);
  }
}

// Radius along a limb: piecewise linear through (t, radius) samples, t in [0, 1].
struct Profile {
  std::vector<std::pair<float, float>> samples;
};

struct LimbSpec {
  glm::vec3 a, b;        // axis ends (joint positions)
  Profile profile;       // radius along a → b
  float cap_a = 1.0f;    // depth of the rounded ends, in radii
  float cap_b = 1.0f;
  float shorts_until = 0.0f;  // t below which the band is shorts, else skin
};

void AppendLimb(MeshBuilder& builder, const LimbSpec& limb, const SkinPath& path) {
  const glm::vec3 d = SafeNormalize(limb.b - limb.a, kUp);
  const float length = glm::distance(limb.a, limb.b);
  const glm::vec3 u = Perpendicular(d);
  const glm::vec3 v = glm::cross(d, u);
  const auto surface_at = [&](float t) {
    return t < limb.shorts_until ? BodySurface::kShorts : BodySurface::kSkin;
  };
  std::vector<Ring> rings;
  const float ra = limb.profile.samples.front().second;
  const float rb = limb.profile.samples.back().second;
  for (int k = 1; k <= kCapRings; ++k) {  // from the pole towards the first body ring
    const double phi = 0.5 * std::numbers::pi * k / (kCapRings + 1);
    const float r = ra * static_cast<float>(std::sin(phi));
    const float back = limb.cap_a * ra * static_cast<float>(std::cos(phi));
    rings.push_back({limb.a - back * d, u, v, r, r, surface_at(0.0f)});
  }
  const auto& samples = limb.profile.samples;
  for (size_t i = 0; i < samples.size(); ++i) {
    const float t = samples[i].first;
    const float next = i + 1 < samples.size() ? samples[i + 1].first : 1.0f;
    rings.push_back(
        {limb.a + t * length * d, u, v, samples[i].second, samples[i].second,
         surface_at(0.5f * (t + next))});
  }
  for (int k = kCapRings; k >= 1; --k) {
    const double phi = 0.5 * std::numbers::pi * k / (kCapRings + 1);
    const float r = rb * static_cast<float>(std::sin(phi));
    const float ahead = limb.cap_b * rb * static_cast<float>(std::cos(phi));
    rings.push_back({limb.b + ahead * d, u, v, r, r, BodySurface::kSkin});
  }
  AppendTube(builder, rings, kLimbSides, limb.a - limb.cap_a * ra * d, limb.b + limb.cap_b * rb * d,
             path);
}

// ---- Poses --------------------------------------------------------------------------------

struct Pose {
  std::vector<glm::vec3> positions;
  std::vector<glm::quat> rotations;
};

Pose RestPose(const Skeleton& skeleton) {
  Pose pose;
  pose.positions = RestPositions<float>(skeleton);
  pose.rotations.assign(skeleton.joint_count(), glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  return pose;
}

Pose FramePose(const Skeleton& skeleton, const Motion& motion, uint32_t f) {
  Pose pose;
  pose.positions.resize(skeleton.joint_count());
  pose.rotations.resize(skeleton.joint_count());
  ComputeGlobalPose(skeleton, motion.frame(f), pose.positions, pose.rotations);
  return pose;
}

float LegLength(const Skeleton& skeleton, const LegJoints& leg) {
  float length = 0.0f;  // bones are rigid: the sum of the chain's offsets is pose-independent
  for (int32_t j = leg.foot; j >= 0 && j != leg.hip; j = skeleton.parent(static_cast<uint32_t>(j))) {
    length += glm::length(skeleton.offset(static_cast<uint32_t>(j)));
  }
  return length;
}

bool Finite(const Pose& pose) {
  for (const glm::vec3& p : pose.positions) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return false;
  }
  return true;
}

// Standing upright, Y up: the head well above the pelvis, both ankles well below it.
bool Stands(const Pose& pose, const BodyJoints& body, float leg_length) {
  const float pelvis = pose.positions[body.feet.pelvis].y;
  return Finite(pose) && pose.positions[body.key.head].y - pelvis > 0.3f * leg_length &&
         pelvis - pose.positions[body.feet.left.foot].y > 0.55f * leg_length &&
         pelvis - pose.positions[body.feet.right.foot].y > 0.55f * leg_length;
}

// ---- The body -----------------------------------------------------------------------------

// Joints from `ancestor` down to `descendant`, both included.
std::vector<int32_t> Chain(const Skeleton& skeleton, int32_t ancestor, int32_t descendant) {
  std::vector<int32_t> chain;
  for (int32_t j = descendant; j >= 0; j = skeleton.parent(static_cast<uint32_t>(j))) {
    chain.push_back(j);
    if (j == ancestor) break;
  }
  std::reverse(chain.begin(), chain.end());
  return chain;
}

uint16_t ParentOrSelf(const Skeleton& skeleton, int32_t joint) {
  const int32_t parent = skeleton.parent(static_cast<uint32_t>(joint));
  return static_cast<uint16_t>(parent >= 0 ? parent : joint);
}

// The middle joint of a limb (knee, elbow): the dialect's when it lies between `top` and
// `bottom`, else the first ancestor of `bottom` at least `min_distance` from it, below `top`.
int32_t MiddleJoint(const Skeleton& skeleton, std::span<const glm::vec3> pose, int32_t top,
                    int32_t bottom, int32_t named, float min_distance) {
  if (named >= 0 && named != top && named != bottom && IsInSubtree(skeleton, named, top) &&
      IsInSubtree(skeleton, bottom, named)) {
    return named;
  }
  for (int32_t j = skeleton.parent(static_cast<uint32_t>(bottom)); j >= 0 && j != top;
       j = skeleton.parent(static_cast<uint32_t>(j))) {
    if (glm::distance(pose[j], pose[bottom]) >= min_distance) return j;
  }
  return -1;
}

struct Frame {  // the body's axes in the bind pose
  glm::vec3 up, lateral, forward;  // lateral: towards the body's left
};

class BodyBuilder {
 public:
  BodyBuilder(const Skeleton& skeleton, const Pose& pose, const BodyJoints& body,
              const std::optional<DialectMatch>& match, float leg_length, MeshBuilder& builder)
      : skeleton_(skeleton),
        p_(pose.positions),
        rot_(pose.rotations),
        body_(body),
        match_(match),
        s_(leg_length / kReferenceLegLength),
        builder_(builder) {}

  void Build() {
    const LegJoints* legs[2] = {&body_.feet.left, &body_.feet.right};
    const int32_t hands[2] = {body_.key.left_hand, body_.key.right_hand};
    const Side sides[2] = {Side::kLeft, Side::kRight};
    const int32_t branch = CommonAncestor(skeleton_, hands[0], hands[1]);
    int32_t shoulders[2] = {-1, -1}, elbows[2] = {-1, -1};
    for (int k = 0; k < 2; ++k) {
      const int32_t hand = hands[k];
      elbows[k] = MiddleJoint(skeleton_, p_, branch, hand, Named(BodyPart::kForearm, sides[k]),
                              0.15f * kReferenceLegLength * s_);
      if (elbows[k] < 0) elbows[k] = skeleton_.parent(static_cast<uint32_t>(hand));
      shoulders[k] = MiddleJoint(skeleton_, p_, branch, elbows[k],
                                 Named(BodyPart::kUpperArm, sides[k]),
                                 0.15f * kReferenceLegLength * s_);
      if (shoulders[k] < 0) shoulders[k] = skeleton_.parent(static_cast<uint32_t>(elbows[k]));
    }
    const glm::vec3 hip_l = p_[legs[0]->hip], hip_r = p_[legs[1]->hip];
    const glm::vec3 sh_l = p_[shoulders[0]], sh_r = p_[shoulders[1]];
    const glm::vec3 hip_centre = 0.5f * (hip_l + hip_r);
    const glm::vec3 shoulder_centre = 0.5f * (sh_l + sh_r);
    frame_.up = SafeNormalize(shoulder_centre - hip_centre, kUp);
    frame_.lateral = Orthogonal(hip_l - hip_r, frame_.up, Perpendicular(frame_.up));
    frame_.forward = glm::cross(frame_.lateral, frame_.up);

    for (int k = 0; k < 2; ++k) Leg(*legs[k], sides[k]);
    for (int k = 0; k < 2; ++k) Arm(shoulders[k], elbows[k], hands[k]);
    const int32_t chest = CommonAncestor(skeleton_, shoulders[0], shoulders[1]);
    Torso(hip_l, hip_r, sh_l, sh_r, chest >= 0 ? chest : branch);
    NeckAndHead(shoulder_centre, chest >= 0 ? chest : branch);
  }

 private:
  int32_t Named(BodyPart part, Side side) const {
    return match_ ? match_->joint(part, side) : -1;
  }

  void Leg(const LegJoints& leg, Side side) {
    const float min_shin = 0.3f * glm::distance(p_[leg.hip], p_[leg.foot]);
    const int32_t knee =
        MiddleJoint(skeleton_, p_, leg.hip, leg.foot, Named(BodyPart::kShin, side), min_shin);
    const glm::vec3 hip = p_[leg.hip], ankle = p_[leg.foot];
    const glm::vec3 knee_at = knee >= 0 ? p_[knee] : 0.5f * (hip + ankle);
    const std::vector<int32_t> chain = Chain(skeleton_, leg.hip, leg.foot);
    const SkinPath path = ChainPath(p_, chain, ParentOrSelf(skeleton_, leg.hip),
                                    static_cast<uint16_t>(leg.foot), 0.05f * s_, 0.06f * s_,
                                    0.035f * s_);
    const float s = s_;
    AppendLimb(builder_,
               {hip, knee_at,
                {{{0.0f, 0.085f * s}, {0.15f, 0.088f * s}, {0.4f, 0.078f * s}, {0.55f, 0.071f * s},
                  {0.8f, 0.06f * s}, {1.0f, 0.052f * s}}},
                0.6f, 1.0f, 0.55f},
               path);
    AppendLimb(builder_,
               {knee_at, ankle,
                {{{0.0f, 0.052f * s}, {0.12f, 0.055f * s}, {0.3f, 0.058f * s}, {0.6f, 0.045f * s},
                  {0.85f, 0.035f * s}, {1.0f, 0.032f * s}}},
                1.0f, 0.8f, 0.0f},
               path);
    Foot(leg, ankle);
  }

  void Foot(const LegJoints& leg, const glm::vec3& ankle) {
    const float s = s_;
    const bool has_toe = leg.toe >= 0;
    const glm::vec3 toe = has_toe ? p_[leg.toe] : ankle;
    glm::vec3 forward = toe - ankle;
    forward.y = 0.0f;
    forward = SafeNormalize(forward, SafeNormalize({frame_.forward.x, 0.0f, frame_.forward.z},
                                                   glm::vec3(0, 0, 1)));
    const glm::vec3 side = glm::normalize(glm::cross(kUp, forward));
    const float ball = has_toe ? std::max(glm::dot(toe - ankle, forward), 0.08f * s) : 0.14f * s;
    float tip = ball + 0.06f * s;
    float lowest = toe.y;  // the sole: just under the lowest point of the toe and its end sites
    if (has_toe) {
      for (const EndSite& site : skeleton_.end_sites()) {
        if (site.parent != static_cast<uint32_t>(leg.toe)) continue;
        const glm::vec3 end = toe + rot_[leg.toe] * site.offset;
        tip = std::max(tip, glm::dot(end - ankle, forward) + 0.01f * s);
        lowest = std::min(lowest, end.y);
      }
    }
    const float sole = std::min(has_toe ? lowest - 0.012f * s : ankle.y - 0.075f * s,
                                ankle.y - 0.045f * s);
    const glm::vec3 base(ankle.x, sole, ankle.z);
    const auto at = [&](float along, float across, float height) {
      return base + along * forward + across * side + height * kUp;
    };
    const float heel = -0.06f * s, heel_w = 0.04f * s, ball_w = 0.05f * s, tip_w = 0.043f * s;
    const float heel_top = ankle.y - sole + 0.03f * s, ball_top = 0.055f * s, tip_top = 0.035f * s;
    AppendBox(builder_,
              {at(heel, -heel_w, 0), at(heel, heel_w, 0), at(ball, ball_w, 0),
               at(ball, -ball_w, 0), at(heel, -heel_w, heel_top), at(heel, heel_w, heel_top),
               at(ball, ball_w, ball_top), at(ball, -ball_w, ball_top)},
              static_cast<uint16_t>(leg.foot), BodySurface::kShoes);
    AppendBox(builder_,
              {at(ball, -ball_w, 0), at(ball, ball_w, 0), at(tip, tip_w, 0), at(tip, -tip_w, 0),
               at(ball, -ball_w, ball_top), at(ball, ball_w, ball_top), at(tip, tip_w, tip_top),
               at(tip, -tip_w, tip_top)},
              static_cast<uint16_t>(has_toe ? leg.toe : leg.foot), BodySurface::kShoes);
  }

  void Arm(int32_t shoulder, int32_t elbow, int32_t hand) {
    const float s = s_;
    const glm::vec3 a = p_[shoulder], e = p_[elbow], w = p_[hand];
    const std::vector<int32_t> chain = Chain(skeleton_, shoulder, hand);
    const SkinPath path = ChainPath(p_, chain, ParentOrSelf(skeleton_, shoulder),
                                    static_cast<uint16_t>(hand), 0.045f * s, 0.045f * s,
                                    0.03f * s);
    AppendLimb(builder_,
               {a, e,
                {{{0.0f, 0.05f * s}, {0.3f, 0.049f * s}, {0.7f, 0.041f * s}, {1.0f, 0.037f * s}}},
                1.0f, 1.0f, 0.0f},
               path);
    AppendLimb(builder_,
               {e, w,
                {{{0.0f, 0.037f * s}, {0.25f, 0.04f * s}, {0.7f, 0.031f * s}, {1.0f, 0.026f * s}}},
                1.0f, 0.7f, 0.0f},
               path);
    // The hand: a flat box along the forearm, its width across the body's forward axis.
    const glm::vec3 along = SafeNormalize(w - e, -kUp);
    const glm::vec3 width = Orthogonal(frame_.forward, along, Perpendicular(along));
    const glm::vec3 thick = glm::cross(along, width);
    const float length = 0.15f * s, wrist_w = 0.032f * s, knuckle_w = 0.04f * s;
    const float wrist_t = 0.02f * s, tip_t = 0.014f * s;
    const glm::vec3 start = w - 0.01f * s * along, end = w + length * along;
    AppendBox(builder_,
              {start - wrist_w * width - wrist_t * thick, start + wrist_w * width - wrist_t * thick,
               start + wrist_w * width + wrist_t * thick, start - wrist_w * width + wrist_t * thick,
               end - knuckle_w * width - tip_t * thick, end + knuckle_w * width - tip_t * thick,
               end + knuckle_w * width + tip_t * thick, end - knuckle_w * width + tip_t * thick},
              static_cast<uint16_t>(hand), BodySurface::kSkin);
  }

  void Torso(const glm::vec3& hip_l, const glm::vec3& hip_r, const glm::vec3& sh_l,
             const glm::vec3& sh_r, int32_t chest) {
    const float s = s_;
    const glm::vec3 bottom = 0.5f * (hip_l + hip_r) - 0.04f * s * frame_.up;
    const glm::vec3 top = 0.5f * (sh_l + sh_r) + 0.01f * s * frame_.up;
    const float height = glm::dot(top - bottom, frame_.up);
    const float hw = 0.5f * glm::distance(hip_l, hip_r) + 0.075f * s;
    const float sw = std::max(0.5f * glm::distance(sh_l, sh_r), 1.05f * hw);
    const glm::vec3 lat_top = Orthogonal(sh_l - sh_r, frame_.up, frame_.lateral);
    struct Section {
      float tau, width, depth;  // tau: 0 at the bottom ring, 1 at the shoulder line
    };
    const float waist = 0.5f * (hw + sw);
    const Section sections[] = {
        {-0.035f / std::max(height, 0.1f), 0.72f * hw, 0.5f * hw},
        {0.0f, 0.92f * hw, 0.62f * hw},      {0.12f, 1.0f * hw, 0.66f * hw},
        {0.3f, 0.97f * hw, 0.63f * hw},      {0.38f, 0.93f * waist, 0.6f * waist},
        {0.5f, 0.9f * waist, 0.57f * waist}, {0.72f, 0.97f * sw, 0.62f * sw},
        {0.88f, 1.0f * sw, 0.6f * sw},       {1.0f, 0.95f * sw, 0.52f * sw},
        {1.0f + 0.04f * s / std::max(height, 0.1f), 0.75f * sw, 0.42f * sw},
    };
    std::vector<Ring> rings;
    for (const Section& section : sections) {
      const float tau = section.tau;
      const glm::vec3 lateral = Orthogonal(
          glm::mix(frame_.lateral, lat_top, std::clamp(tau, 0.0f, 1.0f)), frame_.up,
          frame_.lateral);
      rings.push_back({bottom + tau * height * frame_.up, lateral,
                       glm::cross(frame_.up, lateral), section.width, section.depth,
                       tau < 0.38f ? BodySurface::kShorts : BodySurface::kJersey});
    }
    const std::vector<int32_t> chain = Chain(skeleton_, body_.feet.pelvis, chest);
    const SkinPath path =
        ChainPath(p_, chain, static_cast<uint16_t>(body_.feet.pelvis),
                  static_cast<uint16_t>(chest), 0.06f * s, 0.07f * s, 0.05f * s);
    AppendTube(builder_, rings, kTorsoSides, bottom - 0.065f * s * frame_.up,
               top + 0.07f * s * frame_.up, path);
  }

  void NeckAndHead(const glm::vec3& shoulder_centre, int32_t chest) {
    const float s = s_;
    const int32_t head = body_.key.head;
    const std::vector<int32_t> chain = Chain(skeleton_, chest, head);
    const SkinPath path = ChainPath(p_, chain, ParentOrSelf(skeleton_, chest),
                                    static_cast<uint16_t>(head), 0.04f * s, 0.04f * s, 0.04f * s);
    const glm::vec3 head_at = p_[head];
    glm::vec3 head_up = SafeNormalize(head_at - shoulder_centre, frame_.up);
    for (const EndSite& site : skeleton_.end_sites()) {
      if (site.parent == static_cast<uint32_t>(head) && glm::length(site.offset) > 0.01f) {
        head_up = SafeNormalize(rot_[head] * site.offset, head_up);
      }
    }
    // The neck: from inside the torso's top to the head joint.
    const glm::vec3 neck_bottom = shoulder_centre - 0.02f * s * frame_.up;
    const glm::vec3 neck_d = SafeNormalize(head_at - neck_bottom, frame_.up);
    const glm::vec3 nu = Perpendicular(neck_d), nv = glm::cross(neck_d, nu);
    const float neck_r = 0.052f * s;
    std::vector<Ring> neck;
    const float neck_length = glm::distance(head_at, neck_bottom);
    for (float t : {0.0f, 0.35f, 0.7f, 1.0f}) {
      neck.push_back({neck_bottom + t * neck_length * neck_d, nu, nv, neck_r, neck_r});
    }
    AppendTube(builder_, neck, kNeckSides, neck_bottom - 0.02f * s * neck_d,
               head_at + 0.02f * s * neck_d, path);

    // The head: an ellipsoid above the head joint, a little forward (the face).
    const glm::vec3 lateral = Orthogonal(frame_.lateral, head_up, Perpendicular(head_up));
    const glm::vec3 forward = glm::cross(lateral, head_up);
    const float hh = 0.115f * s, hl = 0.078f * s, hf = 0.098f * s;
    const glm::vec3 centre = head_at + 0.065f * s * head_up + 0.012f * s * forward;
    constexpr int kLatitudes = 12;
    std::vector<Ring> rings;
    for (int i = 1; i < kLatitudes; ++i) {
      const double phi = std::numbers::pi * i / kLatitudes;  // from the bottom
      const float c = static_cast<float>(std::cos(phi)), sn = static_cast<float>(std::sin(phi));
      rings.push_back(
          {centre - hh * c * head_up, lateral, glm::cross(head_up, lateral), hl * sn, hf * sn});
    }
    AppendTube(builder_, rings, kHeadSides, centre - hh * head_up, centre + hh * head_up, path);
  }

  const Skeleton& skeleton_;
  std::span<const glm::vec3> p_;
  std::span<const glm::quat> rot_;
  const BodyJoints& body_;
  const std::optional<DialectMatch>& match_;
  float s_;
  MeshBuilder& builder_;
  Frame frame_;
};

// One tapered capsule per bone (joint → child joint, joint → end site), in the rest pose.
void AppendBoneCapsules(const Skeleton& skeleton, std::span<const glm::vec3> rest,
                        MeshBuilder& builder) {
  bool any = false;
  const auto bone = [&](uint32_t joint, const glm::vec3& end, uint16_t downstream) {
    const glm::vec3 a = rest[joint];
    const float length = glm::distance(a, end);
    if (!(length >= 1e-3f) || !std::isfinite(length)) return;
    any = true;
    const float r = std::clamp(0.11f * length, 0.008f, 0.05f);
    SkinPath path;
    path.points = {a, end};
    path.at = {0.0f, length};
    path.drivers = {ParentOrSelf(skeleton, static_cast<int32_t>(joint)),
                    static_cast<uint16_t>(joint), downstream};
    path.blend = {std::min(0.8f * r, 0.45f * length), std::min(0.6f * r, 0.45f * length)};
    const glm::vec3 d = (end - a) / length;
    const glm::vec3 u = Perpendicular(d), v = glm::cross(d, u);
    std::vector<Ring> rings;
    const float radii[] = {0.55f * r, r, 0.9f * r, 0.75f * r, 0.4f * r};
    const float along[] = {-0.6f * r, 0.0f, 0.5f * length, length, length + 0.5f * r};
    for (int k = 0; k < 5; ++k) {
      rings.push_back({a + along[k] * d, u, v, radii[k], radii[k], BodySurface::kJersey});
    }
    AppendTube(builder, rings, kBoneSides, a - 0.85f * r * d, end + 0.7f * r * d, path);
  };
  for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
    const int32_t p = skeleton.parent(j);
    if (p >= 0) bone(static_cast<uint32_t>(p), rest[j], static_cast<uint16_t>(j));
  }
  for (const EndSite& site : skeleton.end_sites()) {
    bone(site.parent, rest[site.parent] + site.offset, static_cast<uint16_t>(site.parent));
  }
  if (!any) {  // no bone at all: a small cube at the root
    const float h = 0.02f;
    const glm::vec3 c = rest[0];
    AppendBox(builder,
              {c + glm::vec3(-h, -h, -h), c + glm::vec3(h, -h, -h), c + glm::vec3(h, -h, h),
               c + glm::vec3(-h, -h, h), c + glm::vec3(-h, h, -h), c + glm::vec3(h, h, -h),
               c + glm::vec3(h, h, h), c + glm::vec3(-h, h, h)},
              0, BodySurface::kJersey);
  }
}

// Two hands on two arms: neither on the other's chain nor on the spine (a skeleton without arms
// gets its "hands" from the rest pose's extremes, which may be its chest or head).
bool HasArms(const Skeleton& skeleton, const BodyJoints& body) {
  const int32_t l = body.key.left_hand, r = body.key.right_hand, head = body.key.head;
  if (l < 0 || r < 0 || head < 0 || l == r) return false;
  for (const int32_t hand : {l, r}) {
    if (hand == head || IsInSubtree(skeleton, head, hand)) return false;
    if (IsInSubtree(skeleton, hand, body.feet.left.hip) ||
        IsInSubtree(skeleton, hand, body.feet.right.hip)) {
      return false;
    }
  }
  return !IsInSubtree(skeleton, l, r) && !IsInSubtree(skeleton, r, l);
}

}  // namespace

std::string_view BodySurfaceName(BodySurface surface) {
  switch (surface) {
    case BodySurface::kSkin: return "skin";
    case BodySurface::kJersey: return "jersey";
    case BodySurface::kShorts: return "shorts";
    case BodySurface::kShoes: return "shoes";
  }
  return "skin";
}

BodyMesh BuildBodyMesh(const Skeleton& skeleton, const Motion& motion, const JointNaming& naming) {
  BodyMesh mesh;
  MeshBuilder builder(mesh);
  Result<BodyJoints> body = FindBodyJoints(skeleton, naming);
  const bool frames_match = motion.channel_count() == skeleton.channel_count();
  std::optional<Pose> bind;
  float leg_length = 0.0f;
  if (body.ok() && HasArms(skeleton, *body)) {
    leg_length = 0.5f * (LegLength(skeleton, body->feet.left) + LegLength(skeleton, body->feet.right));
    Pose rest = RestPose(skeleton);
    if (leg_length > 0.05f && Stands(rest, *body, leg_length)) {
      bind = std::move(rest);
    } else if (leg_length > 0.05f && frames_match && motion.frame_count() > 0) {
      const uint32_t frames = motion.frame_count();
      const uint32_t step = std::max(1u, frames / 16);
      for (uint32_t f = 0; f < frames && !bind; f += step) {
        Pose pose = FramePose(skeleton, motion, f);
        if (Stands(pose, *body, leg_length)) {
          bind = std::move(pose);
          mesh.bind_is_rest = false;
          mesh.bind_frame = f;
        }
      }
    }
  }
  if (bind) {
    const std::optional<DialectMatch> match = naming.Identify(skeleton);
    BodyBuilder(skeleton, *bind, *body, match, leg_length, builder).Build();
    mesh.from_body_parts = true;
  } else {
    bind = RestPose(skeleton);
    AppendBoneCapsules(skeleton, bind->positions, builder);
  }
  builder.FinishNormals();
  mesh.bind_positions = std::move(bind->positions);
  mesh.bind_rotations = std::move(bind->rotations);
  return mesh;
}

}  // namespace mogra
