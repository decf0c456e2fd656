#include "annotate/foot_joints.h"

#include "core/text.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include <glm/geometric.hpp>

namespace mogra {
namespace {

enum class Side { kNone, kLeft, kRight };
// kAnkle and kFootName are told apart because Kinect names both: its "AnkleLeft" is the ankle
// and its "FootLeft" the toe tip.
enum class Part { kNone, kHip, kAnkle, kFootName, kToe };

bool IsSeparator(char c) {
  return c == '_' || c == '.' || c == '-' || c == ' ';
}

std::string WithoutSeparators(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (!IsSeparator(c)) out += c;
  }
  return out;
}

Part ClassifyPart(std::string_view core) {
  static constexpr std::array<std::string_view, 5> kHip = {"upleg", "upperleg", "hip", "femur",
                                                           "thigh"};
  static constexpr std::array<std::string_view, 4> kToe = {"toebase", "toe", "toes", "ball"};
  if (std::find(kHip.begin(), kHip.end(), core) != kHip.end()) return Part::kHip;
  if (core == "ankle") return Part::kAnkle;
  if (core == "foot") return Part::kFootName;
  if (std::find(kToe.begin(), kToe.end(), core) != kToe.end()) return Part::kToe;
  return Part::kNone;
}

struct NamedPart {
  Side side = Side::kNone;
  Part part = Part::kNone;
};

// Side and part of a joint name, or kNone. Tries the long affixes ("Left…", "…Right") before the
// one-letter ones so that "LeftHip" is not read as "L" + "eftHip".
NamedPart ParseName(std::string_view raw_name) {
  const size_t colon = raw_name.find_last_of(":|");
  const std::string name =
      AsciiLower(colon == std::string_view::npos ? raw_name : raw_name.substr(colon + 1));
  const std::string_view s = name;
  struct Affix {
    std::string_view text;
    Side side;
    bool prefix;
    bool needs_separator;  // one-letter suffixes only count after a separator ("foot_l")
  };
  static constexpr std::array<Affix, 8> kAffixes = {{
      {"left", Side::kLeft, true, false},
      {"right", Side::kRight, true, false},
      {"left", Side::kLeft, false, false},
      {"right", Side::kRight, false, false},
      {"l", Side::kLeft, true, false},
      {"r", Side::kRight, true, false},
      {"l", Side::kLeft, false, true},
      {"r", Side::kRight, false, true},
  }};
  for (const Affix& affix : kAffixes) {
    if (s.size() <= affix.text.size()) continue;
    std::string_view rest;
    if (affix.prefix) {
      if (!s.starts_with(affix.text)) continue;
      rest = s.substr(affix.text.size());
    } else {
      if (!s.ends_with(affix.text)) continue;
      rest = s.substr(0, s.size() - affix.text.size());
      if (affix.needs_separator && !IsSeparator(rest.back())) continue;
    }
    const Part part = ClassifyPart(WithoutSeparators(rest));
    if (part != Part::kNone) return {affix.side, part};
  }
  return {};
}

bool IsDescendant(const Skeleton& skeleton, int32_t joint, int32_t ancestor) {
  for (int32_t j = joint; j >= 0; j = skeleton.parent(static_cast<uint32_t>(j))) {
    if (j == ancestor) return true;
  }
  return false;
}

int32_t CommonAncestor(const Skeleton& skeleton, int32_t a, int32_t b) {
  // Parents precede children, so stepping the larger index up converges on the ancestor.
  while (a != b && a >= 0 && b >= 0) {
    if (a > b) {
      a = skeleton.parent(static_cast<uint32_t>(a));
    } else {
      b = skeleton.parent(static_cast<uint32_t>(b));
    }
  }
  return a == b ? a : -1;
}

struct NamedLeg {
  int32_t hip = -1, ankle = -1, foot_name = -1, toe = -1;
};

// Resolves one side's named joints into a leg, checking that they form one chain.
LegJoints ResolveLeg(const Skeleton& skeleton, const NamedLeg& named) {
  LegJoints leg;
  leg.hip = named.hip;
  leg.foot = named.ankle >= 0 ? named.ankle : named.foot_name;
  if (leg.hip < 0 || leg.foot < 0 || !IsDescendant(skeleton, leg.foot, leg.hip)) return {};
  int32_t toe = named.toe;
  if (toe < 0 && named.ankle >= 0) toe = named.foot_name;  // Kinect: FootLeft below AnkleLeft
  if (toe >= 0 && toe != leg.foot && IsDescendant(skeleton, toe, leg.foot)) leg.toe = toe;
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

NameSearch FindByNames(const Skeleton& skeleton) {
  NameSearch search;
  for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
    const NamedPart parsed = ParseName(skeleton.name(j));
    if (parsed.side == Side::kNone) continue;
    NamedLeg& leg = parsed.side == Side::kLeft ? search.left : search.right;
    int32_t* slot = parsed.part == Part::kHip        ? &leg.hip
                    : parsed.part == Part::kAnkle    ? &leg.ankle
                    : parsed.part == Part::kFootName ? &leg.foot_name
                                                     : &leg.toe;
    if (*slot < 0) *slot = static_cast<int32_t>(j);  // the first (highest) match wins
  }
  search.feet.left = ResolveLeg(skeleton, search.left);
  search.feet.right = ResolveLeg(skeleton, search.right);
  if (search.feet.left.hip < 0 || search.feet.right.hip < 0) return search;
  if (search.feet.left.hip == search.feet.right.hip) return search;
  search.feet.pelvis = CommonAncestor(skeleton, search.feet.left.hip, search.feet.right.hip);
  search.ok = search.feet.pelvis >= 0;
  return search;
}

// A chain of joints below a branch: each has exactly one child joint, except the last.
struct Chain {
  std::vector<int32_t> joints;
  float lowest = 0.0f;  // rest-pose height of its lowest joint or end site
  float length = 0.0f;  // sum of its bone lengths
};

Chain FollowChain(const Skeleton& skeleton, const std::vector<std::vector<int32_t>>& children,
                  const std::vector<glm::vec3>& rest, int32_t first) {
  Chain chain;
  for (int32_t j = first;;) {
    chain.joints.push_back(j);
    chain.length += glm::length(skeleton.offset(static_cast<uint32_t>(j)));
    if (children[static_cast<size_t>(j)].size() != 1) break;
    j = children[static_cast<size_t>(j)].front();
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
// in a right-handed frame. This is the same convention FacingDirection relies on.
bool FindByHierarchy(const Skeleton& skeleton, FootJoints* feet) {
  const uint32_t n = skeleton.joint_count();
  std::vector<std::vector<int32_t>> children(n);
  std::vector<glm::vec3> rest(n);
  for (uint32_t j = 0; j < n; ++j) {
    const int32_t p = skeleton.parent(j);
    rest[j] = skeleton.offset(j) + (p >= 0 ? rest[static_cast<size_t>(p)] : glm::vec3(0.0f));
    if (p >= 0) children[static_cast<size_t>(p)].push_back(static_cast<int32_t>(j));
  }
  float best_lowest = INFINITY;
  bool found = false;
  for (uint32_t b = 0; b < n; ++b) {
    if (children[b].size() < 2) continue;
    std::vector<Chain> chains;
    for (int32_t c : children[b]) {
      Chain chain = FollowChain(skeleton, children, rest, c);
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

}  // namespace

Result<FootJoints> FindFootJoints(const Skeleton& skeleton) {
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

glm::vec2 FacingDirection(std::span<const glm::vec3> positions, const FootJoints& feet) {
  const glm::vec3 hip_line = positions[static_cast<size_t>(feet.left.hip)] -
                             positions[static_cast<size_t>(feet.right.hip)];
  // cross(hip_line, +Y) = (-hip_line.z, 0, hip_line.x), kept as (x, z).
  const glm::vec2 facing(-hip_line.z, hip_line.x);
  const float length = glm::length(facing);
  return length > 1e-9f ? facing / length : glm::vec2(0.0f);
}

}  // namespace mogra
