// The spliced scene over time (scene.h): which clip frame plays at a scene frame, where a
// character is and faces there, when a clip's event happens, when the scene ends, and the
// character's body placed at a sample with the penetration depth of two bodies.
#include <algorithm>
#include <cmath>

#include "synth/ball_track.h"
#include "synth/scene.h"
#include "synth/scene_geometry.h"

namespace mogra {

using scene_geometry::Length;

// The action playing at scene frame `frame` and the frame inside its clip (clamped to the
// clip's extrapolated end after the last action).
std::pair<size_t, uint32_t> SceneEvaluator::Locate(const CharacterState& s, uint32_t frame) const {
  auto it = std::upper_bound(s.start_frame.begin(), s.start_frame.end(), frame);
  const size_t a =
      it == s.start_frame.begin() ? 0 : static_cast<size_t>(it - s.start_frame.begin()) - 1;
  return {a, std::min(frame - s.start_frame[a], library_.clips[s.clips[a]].frames)};
}

glm::vec2 SceneEvaluator::PositionAt(const CharacterState& s, uint32_t c, uint32_t frame) const {
  if (s.clips.empty()) return problem_.characters[c].start_position;
  const auto [a, f] = Locate(s, frame);
  return s.placement[a].Apply(tracks_.position[tracks_.offset[s.clips[a]] + f]);
}

float SceneEvaluator::HeadingAt(const CharacterState& s, uint32_t c, uint32_t frame) const {
  if (s.clips.empty()) return problem_.characters[c].start_heading;
  const auto [a, f] = Locate(s, frame);
  return s.placement[a].ApplyHeading(tracks_.heading[tracks_.offset[s.clips[a]] + f]);
}

uint32_t SceneEvaluator::EventFrame(const CharacterState& s, uint32_t a, const std::string& event,
                                    bool at_end) const {
  const LibraryClip& clip = library_.clips[s.clips[a]];
  if (!event.empty()) {
    for (const LibraryEvent& e : clip.events) {
      if (e.kind == event) return s.start_frame[a] + e.frame;
    }
  }
  return s.start_frame[a] + (at_end ? clip.frames : 0);
}

uint32_t SceneEvaluator::ShotArrival(const CharacterState& s, uint32_t c) const {
  for (uint32_t a = 0; a < s.actions.size(); ++a) {
    if (!shot_symbol_[s.actions[a]]) continue;
    const uint32_t release = EventFrame(s, a, "release", true);
    const glm::vec2 from = PositionAt(s, c, release);
    const double seconds =
        ShotFlightSeconds(Length(from.x - problem_.rim.x, from.y - problem_.rim.y));
    return release + static_cast<uint32_t>(std::lround(seconds / library_.frame_time));
  }
  return 0;
}

uint32_t SceneEvaluator::SceneEnd(const Scene& scene) const {
  uint32_t end = 0;
  for (uint32_t c = 0; c < scene.characters.size(); ++c) {
    const CharacterState& s = scene.characters[c];
    end = std::max({end, s.total_frames, ShotArrival(s, c)});
  }
  return end;
}

namespace {

SceneEvaluator::TrackSample MakeSample(const ClipTracks& tracks, const PlanarTransform& g,
                                       uint32_t entry, uint32_t action) {
  SceneEvaluator::TrackSample out;
  out.pelvis = g.Apply(tracks.position[entry]);
  out.heading = g.ApplyHeading(tracks.heading[entry]);
  out.cos_yaw = g.cos_yaw;
  out.sin_yaw = g.sin_yaw;
  out.reach = tracks.reach[entry];
  out.body = entry * tracks.body_points;
  out.action = action;
  return out;
}

}  // namespace

SceneEvaluator::TrackSample SceneEvaluator::SampleAt(const CharacterState& s, uint32_t c,
                                                     uint32_t frame) const {
  if (s.clips.empty()) {
    TrackSample out;
    out.pelvis = problem_.characters[c].start_position;
    out.heading = problem_.characters[c].start_heading;
    out.reach = -1.0f;  // no body
    return out;
  }
  const auto [a, f] = Locate(s, frame);
  return MakeSample(tracks_, s.placement[a], tracks_.offset[s.clips[a]] + f,
                    static_cast<uint32_t>(a));
}

void SceneEvaluator::SampleTrack(const CharacterState& s, uint32_t c, uint32_t step, uint32_t count,
                                 TrackSample* out) const {
  if (s.clips.empty()) {
    std::fill(out, out + count, SampleAt(s, c, 0));
    return;
  }
  size_t a = 0;
  for (uint32_t k = 0; k < count; ++k) {
    const uint32_t frame = k * step;
    while (a + 1 < s.clips.size() && s.start_frame[a + 1] <= frame) ++a;
    const uint32_t clip = s.clips[a];
    const uint32_t f = std::min(frame - s.start_frame[a], library_.clips[clip].frames);
    out[k] =
        MakeSample(tracks_, s.placement[a], tracks_.offset[clip] + f, static_cast<uint32_t>(a));
  }
}

void SceneEvaluator::PlaceBody(const TrackSample& sample, std::span<glm::vec3> out) const {
  const glm::vec3* relative = tracks_.body_relative.data() + sample.body;
  for (uint32_t i = 0; i < tracks_.body_points; ++i) {
    const glm::vec3& r = relative[i];
    out[i] = {sample.pelvis.x + r.x * sample.cos_yaw + r.z * sample.sin_yaw, r.y,
              sample.pelvis.y - r.x * sample.sin_yaw + r.z * sample.cos_yaw};
  }
}

// Three tests, each exact: the bodies' reach around their pelvises, then the bounds of their
// capsule groups, then the capsules of the groups that meet.
float SceneEvaluator::SamplePenetration(const TrackSample& a, const TrackSample& b) const {
  if (a.reach < 0.0f || b.reach < 0.0f) return 0.0f;
  const float dx = a.pelvis.x - b.pelvis.x, dy = a.pelvis.y - b.pelvis.y;
  const float reach = a.reach + b.reach;
  if (dx * dx + dy * dy >= reach * reach) return 0.0f;
  GroupBound bounds_a[kBodyGroups], bounds_b[kBodyGroups];
  auto place = [&](const TrackSample& s, GroupBound* out) {
    const GroupBound* relative =
        tracks_.group_bounds.data() + size_t{s.body / tracks_.body_points} * kBodyGroups;
    auto at = [&](const glm::vec3& r) {
      return glm::vec3(s.pelvis.x + r.x * s.cos_yaw + r.z * s.sin_yaw, r.y,
                       s.pelvis.y - r.x * s.sin_yaw + r.z * s.cos_yaw);
    };
    for (int g = 0; g < kBodyGroups; ++g)
      out[g] = {at(relative[g].a), at(relative[g].b), relative[g].radius};
  };
  place(a, bounds_a);
  place(b, bounds_b);
  uint8_t meets[kBodyGroups];
  MeetingGroups(bounds_a, bounds_b, meets);
  bool any = false;
  for (uint8_t m : meets) any |= m != 0;
  if (!any) return 0.0f;
  PlaceBody(a, body_a_);
  PlaceBody(b, body_b_);
  return GroupedPenetration(tracks_.collision_body, body_a_, body_b_, meets).depth;
}

}  // namespace mogra
