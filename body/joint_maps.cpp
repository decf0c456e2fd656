#include "body/joint_maps.h"

namespace mogra {

std::optional<JointMap> JointMapBetween(const Skeleton& source, const Skeleton& target,
                                        const JointNaming& naming) {
  const std::optional<DialectMatch> from = naming.Identify(source);
  const std::optional<DialectMatch> to = naming.Identify(target);
  if (!from || !to) return std::nullopt;
  JointMap map;
  map.source_skeleton = "dialect:" + naming.dialects()[from->dialect].name;
  for (size_t p = 0; p < kBodyPartCount; ++p) {
    const auto part = static_cast<BodyPart>(p);
    for (const Side side : {Side::kLeft, Side::kRight}) {
      if (side == Side::kRight && !IsSided(part)) continue;
      const int32_t a = from->joint(part, side), b = to->joint(part, side);
      if (a < 0 || b < 0) continue;
      map.joints.emplace_back(source.name(static_cast<uint32_t>(a)),
                              target.name(static_cast<uint32_t>(b)));
    }
  }
  if (map.joints.empty()) return std::nullopt;
  return map;
}

}  // namespace mogra
