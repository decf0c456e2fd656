#include "body/body_joints.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/geometric.hpp>

#include "body/joint_names.h"
#include "core/skeleton_tree.h"

namespace mogra {
namespace {

// ---------------------------------------------------------------------------------------------
// Legs

// kAnkle and kFootName are told apart because Kinect names both: its "AnkleLeft" is the ankle
// and its "FootLeft" the toe tip.
enum class Part { kNone, kHip, kAnkle, kFootName, kToe };

struct PartCore {
  std::string_view core;
  Part part;
};
constexpr PartCore kLegParts[] = {
    {"upleg", Part::kHip},     {"upperleg", Part::kHip}, {"hip", Part::kHip},
    {"femur", Part::kHip},     {"thigh", Part::kHip},    {"ankle", Part::kAnkle},
    {"foot", Part::kFootName}, {"toebase", Part::kToe},  {"toe", Part::kToe},
    {"toes", Part::kToe},      {"ball", Part::kToe}};

struct NamedPart {
  Side side = Side::kNone;
  Part part = Part::kNone;
};

NamedPart ParseLegName(std::string_view name) {
  const std::string core = JointNameCore(name);
  for (const PartCore& candidate : kLegParts) {
    const Side side = SideOfPart(core, candidate.core);
    if (side != Side::kNone) return {side, candidate.part};
  }
  return {};
}

struct NamedLeg {
  int32_t hip = -1, ankle = -1, foot_name = -1, toe = -1;
};

// Resolves one side's named joints into a leg, checking that they form one chain.
LegJoints ResolveLeg(const Skeleton& skeleton, const NamedLeg& named) {
  LegJoints leg;
  leg.hip = named.hip;
  leg.foot = named.ankle >= 0 ? named.ankle : named.foot_name;
  if (leg.hip < 0 || leg.foot < 0 || !IsInSubtree(skeleton, leg.foot, leg.hip)) return {};
  int32_t toe = named.toe;
  if (toe < 0 && named.ankle >= 0) toe = named.foot_name;  // Kinect: FootLeft below AnkleLeft
  if (toe >= 0 && toe != leg.foot && IsInSubtree(skeleton, toe, leg.foot)) leg.toe = toe;
  return leg;
}

std::string JointOrNone(const Skeleton& skeleton, int32_t joint) {
  return joint >= 0 ? skeleton.name(static_cast<uint32_t>(joint)) : std::string("(none)");
}

struct NameSearch {
  NamedLeg left, right;
  FootJoints feet;
  bool ok = false;
};

// Both legs from named joints; the pelvis is `pelvis` when it is above both hips, else their
// lowest common ancestor.
void ResolveLegs(const Skeleton& skeleton, int32_t pelvis, NameSearch& search) {
  search.feet.left = ResolveLeg(skeleton, search.left);
  search.feet.right = ResolveLeg(skeleton, search.right);
  const int32_t lh = search.feet.left.hip, rh = search.feet.right.hip;
  if (lh < 0 || rh < 0 || lh == rh) return;
  const bool above = IsInSubtree(skeleton, lh, pelvis) && IsInSubtree(skeleton, rh, pelvis);
  search.feet.pelvis = above ? pelvis : CommonAncestor(skeleton, lh, rh);
  search.ok = search.feet.pelvis >= 0;
}

NameSearch FindByDialect(const Skeleton& skeleton, const DialectMatch& match) {
  NameSearch search;
  for (const Side side : {Side::kLeft, Side::kRight}) {
    NamedLeg& leg = side == Side::kLeft ? search.left : search.right;
    leg.hip = match.joint(BodyPart::kThigh, side);
    leg.ankle = match.joint(BodyPart::kFoot, side);
    leg.toe = match.joint(BodyPart::kToe, side);
  }
  ResolveLegs(skeleton, match.joint(BodyPart::kPelvis), search);
  return search;
}

NameSearch FindByNames(const Skeleton& skeleton) {
  NameSearch search;
  for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
    const NamedPart parsed = ParseLegName(skeleton.name(j));
    if (parsed.side == Side::kNone) continue;
    NamedLeg& leg = parsed.side == Side::kLeft ? search.left : search.right;
    int32_t* slot = parsed.part == Part::kHip        ? &leg.hip
                    : parsed.part == Part::kAnkle    ? &leg.ankle
                    : parsed.part == Part::kFootName ? &leg.foot_name
                                                     : &leg.toe;
    if (*slot < 0) *slot = static_cast<int32_t>(j);  // the first (highest) match wins
  }
  ResolveLegs(skeleton, -1, search);
  return search;
}

// A chain of joints below a branch: each has exactly one child joint, except the last.
struct Chain {
  std::vector<int32_t> joints;
  float lowest = 0.0f;  // rest-pose height of its lowest joint or end site
  float length = 0.0f;  // sum of its bone lengths
};

Chain FollowChain(const Skeleton& skeleton, const JointChildren& children,
                  const std::vector<glm::vec3>& rest, int32_t first) {
  Chain chain;
  for (uint32_t j = static_cast<uint32_t>(first);;) {
    chain.joints.push_back(static_cast<int32_t>(j));
    chain.length += glm::length(skeleton.offset(j));
    if (children.of(j).size() != 1) break;
    j = children.of(j).front();
  }
  chain.lowest = INFINITY;
  for (int32_t j : chain.joints)
    chain.lowest = std::min(chain.lowest, rest[static_cast<size_t>(j)].y);
  for (const EndSite& site : skeleton.end_sites()) {
    if (static_cast<int32_t>(site.parent) == chain.joints.back()) {
      chain.lowest = std::min(chain.lowest, rest[site.parent].y + site.offset.y);
    }
  }
  return chain;
}

// Hip, foot and toe of a leg chain: the thigh and the shin are the two longest consecutive
// bones, so the hip is the joint where the longest pair of consecutive bones starts.
LegJoints LegOfChain(const Skeleton& skeleton, const Chain& chain) {
  size_t best = 0;
  float best_length = -1.0f;
  for (size_t k = 0; k + 2 < chain.joints.size(); ++k) {
    const float length = glm::length(skeleton.offset(static_cast<uint32_t>(chain.joints[k + 1]))) +
                         glm::length(skeleton.offset(static_cast<uint32_t>(chain.joints[k + 2])));
    if (length > best_length) best_length = length, best = k;
  }
  LegJoints leg;
  leg.hip = chain.joints[best];
  leg.foot = chain.joints[best + 2];
  if (best + 3 < chain.joints.size()) leg.toe = chain.joints[best + 3];
  return leg;
}

// The hierarchy fallback: among all branches, the pair of chains of equal joint count and
// similar length (within 10%) whose lowest points are lowest in the rest pose; legs hang below
// the body in any T- or A-pose, arms do not. Left is the chain whose hip has the larger X: BVH
// rest poses are Y up and face +Z (CMU, Mixamo, MotionBuilder), so the character's left is +X
// in a right-handed frame. This is the same convention FacingDirection (body/facing.h) relies on.
bool FindByHierarchy(const Skeleton& skeleton, FootJoints* feet) {
  const uint32_t n = skeleton.joint_count();
  const JointChildren children(skeleton);
  const std::vector<glm::vec3> rest = RestPositions<float>(skeleton);
  float best_lowest = INFINITY;
  bool found = false;
  for (uint32_t b = 0; b < n; ++b) {
    if (children.of(b).size() < 2) continue;
    std::vector<Chain> chains;
    for (uint32_t c : children.of(b)) {
      Chain chain = FollowChain(skeleton, children, rest, static_cast<int32_t>(c));
      if (chain.joints.size() >= 3 && chain.lowest < rest[b].y) chains.push_back(std::move(chain));
    }
    for (size_t i = 0; i < chains.size(); ++i) {
      for (size_t k = i + 1; k < chains.size(); ++k) {
        const Chain& a = chains[i];
        const Chain& c = chains[k];
        if (a.joints.size() != c.joints.size()) continue;
        if (std::abs(a.length - c.length) > 0.1f * std::max(a.length, c.length)) continue;
        const float lowest = 0.5f * (a.lowest + c.lowest);
        if (lowest >= best_lowest) continue;
        LegJoints la = LegOfChain(skeleton, a), lc = LegOfChain(skeleton, c);
        const float dx = rest[static_cast<size_t>(la.hip)].x - rest[static_cast<size_t>(lc.hip)].x;
        if (std::abs(dx) < 1e-6f) continue;  // no side to tell them apart
        if (dx < 0) std::swap(la, lc);
        best_lowest = lowest;
        feet->pelvis = static_cast<int32_t>(b);
        feet->left = la;
        feet->right = lc;
        feet->from_names = false;
        found = true;
      }
    }
  }
  return found;
}

Result<FootJoints> FindFootJoints(const Skeleton& skeleton,
                                  const std::optional<DialectMatch>& dialect) {
  if (dialect) {
    const NameSearch search = FindByDialect(skeleton, *dialect);
    if (search.ok) return search.feet;
  }
  const NameSearch search = FindByNames(skeleton);
  if (search.ok) return search.feet;
  FootJoints feet;
  if (FindByHierarchy(skeleton, &feet)) return feet;
  const auto describe = [&](const char* side, const NamedLeg& leg) {
    return std::string(side) + " hip " + JointOrNone(skeleton, leg.hip) + ", " + side + " foot " +
           JointOrNone(skeleton, leg.ankle >= 0 ? leg.ankle : leg.foot_name);
  };
  return MakeError(ErrorCode::kUnsupported,
                   "no legs found: by name, " + describe("left", search.left) + ", " +
                       describe("right", search.right) +
                       "; by hierarchy, no branch has two symmetric chains of 3 or more joints "
                       "hanging below it");
}

// ---------------------------------------------------------------------------------------------
// Hands and head

// Joints of the upper body: neither a leg joint (below a hip) nor the pelvis or its ancestors.
std::vector<int32_t> UpperBody(const Skeleton& skeleton, const FootJoints& feet) {
  std::vector<int32_t> upper;
  for (uint32_t u = 0; u < skeleton.joint_count(); ++u) {
    const auto j = static_cast<int32_t>(u);
    if (IsInSubtree(skeleton, feet.pelvis, j)) continue;  // the pelvis or above it
    if (IsInSubtree(skeleton, j, feet.left.hip) || IsInSubtree(skeleton, j, feet.right.hip)) {
      continue;
    }
    upper.push_back(j);
  }
  return upper;
}

void KeysFromDialect(const DialectMatch& match, KeyJoints& key) {
  key.left_hand = match.joint(BodyPart::kHand, Side::kLeft);
  key.right_hand = match.joint(BodyPart::kHand, Side::kRight);
  key.head = match.joint(BodyPart::kHead);
}

void KeysFromNames(const Skeleton& skeleton, const std::vector<int32_t>& upper, KeyJoints& key) {
  for (int32_t j : upper) {
    const std::string core = JointNameCore(skeleton.name(static_cast<uint32_t>(j)));
    if (key.head < 0 && core == "head") key.head = j;
    for (std::string_view part : {"hand", "wrist"}) {
      const Side side = SideOfPart(core, part);
      // The first match in index order is the one nearest the body ("LeftHand" before a Vicon
      // "LWrist" child, parents first).
      if (side == Side::kLeft && key.left_hand < 0) key.left_hand = j;
      if (side == Side::kRight && key.right_hand < 0) key.right_hand = j;
    }
  }
}

// The fallbacks: lateral extremes (+X is the rest pose's left) and the highest joint.
void KeysFromRestPose(const Skeleton& skeleton, const std::vector<int32_t>& upper,
                      const FootJoints& feet, KeyJoints& key) {
  const std::vector<glm::vec3> rest = RestPositions<float>(skeleton);
  const glm::vec3 pelvis = rest[static_cast<size_t>(feet.pelvis)];
  const auto at = [&](int32_t j) { return rest[static_cast<size_t>(j)] - pelvis; };
  if (key.left_hand < 0 || key.right_hand < 0) {
    key.hands_from_names = false;
    key.left_hand = key.right_hand = upper.front();
    for (int32_t j : upper) {
      if (at(j).x > at(key.left_hand).x) key.left_hand = j;
      if (at(j).x < at(key.right_hand).x) key.right_hand = j;
    }
  }
  if (key.head < 0) {
    key.head_from_name = false;
    key.head = upper.front();
    for (int32_t j : upper) {
      if (at(j).y > at(key.head).y) key.head = j;
    }
  }
}

Result<KeyJoints> FindKeyJoints(const Skeleton& skeleton, const FootJoints& feet,
                                const std::optional<DialectMatch>& dialect) {
  const auto valid = [&](int32_t j) { return j >= 0 && uint32_t(j) < skeleton.joint_count(); };
  if (!valid(feet.pelvis) || !valid(feet.left.hip) || !valid(feet.right.hip) ||
      !valid(feet.left.foot) || !valid(feet.right.foot)) {
    return MakeError(ErrorCode::kInvalidInput,
                     "pelvis, hip and foot joints do not belong to the skeleton");
  }
  const std::vector<int32_t> upper = UpperBody(skeleton, feet);
  if (upper.empty()) {
    return MakeError(ErrorCode::kUnsupported,
                     "the skeleton has no joints above the pelvis (no hands or head to track)");
  }
  KeyJoints key;
  key.pelvis = feet.pelvis;
  key.left_foot = feet.left.foot;
  key.right_foot = feet.right.foot;
  if (dialect) KeysFromDialect(*dialect, key);
  KeysFromNames(skeleton, upper, key);
  KeysFromRestPose(skeleton, upper, feet, key);
  return key;
}

}  // namespace

Result<FootJoints> FindFootJoints(const Skeleton& skeleton, const JointNaming& naming) {
  return FindFootJoints(skeleton, naming.Identify(skeleton));
}

Result<KeyJoints> FindKeyJoints(const Skeleton& skeleton, const FootJoints& feet,
                                const JointNaming& naming) {
  return FindKeyJoints(skeleton, feet, naming.Identify(skeleton));
}

Result<BodyJoints> FindBodyJoints(const Skeleton& skeleton, const JointNaming& naming) {
  const std::optional<DialectMatch> dialect = naming.Identify(skeleton);
  auto feet = FindFootJoints(skeleton, dialect);
  if (!feet) return feet.error();
  auto key = FindKeyJoints(skeleton, *feet, dialect);
  if (!key) return key.error();
  return BodyJoints{*feet, *key};
}

float LegLength(const Skeleton& skeleton, const LegJoints& leg) {
  const auto n = static_cast<int32_t>(skeleton.joint_count());
  if (leg.hip < 0 || leg.foot < 0 || leg.hip >= n || leg.foot >= n) return 0.0f;
  float length = 0.0f;
  int32_t j = leg.foot;
  for (; j >= 0 && j != leg.hip; j = skeleton.parent(static_cast<uint32_t>(j))) {
    length += glm::length(skeleton.offset(static_cast<uint32_t>(j)));
  }
  return j == leg.hip ? length : 0.0f;
}

float MeanLegLength(const Skeleton& skeleton, const FootJoints& feet) {
  return 0.5f * (LegLength(skeleton, feet.left) + LegLength(skeleton, feet.right));
}

}  // namespace mogra
