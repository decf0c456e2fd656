#include "annotate/rules.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "body/facing.h"
#include "core/pose_stream.h"

namespace mogra {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kAngleMargin = 30.0f;  // degrees from a direction boundary for full confidence

// 0.5 on the threshold, rising linearly to 1 at `scale` away from it.
float Margin(float value, float threshold, float scale) {
  if (!(scale > 0.0f)) return 1.0f;
  return 0.5f + 0.5f * std::min(1.0f, std::abs(value - threshold) / scale);
}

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

std::string WalkSymbol(float degrees, float forward) {
  if (std::abs(degrees) <= forward) return "walk";
  if (std::abs(degrees) >= 180.0f - forward) return "walk-back";
  return degrees > 0 ? "walk-left" : "walk-right";
}

float WalkConfidence(float degrees, float forward) {
  const float a = std::abs(degrees);
  // Distance to the nearest boundary between sectors (forward and 180 - forward).
  const float d = std::min(std::abs(a - forward), std::abs(a - (180.0f - forward)));
  return Margin(d, 0.0f, kAngleMargin);
}

LabelProposal Propose(const BodyTrack& track, const Contacts& contacts, ClipRange range,
                      const RuleOptions& o) {
  LabelProposal p;
  p.range = range;
  const auto frames = static_cast<uint32_t>(track.pelvis.size());
  const uint32_t last = std::min(range.end, frames - 1);
  const double seconds = (last > range.first ? last - range.first : 0) * track.frame_time;
  const glm::vec2 travel = track.pelvis[last] - track.pelvis[range.first];
  p.speed = seconds > 0.0 ? static_cast<float>(glm::length(travel) / seconds) : 0.0f;
  p.flight_fraction = FlightFraction(contacts, range);
  glm::vec2 facing(0.0f, 1.0f);  // DirectionReference::kCaptureZ
  if (o.reference == DirectionReference::kFacing) {
    facing = glm::vec2(0.0f);
    for (uint32_t f = range.first; f <= last; ++f) facing += track.facing[f];
    if (glm::length(facing) > 1e-6f) facing = glm::normalize(facing);
  }
  p.turn_degrees_per_second = TurnRate(track, range);
  p.direction_degrees = glm::length(travel) > 1e-6f ? DirectionDegrees(facing, travel) : 0.0f;

  const float idle_margin = Margin(p.speed, o.idle_speed, o.margin_fraction * o.idle_speed);
  if (p.speed < o.idle_speed) {
    p.symbol = "idle";
    p.confidence = idle_margin;
    return p;
  }
  const bool flight = p.flight_fraction >= o.min_flight_fraction;
  if (flight || p.speed >= o.run_speed) {
    p.symbol = p.speed >= o.dash_speed ? "dash" : "run";
    p.confidence =
        std::min(idle_margin, Margin(p.speed, o.dash_speed, o.margin_fraction * o.dash_speed));
    if (!flight) {
      p.confidence =
          std::min(p.confidence, Margin(p.speed, o.run_speed, o.margin_fraction * o.run_speed));
    }
    return p;
  }
  p.symbol = WalkSymbol(p.direction_degrees, o.forward_degrees);
  p.confidence =
      std::min({idle_margin, Margin(p.speed, o.run_speed, o.margin_fraction * o.run_speed),
                WalkConfidence(p.direction_degrees, o.forward_degrees)});
  return p;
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

std::vector<LabelProposal> ProposeLabels(const BodyTrack& track, const Contacts& contacts,
                                         std::span<const ClipRange> ranges,
                                         const RuleOptions& options) {
  std::vector<LabelProposal> proposals;
  proposals.reserve(ranges.size());
  for (const ClipRange& range : ranges) {
    if (range.first >= range.end || range.end > track.pelvis.size() ||
        range.end > contacts.left.in_contact.size() ||
        range.end > contacts.right.in_contact.size()) {
      continue;  // outside the take: nothing to measure
    }
    proposals.push_back(Propose(track, contacts, range, options));
  }
  return proposals;
}

}  // namespace mogra
