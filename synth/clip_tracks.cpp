#include "synth/clip_tracks.h"

#include <cmath>

#include "body/body_joints.h"
#include "body/facing.h"
#include "core/fk.h"

namespace mogra {

glm::vec2 RotatePlanar(glm::vec2 p, float yaw) {
  const float c = std::cos(yaw), s = std::sin(yaw);
  return {p.x * c + p.y * s, -p.x * s + p.y * c};
}

void PlanarTransform::Set(float yaw_radians, float stride_scale) {
  yaw = yaw_radians;
  scale = stride_scale;
  cos_yaw = std::cos(yaw_radians);
  sin_yaw = std::sin(yaw_radians);
  scaled_cos = stride_scale * cos_yaw;
  scaled_sin = stride_scale * sin_yaw;
}

PlanarTransform PlaceClip(const ClipTracks& tracks, uint32_t clip, glm::vec2 position,
                          float heading, float stride_scale) {
  const uint32_t o = tracks.offset[clip];
  PlanarTransform t;
  t.Set(heading - tracks.heading[o], stride_scale);
  t.translation = position - stride_scale * RotatePlanar(tracks.position[o], t.yaw);
  return t;
}

Result<ClipTracks> ComputeClipTracks(const ClipLibrary& library) {
  auto feet = FindFootJoints(library.character);
  if (!feet.ok()) return feet.error();
  auto body = BuildBodyModel(library.character);
  if (!body.ok()) return body.error();
  const Skeleton& skeleton = library.character;
  const uint32_t joints = skeleton.joint_count();
  std::vector<glm::vec3> positions(joints);
  std::vector<glm::quat> rotations(joints);
  ClipTracks tracks;
  tracks.body = std::move(body.value());
  tracks.collision_body = CoarseBodyModel(tracks.body);
  tracks.body_points = static_cast<uint32_t>(tracks.body.points.size());
  std::vector<glm::vec3> points(tracks.body_points);
  GroupBound bounds[kBodyGroups];
  for (const LibraryClip& clip : library.clips) {
    tracks.offset.push_back(static_cast<uint32_t>(tracks.position.size()));
    float previous = 0.0f;
    for (uint32_t f = 0; f < clip.frames; ++f) {
      ComputeGlobalPose(skeleton, library.frame(clip, f), positions, rotations);
      const glm::vec3 pelvis = positions[static_cast<uint32_t>(feet->pelvis)];
      ComputeBodyPoints(tracks.body, positions, rotations, points);
      for (glm::vec3& p : points) p -= glm::vec3(pelvis.x, 0.0f, pelvis.z);
      tracks.body_relative.insert(tracks.body_relative.end(), points.begin(), points.end());
      GroupBounds(tracks.collision_body, points, bounds);
      tracks.group_bounds.insert(tracks.group_bounds.end(), bounds, bounds + kBodyGroups);
      tracks.reach.push_back(HorizontalReach(tracks.collision_body, points));
      glm::vec2 facing = FacingDirection(positions, feet.value());
      float heading = std::atan2(facing.x, facing.y);
      if (facing.x == 0.0f && facing.y == 0.0f) heading = previous;
      // Unwrap, so that headings differ continuously along the clip.
      if (f > 0) {
        while (heading - previous > float(M_PI)) heading -= float(2 * M_PI);
        while (heading - previous < -float(M_PI)) heading += float(2 * M_PI);
      }
      previous = heading;
      tracks.position.emplace_back(pelvis.x, pelvis.z);
      tracks.heading.push_back(heading);
    }
    // One frame past the end, continuing the last step (a one-frame clip stands still).
    const size_t last = tracks.position.size() - 1;
    tracks.body_relative.insert(tracks.body_relative.end(), points.begin(), points.end());
    tracks.group_bounds.insert(tracks.group_bounds.end(), bounds, bounds + kBodyGroups);
    tracks.reach.push_back(tracks.reach.back());
    if (clip.frames >= 2) {
      tracks.position.push_back(2.0f * tracks.position[last] - tracks.position[last - 1]);
      tracks.heading.push_back(2.0f * tracks.heading[last] - tracks.heading[last - 1]);
    } else {
      tracks.position.push_back(tracks.position[last]);
      tracks.heading.push_back(tracks.heading[last]);
    }
    uint32_t key = clip.frames / 2;
    for (const LibraryEvent& e : clip.events) {
      if (e.kind.rfind("contact", 0) != 0 && e.frame < clip.frames) {
        key = e.frame;
        break;
      }
    }
    tracks.key_frame.push_back(key);
  }
  return tracks;
}

}  // namespace mogra
