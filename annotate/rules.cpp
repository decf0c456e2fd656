#include "annotate/rules.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include <glm/geometric.hpp>

#include "annotate/session_gaits.h"
#include "body/facing.h"
#include "core/pose_stream.h"

namespace mogra {
namespace {

constexpr float kPi = 3.14159265358979f;

float FlightFraction(const Contacts& contacts, ClipRange range) {
  if (range.frames() == 0) return 0.0f;
  uint32_t flight = 0;
  for (uint32_t f = range.first; f < range.end; ++f) {
    if (!contacts.left.in_contact[f] && !contacts.right.in_contact[f]) ++flight;
  }
  return static_cast<float>(flight) / static_cast<float>(range.frames());
}

// Signed angle from `facing` to `travel`, degrees, positive towards the character's left.
float DirectionDegrees(glm::vec2 facing, glm::vec2 travel) {
  // Facing +Z (0, 1) has its left at +X (1, 0): left = (facing.y, -facing.x).
  const glm::vec2 left(facing.y, -facing.x);
  return std::atan2(glm::dot(travel, left), glm::dot(travel, facing)) * 180.0f / kPi;
}

// Turn rate around the clip, degrees per second, positive to the left: the facing half a clip
// before its start against half a clip after its end. The window spans two half cycles, one full
// stride, so the pelvis' yaw swing with each step (about ±10°) cancels out. Reported, not used
// by the rules: Bandai Namco's walk-left/right turned out not to be curved walks (|rate| stays
// under 25°/s in every locomotion content).
float TurnRate(const BodyTrack& track, ClipRange range) {
  const auto frames = static_cast<uint32_t>(track.facing.size());
  const uint32_t half = range.frames() / 2;
  const uint32_t a = range.first >= half ? range.first - half : 0;
  const uint32_t b = std::min(frames - 1, range.end + half);
  if (b <= a) return 0.0f;
  return DirectionDegrees(track.facing[a], track.facing[b]) /
         static_cast<float>((b - a) * track.frame_time);
}

// The clip with the clips that touch it on either side (a half cycle's neighbours in a walk):
// one stride, over which a gait's flight is measured.
ClipRange StrideAround(std::span<const ClipRange> ranges, size_t i) {
  ClipRange stride = ranges[i];
  if (i > 0 && ranges[i - 1].end == stride.first) stride.first = ranges[i - 1].first;
  if (i + 1 < ranges.size() && ranges[i + 1].first == stride.end) stride.end = ranges[i + 1].end;
  return stride;
}

ClipMeasures Measure(const BodyTrack& track, const Contacts& contacts,
                     std::span<const ClipRange> ranges, size_t i) {
  const ClipRange range = ranges[i];
  ClipMeasures m;
  m.range = range;
  const auto frames = static_cast<uint32_t>(track.pelvis.size());
  const uint32_t last = std::min(range.end, frames - 1);
  const double seconds = (last > range.first ? last - range.first : 0) * track.frame_time;
  const glm::vec2 travel = track.pelvis[last] - track.pelvis[range.first];
  m.speed = seconds > 0.0 ? static_cast<float>(glm::length(travel) / seconds) : 0.0f;
  m.leg_length = track.leg_length > 0.05f ? track.leg_length : kReferenceLegLength;
  m.froude_speed = m.speed / std::sqrt(kGravity * m.leg_length);
  const ClipRange stride = StrideAround(ranges, i);
  m.flight_fraction = FlightFraction(contacts, range);
  m.stride_flight_fraction = FlightFraction(contacts, stride);
  glm::vec2 facing(0.0f);
  for (uint32_t f = range.first; f <= last; ++f) facing += track.facing[f];
  facing = glm::length(facing) > 1e-6f ? glm::normalize(facing) : glm::vec2(0.0f, 1.0f);
  m.turn_degrees_per_second = TurnRate(track, range);
  if (glm::length(travel) > 1e-6f) {
    m.direction_degrees = DirectionDegrees(facing, travel);
    m.heading_degrees = DirectionDegrees(glm::vec2(0.0f, 1.0f), travel);
  }
  return m;
}

}  // namespace

Result<BodyTrack> ComputeBodyTrack(const Take& take, const FootJoints& feet) {
  const uint32_t n = take.skeleton.joint_count();
  const auto valid = [&](int32_t j) { return j >= 0 && static_cast<uint32_t>(j) < n; };
  if (!valid(feet.pelvis) || !valid(feet.left.hip) || !valid(feet.right.hip)) {
    return MakeError(ErrorCode::kInvalidInput,
                     "pelvis and hip joints do not belong to the skeleton");
  }
  const uint32_t frames = take.motion.frame_count();
  BodyTrack track;
  track.frame_time = take.motion.frame_time();
  track.leg_length = MeanLegLength(take.skeleton, feet);
  track.pelvis.resize(frames);
  track.facing.resize(frames);
  PoseStream stream(take.skeleton, take.motion);
  for (uint32_t first = 0; first < frames; first += stream.count()) {
    stream.Compute(first);
    for (uint32_t f = first; f < first + stream.count(); ++f) {
      const auto p = stream.positions(f);
      const glm::vec3 pelvis = p[static_cast<size_t>(feet.pelvis)];
      track.pelvis[f] = glm::vec2(pelvis.x, pelvis.z);
      track.facing[f] = FacingDirection(p, feet);
    }
  }
  return track;
}

std::vector<ClipMeasures> MeasureClips(const BodyTrack& track, const Contacts& contacts,
                                       std::span<const ClipRange> ranges) {
  std::vector<ClipMeasures> measures;
  measures.reserve(ranges.size());
  const auto inside = [&](ClipRange range) {
    return range.first < range.end && range.end <= track.pelvis.size() &&
           range.end <= track.facing.size() && range.end <= contacts.left.in_contact.size() &&
           range.end <= contacts.right.in_contact.size();
  };
  std::vector<ClipRange> kept;  // outside the take: nothing to measure
  std::copy_if(ranges.begin(), ranges.end(), std::back_inserter(kept), inside);
  for (size_t i = 0; i < kept.size(); ++i) measures.push_back(Measure(track, contacts, kept, i));
  return measures;
}

std::vector<LabelProposal> ProposeLabels(const BodyTrack& track, const Contacts& contacts,
                                         std::span<const ClipRange> ranges,
                                         const RuleOptions& options) {
  return LabelSession(MeasureClips(track, contacts, ranges), options);
}

}  // namespace mogra
