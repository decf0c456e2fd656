#include "core/units.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/fk.h"
#include "core/text.h"

namespace mogra {
namespace {

constexpr double kNominalLegChain = 1.0;                   // metres, adult hip-to-toe chain
constexpr double kMinLegChain = 0.35, kMaxLegChain = 1.7;  // metres: a toddler to a tall adult
constexpr uint32_t kMinLegJoints = 2;  // below the branch: a thigh and a shin at least
constexpr double kMinLegDrop = 0.25;   // the foot hangs this fraction of the chain below the branch

bool HasCmuJointNames(const Skeleton& skeleton) {
  return skeleton.FindJoint("LHipJoint") >= 0 && skeleton.FindJoint("RHipJoint") >= 0;
}

std::string Format(const char* format, double a, double b = 0.0) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, format, a, b);
  return buffer;
}

// Joint names of legs in the exporters we know (UpLeg, LeftHip, RThigh, l_knee, Foot, ToeBase…).
bool HasLegName(std::string_view name) {
  const std::string lower = AsciiLower(name);
  for (const char* part : {"leg", "thigh", "knee", "shin", "calf", "foot", "ankle", "toe", "hip"}) {
    if (lower.find(part) != std::string::npos) return true;
  }
  return false;
}

// Child counts of every joint (end sites count as children).
std::vector<uint32_t> CountChildren(const Skeleton& skeleton) {
  std::vector<uint32_t> children(skeleton.joint_count(), 0);
  for (uint32_t j = 1; j < skeleton.joint_count(); ++j) ++children[skeleton.parent(j)];
  for (const EndSite& site : skeleton.end_sites()) ++children[site.parent];
  return children;
}

}  // namespace

std::optional<double> ParseLengthUnit(std::string_view text) {
  for (const LengthUnit& unit : kLengthUnits) {
    if (text == unit.name) return unit.metres;
  }
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !(value > 0.0) ||
      !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

std::string_view LengthUnitName(double metres_per_unit) {
  for (const LengthUnit& unit : kLengthUnits) {
    if (std::abs(unit.metres - metres_per_unit) <= 1e-12 * unit.metres) return unit.name;
  }
  return "custom";
}

double MeasureLegChain(const Skeleton& skeleton, const Motion& motion) {
  const uint32_t n = skeleton.joint_count();
  const auto sites = skeleton.end_sites();
  if (n < 2 || motion.frame_count() == 0) return 0.0;
  const std::vector<uint32_t> children = CountChildren(skeleton);

  // Mean height of every leaf point and mean length of every bone over sampled frames.
  const uint32_t samples = std::min<uint32_t>(32, motion.frame_count());
  std::vector<glm::vec3> positions(n), site_positions(sites.size());
  std::vector<glm::quat> rotations(n);
  std::vector<double> bone_length(n, 0.0), site_length(sites.size(), 0.0);
  std::vector<double> joint_height(n, 0.0), site_height(sites.size(), 0.0);
  for (uint32_t s = 0; s < samples; ++s) {
    const uint32_t f =
        static_cast<uint32_t>((static_cast<uint64_t>(s) * motion.frame_count()) / samples);
    ComputeGlobalPose(skeleton, motion.frame(f), positions, rotations);
    ComputeEndSitePositions(skeleton, positions, rotations, site_positions);
    for (uint32_t j = 0; j < n; ++j) {
      joint_height[j] += positions[j].y;
      if (j > 0) bone_length[j] += glm::length(positions[j] - positions[skeleton.parent(j)]);
    }
    for (size_t e = 0; e < sites.size(); ++e) {
      site_height[e] += site_positions[e].y;
      site_length[e] += glm::length(sites[e].offset);
    }
  }

  // The lowest leaf is a foot (toe tip when the skeleton has end sites there).
  double lowest = INFINITY, chain = 0.0;
  int32_t joint = -1;
  for (size_t e = 0; e < sites.size(); ++e) {
    if (site_height[e] < lowest) {
      lowest = site_height[e];
      chain = site_length[e];
      joint = static_cast<int32_t>(sites[e].parent);
    }
  }
  for (uint32_t j = 0; j < n; ++j) {
    if (children[j] == 0 && joint_height[j] < lowest) {
      lowest = joint_height[j];
      chain = 0.0;
      joint = static_cast<int32_t>(j);
    }
  }
  // Climb to the branch that separates this leg from the rest of the body.
  const double leaf_height = lowest;
  bool reached_branch = false, named_leg = false;
  uint32_t chain_joints = 0;
  double branch_height = 0.0;
  while (joint > 0) {
    chain += bone_length[joint];
    ++chain_joints;
    named_leg = named_leg || HasLegName(skeleton.name(static_cast<uint32_t>(joint)));
    const int32_t parent = skeleton.parent(joint);
    if (children[parent] >= 2) {
      reached_branch = true;
      branch_height = joint_height[parent];
      break;
    }
    joint = parent;
  }
  // A leg has a thigh and a shin below the branch (or a joint named like a leg's), and hangs down
  // from it (even crouching). A lowest leaf one bone from the root (a tracker's hand: root, head,
  // two hands) is no leg, and measuring it would only pick a unit at random.
  if (!reached_branch || (chain_joints < kMinLegJoints && !named_leg)) return 0.0;
  if ((branch_height - leaf_height) < kMinLegDrop * chain) return 0.0;
  return chain / samples;
}

UnitDetection DetectUnit(const Skeleton& skeleton, const Motion& motion) {
  UnitDetection out;
  out.leg_length = MeasureLegChain(skeleton, motion);
  const double leg = out.leg_length;
  const double cmu = kLengthUnits[5].metres;
  if (HasCmuJointNames(skeleton) &&
      (leg == 0.0 || (leg * cmu >= kMinLegChain && leg * cmu <= kMaxLegChain))) {
    out.metres_per_unit = cmu;
    out.unit = "cmu";
    out.method = Format("CMU joint names (LHipJoint, RHipJoint); leg chain %.3f units = %.3f m",
                        leg, leg * cmu);
    return out;
  }
  if (leg <= 0.0) {
    // Skeletons without legs are mostly trackers (VR: a head and two hands), which write metres.
    out.metres_per_unit = 1.0;
    out.unit = "m";
    out.method = "no leg chain; assumed metres; override with --scale";
    return out;
  }
  double best_score = INFINITY;
  for (const LengthUnit& unit : kLengthUnits) {
    if (unit.name == "cmu") continue;  // only with the CMU joint names, see above
    const double metres = leg * unit.metres;
    if (metres < kMinLegChain || metres > kMaxLegChain) continue;
    const double score = std::abs(std::log(metres / kNominalLegChain));
    if (score < best_score) {
      best_score = score;
      out.metres_per_unit = unit.metres;
      out.unit = std::string(unit.name);
    }
  }
  if (best_score == INFINITY) {
    out.metres_per_unit = 0.01;
    out.unit = "cm";
    out.method = Format(
        "leg chain %.4g file units fits no known unit; assumed centimetres "
        "(override with --scale)",
        leg);
    return out;
  }
  out.method = Format("leg chain %.4g file units = %.3f m", leg, leg * out.metres_per_unit);
  return out;
}

}  // namespace mogra
