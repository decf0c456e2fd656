#include "db/take_precision.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>

#include "core/fk.h"
#include "core/units.h"

namespace mogra {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool HasChannels(const Skeleton& skeleton, uint32_t joint) {
  return skeleton.channels(joint).count > 0;
}

}  // namespace

std::vector<double> PrecisionSteps(const Skeleton& skeleton, double bound, double factor) {
  const uint32_t joints = skeleton.joint_count();
  // reach[j]: the longest path from j down to a descendant joint or end site (metres), an upper
  // bound of their distance in any pose. Parents precede children, so one backward pass.
  std::vector<double> reach(joints, 0.0);
  for (const EndSite& site : skeleton.end_sites()) {
    reach[site.parent] =
        std::max(reach[site.parent], static_cast<double>(glm::length(site.offset)));
  }
  for (uint32_t j = joints; j-- > 1;) {
    const auto parent = static_cast<uint32_t>(skeleton.parent(j));
    reach[parent] =
        std::max(reach[parent], reach[j] + static_cast<double>(glm::length(skeleton.offset(j))));
  }
  // depth[j]: channel-bearing joints from the root down to j; the deepest chain shares the bound.
  std::vector<uint32_t> depth(joints, 0);
  uint32_t deepest = 1;
  for (uint32_t j = 0; j < joints; ++j) {
    const uint32_t above = j == 0 ? 0 : depth[static_cast<uint32_t>(skeleton.parent(j))];
    depth[j] = above + (HasChannels(skeleton, j) ? 1 : 0);
    deepest = std::max(deepest, depth[j]);
  }
  // The root's translation counts as one more share when it moves.
  const double share = bound / (deepest + 1);
  std::vector<double> steps(skeleton.channel_count(), 0.0);
  for (uint32_t c = 0; c < skeleton.channel_count(); ++c) {
    const uint32_t joint = skeleton.ChannelJoint(c);
    if (IsPosition(skeleton.ChannelTypeAt(c))) {
      // Three axes each off by step / 2: |error| <= sqrt(3) step / 2.
      steps[c] = factor * 2.0 * share / std::sqrt(3.0);
    } else {
      const uint32_t angles = std::max<uint32_t>(1, skeleton.channels(joint).rotation_count);
      // A rotation that moves nothing below it (a leaf without end site) still gets a step, as if
      // it reached a centimetre.
      const double arm = std::max(reach[joint], 0.01);
      steps[c] = factor * 2.0 * share / (angles * arm) * 180.0 / kPi;
    }
  }
  return steps;
}

double MaxFkError(const Skeleton& skeleton, const Motion& reference, const Motion& stored) {
  const uint32_t joints = skeleton.joint_count();
  std::vector<glm::dvec3> a(joints), b(joints);
  std::vector<glm::dquat> ra(joints), rb(joints);
  double worst = 0.0;
  for (uint32_t f = 0; f < reference.frame_count(); ++f) {
    ComputeGlobalPose(skeleton, reference.frame(f), a, ra);
    ComputeGlobalPose(skeleton, stored.frame(f), b, rb);
    for (uint32_t j = 0; j < joints; ++j) worst = std::max(worst, glm::length(a[j] - b[j]));
  }
  return worst;
}

Result<double> ParsePrecision(const std::string& text) {
  if (text == "lossless") return 0.0;
  if (text == "lossy") return kDefaultPrecisionMetres;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  double value = 0.0;
  const auto [stop, ec] = std::from_chars(begin, end, value);
  double metres_per_unit = 1.0;
  if (ec == std::errc() && stop != end) {
    const auto unit = ParseLengthUnit(std::string_view(stop, static_cast<size_t>(end - stop)));
    metres_per_unit = unit ? *unit : 0.0;
  }
  if (ec != std::errc() || metres_per_unit <= 0.0 || !(value > 0.0) || !std::isfinite(value)) {
    return MakeError(ErrorCode::kInvalidInput,
                     "--precision: expected 'lossless', 'lossy' (0.1 mm) or a positive FK error "
                     "bound with a unit such as 0.1mm, 0.05cm, 1e-4m; found '" +
                         text + "'");
  }
  return value * metres_per_unit;
}

}  // namespace mogra
