#include "body/body_mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <span>

#include <glm/geometric.hpp>

#include "body/body_joints.h"
#include "body/body_pieces.h"
#include "core/fk.h"
#include "core/skeleton_tree.h"

namespace mogra {
namespace {

constexpr float kReferenceLegLength = 0.86f;  // metres, thigh + shin of an adult: scale 1
constexpr int kLimbSides = 14;
constexpr int kTorsoSides = 20;
constexpr int kHeadSides = 18;
constexpr int kNeckSides = 12;
constexpr int kBoneSides = 10;  // per-bone capsules
constexpr int kCapRings = 3;    // rings of a rounded tube end, pole excluded
using body_pieces::AppendBox;
using body_pieces::AppendTube;
using body_pieces::ChainPath;
using body_pieces::kUp;
using body_pieces::MeshBuilder;
using body_pieces::Orthogonal;
using body_pieces::Perpendicular;
using body_pieces::Ring;
using body_pieces::SafeNormalize;
using body_pieces::SkinPath;

// Radius along a limb: piecewise linear through (t, radius) samples, t in [0, 1].
struct Profile {
  std::vector<std::pair<float, float>> samples;
};

struct LimbSpec {
  glm::vec3 a, b;      // axis ends (joint positions)
  Profile profile;     // radius along a → b
  float cap_a = 1.0f;  // depth of the rounded ends, in radii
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
    rings.push_back({limb.a + t * length * d, u, v, samples[i].second, samples[i].second,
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

struct Frame {                     // the body's axes in the bind pose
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
      shoulders[k] =
          MiddleJoint(skeleton_, p_, branch, elbows[k], Named(BodyPart::kUpperArm, sides[k]),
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
  int32_t Named(BodyPart part, Side side) const { return match_ ? match_->joint(part, side) : -1; }

  void Leg(const LegJoints& leg, Side side) {
    const float min_shin = 0.3f * glm::distance(p_[leg.hip], p_[leg.foot]);
    const int32_t knee =
        MiddleJoint(skeleton_, p_, leg.hip, leg.foot, Named(BodyPart::kShin, side), min_shin);
    const glm::vec3 hip = p_[leg.hip], ankle = p_[leg.foot];
    const glm::vec3 knee_at = knee >= 0 ? p_[knee] : 0.5f * (hip + ankle);
    const std::vector<int32_t> chain = Chain(skeleton_, leg.hip, leg.foot);
    const SkinPath path =
        ChainPath(p_, chain, ParentOrSelf(skeleton_, leg.hip), static_cast<uint16_t>(leg.foot),
                  0.05f * s_, 0.06f * s_, 0.035f * s_);
    const float s = s_;
    AppendLimb(builder_,
               {hip,
                knee_at,
                {{{0.0f, 0.085f * s},
                  {0.15f, 0.088f * s},
                  {0.4f, 0.078f * s},
                  {0.55f, 0.071f * s},
                  {0.8f, 0.06f * s},
                  {1.0f, 0.052f * s}}},
                0.6f,
                1.0f,
                0.55f},
               path);
    AppendLimb(builder_,
               {knee_at,
                ankle,
                {{{0.0f, 0.052f * s},
                  {0.12f, 0.055f * s},
                  {0.3f, 0.058f * s},
                  {0.6f, 0.045f * s},
                  {0.85f, 0.035f * s},
                  {1.0f, 0.032f * s}}},
                1.0f,
                0.8f,
                0.0f},
               path);
    Foot(leg, ankle);
  }

  void Foot(const LegJoints& leg, const glm::vec3& ankle) {
    const float s = s_;
    const bool has_toe = leg.toe >= 0;
    const glm::vec3 toe = has_toe ? p_[leg.toe] : ankle;
    glm::vec3 forward = toe - ankle;
    forward.y = 0.0f;
    forward = SafeNormalize(
        forward, SafeNormalize({frame_.forward.x, 0.0f, frame_.forward.z}, glm::vec3(0, 0, 1)));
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
    const float sole =
        std::min(has_toe ? lowest - 0.012f * s : ankle.y - 0.075f * s, ankle.y - 0.045f * s);
    const glm::vec3 base(ankle.x, sole, ankle.z);
    const auto at = [&](float along, float across, float height) {
      return base + along * forward + across * side + height * kUp;
    };
    const float heel = -0.06f * s, heel_w = 0.04f * s, ball_w = 0.05f * s, tip_w = 0.043f * s;
    const float heel_top = ankle.y - sole + 0.03f * s, ball_top = 0.055f * s, tip_top = 0.035f * s;
    AppendBox(builder_,
              {at(heel, -heel_w, 0), at(heel, heel_w, 0), at(ball, ball_w, 0), at(ball, -ball_w, 0),
               at(heel, -heel_w, heel_top), at(heel, heel_w, heel_top), at(ball, ball_w, ball_top),
               at(ball, -ball_w, ball_top)},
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
                                    static_cast<uint16_t>(hand), 0.045f * s, 0.045f * s, 0.03f * s);
    AppendLimb(builder_,
               {a,
                e,
                {{{0.0f, 0.05f * s}, {0.3f, 0.049f * s}, {0.7f, 0.041f * s}, {1.0f, 0.037f * s}}},
                1.0f,
                1.0f,
                0.0f},
               path);
    AppendLimb(builder_,
               {e,
                w,
                {{{0.0f, 0.037f * s}, {0.25f, 0.04f * s}, {0.7f, 0.031f * s}, {1.0f, 0.026f * s}}},
                1.0f,
                0.7f,
                0.0f},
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
        {0.0f, 0.92f * hw, 0.62f * hw},
        {0.12f, 1.0f * hw, 0.66f * hw},
        {0.3f, 0.97f * hw, 0.63f * hw},
        {0.38f, 0.93f * waist, 0.6f * waist},
        {0.5f, 0.9f * waist, 0.57f * waist},
        {0.72f, 0.97f * sw, 0.62f * sw},
        {0.88f, 1.0f * sw, 0.6f * sw},
        {1.0f, 0.95f * sw, 0.52f * sw},
        {1.0f + 0.04f * s / std::max(height, 0.1f), 0.75f * sw, 0.42f * sw},
    };
    std::vector<Ring> rings;
    for (const Section& section : sections) {
      const float tau = section.tau;
      const glm::vec3 lateral =
          Orthogonal(glm::mix(frame_.lateral, lat_top, std::clamp(tau, 0.0f, 1.0f)), frame_.up,
                     frame_.lateral);
      rings.push_back({bottom + tau * height * frame_.up, lateral, glm::cross(frame_.up, lateral),
                       section.width, section.depth,
                       tau < 0.38f ? BodySurface::kShorts : BodySurface::kJersey});
    }
    const std::vector<int32_t> chain = Chain(skeleton_, body_.feet.pelvis, chest);
    const SkinPath path = ChainPath(p_, chain, static_cast<uint16_t>(body_.feet.pelvis),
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
    rings.reserve(5);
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
    case BodySurface::kSkin:
      return "skin";
    case BodySurface::kJersey:
      return "jersey";
    case BodySurface::kShorts:
      return "shorts";
    case BodySurface::kShoes:
      return "shoes";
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
    leg_length = MeanLegLength(skeleton, body->feet);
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
