#include "synth/body_capsules.h"

#include <algorithm>
#include <cmath>

#include "body/body_joints.h"

namespace mogra {
namespace {

// Radii, metres: adult averages (a thigh 16 cm across, a forearm 8 cm, the chest 26 cm deep
// and wider, the head 20 cm), rounded.
constexpr float kPelvisRadius = 0.11f;
constexpr float kTorsoRadius = 0.13f;
constexpr float kUpperChestRadius = 0.11f;
constexpr float kNeckRadius = 0.05f;
constexpr float kHeadRadius = 0.10f;
constexpr float kClavicleRadius = 0.06f;
constexpr float kUpperArmRadius = 0.05f;
constexpr float kForearmRadius = 0.04f;
constexpr float kHandRadius = 0.045f;
constexpr float kThighRadius = 0.08f;
constexpr float kShinRadius = 0.055f;
constexpr float kFootRadius = 0.045f;
constexpr float kMinBone = 0.02f;        // shorter bones merge into their neighbours
constexpr float kMinHandLength = 0.10f;  // wrist to fingertip (CMU's hand bones are 7 cm)
// The head capsule's axis from the head joint (skull base) towards the crown.
constexpr float kHeadAxisFrom = 0.06f, kHeadAxisTo = 0.12f;

struct Builder {
  const Skeleton& skeleton;
  std::vector<glm::vec3> rest;  // global rest positions (BVH rest: every rotation zero)
  BodyModel model;

  explicit Builder(const Skeleton& s) : skeleton(s) {
    rest.resize(s.joint_count());
    for (uint32_t j = 0; j < s.joint_count(); ++j) {
      const int32_t p = s.parent(j);
      rest[j] = (p >= 0 ? rest[static_cast<uint32_t>(p)] : glm::vec3(0.0f)) + s.offset(j);
    }
  }

  uint16_t Point(uint32_t joint, glm::vec3 offset = glm::vec3(0.0f)) {
    for (size_t i = 0; i < model.points.size(); ++i) {
      if (model.points[i].joint == joint && model.points[i].offset == offset)
        return static_cast<uint16_t>(i);
    }
    model.points.push_back({joint, offset});
    return static_cast<uint16_t>(model.points.size() - 1);
  }

  void Capsule(uint16_t a, uint16_t b, float radius, CapsulePart part, int8_t side) {
    uint8_t group = kTrunk;
    switch (part) {
      case CapsulePart::kClavicle:
      case CapsulePart::kUpperArm:
      case CapsulePart::kForearm:
      case CapsulePart::kHand:
        group = side < 0 ? kLeftArm : kRightArm;
        break;
      case CapsulePart::kThigh:
      case CapsulePart::kShin:
      case CapsulePart::kFoot:
        group = side < 0 ? kLeftLeg : kRightLeg;
        break;
      default:
        break;
    }
    model.capsules.push_back({a, b, radius, part, side, group});
  }

  bool IsAncestor(int32_t ancestor, int32_t joint) const {
    for (int32_t j = joint; j >= 0; j = skeleton.parent(static_cast<uint32_t>(j))) {
      if (j == ancestor) return true;
    }
    return false;
  }

  // Joints from `ancestor` down to `joint`, both included, keeping only those at least kMinBone
  // from the previous kept one (the last joint is always kept, replacing a too-close neighbour).
  std::vector<uint32_t> Chain(int32_t ancestor, int32_t joint) const {
    std::vector<uint32_t> path;
    for (int32_t j = joint; j >= 0; j = skeleton.parent(static_cast<uint32_t>(j))) {
      path.push_back(static_cast<uint32_t>(j));
      if (j == ancestor) break;
    }
    std::reverse(path.begin(), path.end());
    std::vector<uint32_t> kept;
    for (uint32_t j : path) {
      if (!kept.empty() && glm::length(rest[j] - rest[kept.back()]) < kMinBone) {
        if (j == path.back() && kept.size() > 1) kept.back() = j;
        continue;
      }
      kept.push_back(j);
    }
    return kept;
  }

  // The farthest point below `joint` in the rest pose (a descendant joint or end site), as an
  // offset from it; `fallback` when it has nothing below.
  glm::vec3 TipOffset(uint32_t joint, glm::vec3 fallback) const {
    glm::vec3 best(0.0f);
    for (uint32_t j = joint + 1; j < skeleton.joint_count(); ++j) {
      if (!IsAncestor(static_cast<int32_t>(joint), static_cast<int32_t>(j))) continue;
      const glm::vec3 d = rest[j] - rest[joint];
      if (glm::length(d) > glm::length(best)) best = d;
    }
    for (const EndSite& site : skeleton.end_sites()) {
      if (!IsAncestor(static_cast<int32_t>(joint), site.parent)) continue;
      const glm::vec3 d = rest[static_cast<uint32_t>(site.parent)] + site.offset - rest[joint];
      if (glm::length(d) > glm::length(best)) best = d;
    }
    return glm::length(best) > 1e-4f ? best : fallback;
  }

  int32_t CommonAncestor(int32_t a, int32_t b) const {
    for (int32_t j = a; j >= 0; j = skeleton.parent(static_cast<uint32_t>(j))) {
      if (IsAncestor(j, b)) return j;
    }
    return -1;
  }
};

}  // namespace

const char* CapsulePartName(CapsulePart part) {
  switch (part) {
    case CapsulePart::kPelvis:
      return "pelvis";
    case CapsulePart::kTorso:
      return "torso";
    case CapsulePart::kNeck:
      return "neck";
    case CapsulePart::kHead:
      return "head";
    case CapsulePart::kClavicle:
      return "shoulder";
    case CapsulePart::kUpperArm:
      return "upper arm";
    case CapsulePart::kForearm:
      return "forearm";
    case CapsulePart::kHand:
      return "hand";
    case CapsulePart::kThigh:
      return "thigh";
    case CapsulePart::kShin:
      return "shin";
    case CapsulePart::kFoot:
      return "foot";
  }
  return "?";
}

std::string BodyModel::CapsuleName(uint32_t capsule) const {
  const BodyCapsule& c = capsules[capsule];
  const std::string side = c.side < 0 ? "left " : c.side > 0 ? "right " : "";
  return side + CapsulePartName(c.part);
}

Result<BodyModel> BuildBodyModel(const Skeleton& skeleton) {
  auto feet = FindFootJoints(skeleton);
  if (!feet.ok()) return feet.error();
  auto keys = FindKeyJoints(skeleton, feet.value());
  if (!keys.ok()) return keys.error();
  Builder b(skeleton);
  const int32_t pelvis = feet->pelvis;
  b.model.pelvis = b.Point(static_cast<uint32_t>(pelvis));
  // Pelvis: across the hips.
  b.Capsule(b.Point(static_cast<uint32_t>(feet->left.hip)),
            b.Point(static_cast<uint32_t>(feet->right.hip)), kPelvisRadius, CapsulePart::kPelvis,
            0);
  // Spine: pelvis → arm branch (torso), branch → head (upper chest, neck).
  const int32_t head = keys->head;
  const int32_t branch = b.CommonAncestor(keys->left_hand, keys->right_hand);
  const bool branch_on_spine =
      branch >= 0 && b.IsAncestor(pelvis, branch) && b.IsAncestor(branch, head);
  const std::vector<uint32_t> spine = b.Chain(pelvis, head);
  size_t branch_index = 0;
  for (size_t i = 0; i < spine.size(); ++i) {
    if (branch_on_spine && b.IsAncestor(static_cast<int32_t>(spine[i]), branch)) branch_index = i;
  }
  for (size_t i = 0; i + 1 < spine.size(); ++i) {
    const uint16_t p = b.Point(spine[i]), q = b.Point(spine[i + 1]);
    if (i < branch_index) {
      b.Capsule(p, q, kTorsoRadius, CapsulePart::kTorso, 0);
    } else if (i + 2 < spine.size()) {
      b.Capsule(p, q, kUpperChestRadius, CapsulePart::kTorso, 0);
    } else {
      b.Capsule(p, q, kNeckRadius, CapsulePart::kNeck, 0);
    }
  }
  b.model.head = b.Point(static_cast<uint32_t>(head));
  const glm::vec3 crown = b.TipOffset(static_cast<uint32_t>(head), glm::vec3(0.0f, 0.2f, 0.0f));
  const glm::vec3 up = glm::normalize(crown);
  b.Capsule(b.Point(static_cast<uint32_t>(head), up * kHeadAxisFrom),
            b.Point(static_cast<uint32_t>(head), up * kHeadAxisTo), kHeadRadius, CapsulePart::kHead,
            0);
  // Arms: branch → shoulder → elbow → wrist → fingertips.
  const int32_t arm_root = branch_on_spine ? branch : static_cast<int32_t>(spine.back());
  for (int side : {-1, 1}) {
    const int32_t hand = side < 0 ? keys->left_hand : keys->right_hand;
    const std::vector<uint32_t> arm = b.Chain(arm_root, hand);
    for (size_t i = 0; i + 1 < arm.size(); ++i) {
      const size_t from_end = arm.size() - 2 - i;  // 0: the bone ending at the wrist
      const CapsulePart part = from_end == 0   ? CapsulePart::kForearm
                               : from_end == 1 ? CapsulePart::kUpperArm
                                               : CapsulePart::kClavicle;
      const float radius = from_end == 0   ? kForearmRadius
                           : from_end == 1 ? kUpperArmRadius
                                           : kClavicleRadius;
      b.Capsule(b.Point(arm[i]), b.Point(arm[i + 1]), radius, part, static_cast<int8_t>(side));
    }
    const uint32_t wrist = static_cast<uint32_t>(hand);
    glm::vec3 tip = b.TipOffset(wrist, glm::vec3(side * kMinHandLength, 0.0f, 0.0f));
    if (glm::length(tip) < kMinHandLength) tip *= kMinHandLength / glm::length(tip);
    const uint16_t w = b.Point(wrist), f = b.Point(wrist, tip);
    b.Capsule(w, f, kHandRadius, CapsulePart::kHand, static_cast<int8_t>(side));
    (side < 0 ? b.model.left_hand : b.model.right_hand) = w;
    (side < 0 ? b.model.left_fingers : b.model.right_fingers) = f;
  }
  // Legs: hip → knee → ankle → toe → toe tip.
  for (int side : {-1, 1}) {
    const LegJoints& leg = side < 0 ? feet->left : feet->right;
    const std::vector<uint32_t> chain = b.Chain(leg.hip, leg.foot);
    for (size_t i = 0; i + 1 < chain.size(); ++i) {
      const bool shin = i + 2 == chain.size();
      b.Capsule(b.Point(chain[i]), b.Point(chain[i + 1]), shin ? kShinRadius : kThighRadius,
                shin ? CapsulePart::kShin : CapsulePart::kThigh, static_cast<int8_t>(side));
    }
    const uint32_t ankle = static_cast<uint32_t>(leg.foot);
    uint16_t from = b.Point(ankle);
    if (leg.toe >= 0) {
      const uint16_t toe = b.Point(static_cast<uint32_t>(leg.toe));
      b.Capsule(from, toe, kFootRadius, CapsulePart::kFoot, static_cast<int8_t>(side));
      from = toe;
      const glm::vec3 tip = b.TipOffset(static_cast<uint32_t>(leg.toe), glm::vec3(0.0f));
      if (glm::length(tip) > kMinBone) {
        b.Capsule(from, b.Point(static_cast<uint32_t>(leg.toe), tip), kFootRadius,
                  CapsulePart::kFoot, static_cast<int8_t>(side));
      }
    } else {
      const glm::vec3 tip = b.TipOffset(ankle, glm::vec3(0.0f, 0.0f, 0.15f));
      b.Capsule(from, b.Point(ankle, tip), kFootRadius, CapsulePart::kFoot,
                static_cast<int8_t>(side));
    }
  }
  if (b.model.capsules.size() > 64) {
    return MakeError(ErrorCode::kUnsupported, "body model: more than 64 capsules (" +
                                                  std::to_string(b.model.capsules.size()) + ")");
  }
  return std::move(b.model);
}

BodyModel CoarseBodyModel(const BodyModel& fine) {
  BodyModel coarse = fine;
  coarse.capsules.clear();
  const std::vector<BodyCapsule>& in = fine.capsules;
  auto merged = [&](CapsulePart first, CapsulePart last, int side, CapsulePart as, float radius) {
    int32_t a = -1, b = -1;
    uint8_t group = 0;
    for (const BodyCapsule& c : in) {
      if (c.side != side) continue;
      if (c.part == first && a < 0) a = c.a, group = c.group;
      if (c.part == last) b = c.b;
    }
    if (a >= 0 && b >= 0) {
      coarse.capsules.push_back({static_cast<uint16_t>(a), static_cast<uint16_t>(b), radius, as,
                                 static_cast<int8_t>(side), group});
    }
  };
  for (const BodyCapsule& c : in) {
    if (c.part == CapsulePart::kPelvis || c.part == CapsulePart::kHead)
      coarse.capsules.push_back(c);
  }
  merged(CapsulePart::kTorso, CapsulePart::kTorso, 0, CapsulePart::kTorso, kTorsoRadius);
  for (int side : {-1, 1}) {
    for (const BodyCapsule& c : in) {
      if (c.side == side && (c.part == CapsulePart::kUpperArm || c.part == CapsulePart::kThigh ||
                             c.part == CapsulePart::kShin))
        coarse.capsules.push_back(c);
    }
    merged(CapsulePart::kForearm, CapsulePart::kHand, side, CapsulePart::kForearm, kHandRadius);
    merged(CapsulePart::kFoot, CapsulePart::kFoot, side, CapsulePart::kFoot, kFootRadius);
  }
  return coarse;
}

void ComputeBodyPoints(const BodyModel& model, std::span<const glm::vec3> positions,
                       std::span<const glm::quat> rotations, std::span<glm::vec3> out) {
  for (size_t i = 0; i < model.points.size(); ++i) {
    const BodyPoint& p = model.points[i];
    out[i] = positions[p.joint];
    if (p.offset != glm::vec3(0.0f)) out[i] += rotations[p.joint] * p.offset;
  }
}

// Closest points of two segments (Ericson, Real-Time Collision Detection §5.1.9), clamped
// parameters s, t in [0, 1].
float SegmentDistance(const glm::vec3& p1, const glm::vec3& q1, const glm::vec3& p2,
                      const glm::vec3& q2) {
  constexpr float kEpsilon = 1e-12f;
  const glm::vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const float a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
  float s = 0.0f, t = 0.0f;
  if (a <= kEpsilon && e <= kEpsilon) return glm::length(r);
  if (a <= kEpsilon) {
    t = std::clamp(f / e, 0.0f, 1.0f);
  } else {
    const float c = glm::dot(d1, r);
    if (e <= kEpsilon) {
      s = std::clamp(-c / a, 0.0f, 1.0f);
    } else {
      const float b = glm::dot(d1, d2), denominator = a * e - b * b;
      s = denominator > kEpsilon ? std::clamp((b * f - c * e) / denominator, 0.0f, 1.0f) : 0.0f;
      t = (b * s + f) / e;
      if (t < 0.0f) {
        t = 0.0f;
        s = std::clamp(-c / a, 0.0f, 1.0f);
      } else if (t > 1.0f) {
        t = 1.0f;
        s = std::clamp((b - c) / a, 0.0f, 1.0f);
      }
    }
  }
  return glm::length(p1 + d1 * s - (p2 + d2 * t));
}

float PointSegmentDistance(const glm::vec3& c, const glm::vec3& p, const glm::vec3& q) {
  const glm::vec3 d = q - p;
  const float length2 = glm::dot(d, d);
  const float t = length2 > 0.0f ? std::clamp(glm::dot(c - p, d) / length2, 0.0f, 1.0f) : 0.0f;
  return glm::length(c - (p + t * d));
}

namespace {

struct Box {
  glm::vec3 lo, hi;
};

Box CapsuleBox(const BodyCapsule& c, std::span<const glm::vec3> points) {
  const glm::vec3& a = points[c.a];
  const glm::vec3& b = points[c.b];
  return {glm::min(a, b) - c.radius, glm::max(a, b) + c.radius};
}

bool Overlap(const Box& x, const Box& y) {
  return x.lo.x <= y.hi.x && y.lo.x <= x.hi.x && x.lo.y <= y.hi.y && y.lo.y <= x.hi.y &&
         x.lo.z <= y.hi.z && y.lo.z <= x.hi.z;
}

void Consider(const BodyModel& model, std::span<const glm::vec3> a, std::span<const glm::vec3> b,
              uint16_t i, uint16_t j, Penetration& best) {
  const BodyCapsule& ca = model.capsules[i];
  const BodyCapsule& cb = model.capsules[j];
  const float depth = ca.radius + cb.radius - SegmentDistance(a[ca.a], a[ca.b], b[cb.a], b[cb.b]);
  if (depth > best.depth) best = {depth, i, j};
}

}  // namespace

Penetration BodyPenetration(const BodyModel& model, std::span<const glm::vec3> a,
                            std::span<const glm::vec3> b) {
  // The bodies' boxes first (their points, grown by the largest radius): most near pairs of
  // players end there. Then the capsules of each body that reach into the other's box, and the
  // pairs of those whose own boxes overlap.
  Penetration best;
  float largest = 0.0f;
  for (const BodyCapsule& c : model.capsules) largest = std::max(largest, c.radius);
  Box all_a{a[0], a[0]}, all_b{b[0], b[0]};
  for (size_t i = 1; i < a.size(); ++i) {
    all_a = {glm::min(all_a.lo, a[i]), glm::max(all_a.hi, a[i])};
    all_b = {glm::min(all_b.lo, b[i]), glm::max(all_b.hi, b[i])};
  }
  all_a = {all_a.lo - largest, all_a.hi + largest};
  all_b = {all_b.lo - largest, all_b.hi + largest};
  if (!Overlap(all_a, all_b)) return best;
  constexpr size_t kMaxCapsules = 64;
  uint16_t near_a[kMaxCapsules], near_b[kMaxCapsules];
  Box boxes_a[kMaxCapsules], boxes_b[kMaxCapsules];
  size_t na = 0, nb = 0;
  for (size_t i = 0; i < model.capsules.size(); ++i) {
    const Box x = CapsuleBox(model.capsules[i], a);
    if (Overlap(x, all_b)) boxes_a[na] = x, near_a[na++] = static_cast<uint16_t>(i);
    const Box y = CapsuleBox(model.capsules[i], b);
    if (Overlap(y, all_a)) boxes_b[nb] = y, near_b[nb++] = static_cast<uint16_t>(i);
  }
  for (size_t i = 0; i < na; ++i) {
    for (size_t j = 0; j < nb; ++j) {
      if (Overlap(boxes_a[i], boxes_b[j])) Consider(model, a, b, near_a[i], near_b[j], best);
    }
  }
  return best;
}

Penetration BodyPenetrationAllPairs(const BodyModel& model, std::span<const glm::vec3> a,
                                    std::span<const glm::vec3> b) {
  Penetration best;
  for (size_t i = 0; i < model.capsules.size(); ++i) {
    for (size_t j = 0; j < model.capsules.size(); ++j)
      Consider(model, a, b, static_cast<uint16_t>(i), static_cast<uint16_t>(j), best);
  }
  return best;
}

void GroupBounds(const BodyModel& model, std::span<const glm::vec3> body,
                 std::span<GroupBound> out) {
  for (int g = 0; g < kBodyGroups; ++g) {
    GroupBound& bound = out[g];
    bound = GroupBound{};
    // The axis: the two farthest capsule ends of the group.
    float farthest = -1.0f;
    for (const BodyCapsule& x : model.capsules) {
      if (x.group != g) continue;
      for (const BodyCapsule& y : model.capsules) {
        if (y.group != g) continue;
        for (uint16_t p : {x.a, x.b}) {
          for (uint16_t q : {y.a, y.b}) {
            const float d = glm::length(body[p] - body[q]);
            if (d > farthest) farthest = d, bound.a = body[p], bound.b = body[q];
          }
        }
      }
    }
    if (farthest < 0.0f) continue;
    bound.radius = 0.0f;
    for (const BodyCapsule& c : model.capsules) {
      if (c.group != g) continue;
      bound.radius =
          std::max({bound.radius, PointSegmentDistance(body[c.a], bound.a, bound.b) + c.radius,
                    PointSegmentDistance(body[c.b], bound.a, bound.b) + c.radius});
    }
  }
}

void MeetingGroups(std::span<const GroupBound> a, std::span<const GroupBound> b,
                   uint8_t (&meets)[kBodyGroups]) {
  for (int i = 0; i < kBodyGroups; ++i) {
    meets[i] = 0;
    if (a[i].radius < 0.0f) continue;
    const Box box_a{glm::min(a[i].a, a[i].b) - a[i].radius, glm::max(a[i].a, a[i].b) + a[i].radius};
    for (int j = 0; j < kBodyGroups; ++j) {
      if (b[j].radius < 0.0f) continue;
      const Box box_b{glm::min(b[j].a, b[j].b) - b[j].radius,
                      glm::max(b[j].a, b[j].b) + b[j].radius};
      if (!Overlap(box_a, box_b)) continue;
      if (SegmentDistance(a[i].a, a[i].b, b[j].a, b[j].b) < a[i].radius + b[j].radius)
        meets[i] |= static_cast<uint8_t>(1u << j);
    }
  }
}

Penetration GroupedPenetration(const BodyModel& model, std::span<const glm::vec3> a,
                               std::span<const glm::vec3> b, const uint8_t (&meets)[kBodyGroups]) {
  // Capsules of the meeting groups, each with its box (a cheaper test than the segments'
  // distance, which only the pairs whose boxes overlap need).
  constexpr size_t kMaxCapsules = 64;
  uint16_t near_a[kMaxCapsules], near_b[kMaxCapsules];
  Box boxes_a[kMaxCapsules], boxes_b[kMaxCapsules];
  size_t na = 0, nb = 0;
  uint8_t b_groups = 0;
  for (int g = 0; g < kBodyGroups; ++g) b_groups |= meets[g];
  const size_t n = model.capsules.size();
  for (size_t i = 0; i < n; ++i) {
    const BodyCapsule& c = model.capsules[i];
    if (meets[c.group]) boxes_a[na] = CapsuleBox(c, a), near_a[na++] = static_cast<uint16_t>(i);
    if (b_groups >> c.group & 1u)
      boxes_b[nb] = CapsuleBox(c, b), near_b[nb++] = static_cast<uint16_t>(i);
  }
  Penetration best;
  for (size_t i = 0; i < na; ++i) {
    const uint8_t groups = meets[model.capsules[near_a[i]].group];
    for (size_t j = 0; j < nb; ++j) {
      if ((groups >> model.capsules[near_b[j]].group & 1u) && Overlap(boxes_a[i], boxes_b[j]))
        Consider(model, a, b, near_a[i], near_b[j], best);
    }
  }
  return best;
}

float SpherePenetration(const BodyModel& model, std::span<const glm::vec3> body,
                        const glm::vec3& centre, float radius, uint64_t skip, uint16_t* capsule) {
  float best = 0.0f;
  for (size_t i = 0; i < model.capsules.size(); ++i) {
    if (skip >> i & 1u) continue;
    const BodyCapsule& c = model.capsules[i];
    const float depth = c.radius + radius - PointSegmentDistance(centre, body[c.a], body[c.b]);
    if (depth > best) {
      best = depth;
      if (capsule) *capsule = static_cast<uint16_t>(i);
    }
  }
  return best;
}

uint64_t ArmCapsules(const BodyModel& model, int side) {
  uint64_t bits = 0;
  for (size_t i = 0; i < model.capsules.size(); ++i) {
    const BodyCapsule& c = model.capsules[i];
    if (c.side == side && (c.part == CapsulePart::kHand || c.part == CapsulePart::kForearm))
      bits |= uint64_t{1} << i;
  }
  return bits;
}

float HorizontalReach(const BodyModel& model, std::span<const glm::vec3> body) {
  const glm::vec3& pelvis = body[model.pelvis];
  float reach = 0.0f;
  for (const BodyCapsule& c : model.capsules) {
    for (uint16_t p : {c.a, c.b}) {
      const float dx = body[p].x - pelvis.x, dz = body[p].z - pelvis.z;
      reach = std::max(reach, std::sqrt(dx * dx + dz * dz) + c.radius);
    }
  }
  return reach;
}

}  // namespace mogra
