// From a sampled scene to animation (scene_motion.h): clips spliced into one Motion per player
// with blended seams and a settling idle, then post-processing (root-path correction, foot
// locking).
#include "synth/scene_motion.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <glm/gtc/quaternion.hpp>

#include "body/body_joints.h"
#include "body/contacts.h"
#include "core/euler.h"
#include "core/fk.h"
#include "core/take.h"

namespace mogra {
namespace {

const glm::vec3 kUp(0.0f, 1.0f, 0.0f);

float SmoothDecay(uint32_t i, uint32_t n) {
  const float x = static_cast<float>(i + 1) / static_cast<float>(n + 1);
  return 1.0f - x * x * (3.0f - 2.0f * x);
}

glm::quat ShortestOffset(const glm::quat& to, const glm::quat& from) {
  glm::quat d = to * glm::inverse(from);
  if (d.w < 0.0f) d = -d;
  return d;
}

// Analytic two-bone IK (law of cosines): rotates hip and knee so that the ankle reaches
// `target`, keeping the leg in its current bend plane. Globals are the frame's FK result.
void SolveTwoBone(const glm::vec3& hip, const glm::vec3& knee, const glm::vec3& ankle,
                  const glm::vec3& target, const glm::quat& hip_global,
                  const glm::quat& knee_global, glm::quat& hip_local, glm::quat& knee_local) {
  auto normalized = [](glm::vec3 v) {
    const float l = glm::length(v);
    return l > 1e-8f ? v / l : glm::vec3(0.0f);
  };
  auto angle = [](glm::vec3 a, glm::vec3 b) {
    return std::acos(std::clamp(glm::dot(a, b), -1.0f, 1.0f));
  };
  const float upper = glm::length(knee - hip), lower = glm::length(ankle - knee);
  if (upper < 1e-6f || lower < 1e-6f) return;
  const float reach =
      std::clamp(glm::length(target - hip), std::abs(upper - lower) + 1e-4f, upper + lower - 1e-4f);
  const glm::vec3 ha = normalized(ankle - hip), hk = normalized(knee - hip),
                  kh = normalized(hip - knee), ka = normalized(ankle - knee),
                  ht = normalized(target - hip);
  const float hip_now = angle(ha, hk), knee_now = angle(kh, ka), swing = angle(ha, ht);
  const float hip_want = std::acos(std::clamp(
      (lower * lower - upper * upper - reach * reach) / (-2.0f * upper * reach), -1.0f, 1.0f));
  const float knee_want = std::acos(std::clamp(
      (reach * reach - upper * upper - lower * lower) / (-2.0f * upper * lower), -1.0f, 1.0f));
  glm::vec3 bend = normalized(glm::cross(ankle - hip, knee - hip));
  if (glm::length(bend) < 0.5f) bend = normalized(glm::cross(ankle - hip, glm::vec3(1, 0, 0)));
  const glm::vec3 swing_axis = normalized(glm::cross(ankle - hip, target - hip));
  const glm::quat r0 = glm::angleAxis(hip_want - hip_now, glm::inverse(hip_global) * bend);
  const glm::quat r1 = glm::angleAxis(knee_want - knee_now, glm::inverse(knee_global) * bend);
  glm::quat r2(1, 0, 0, 0);
  if (glm::length(swing_axis) > 0.5f)
    r2 = glm::angleAxis(swing, glm::inverse(hip_global) * swing_axis);
  hip_local = hip_local * (r0 * r2);
  knee_local = knee_local * r1;
}

struct Leg {
  int32_t hip = -1, knee = -1, ankle = -1;
};

double SlidingCm(const std::vector<glm::vec3>& ankle, const FootContacts& contacts,
                 uint32_t& frames) {
  double travel = 0.0;
  for (const ClipRange& r : contacts.intervals) {
    for (uint32_t f = r.first + 1; f < r.end && f < ankle.size(); ++f) {
      travel += std::hypot(ankle[f].x - ankle[f - 1].x, ankle[f].z - ankle[f - 1].z);
      ++frames;
    }
  }
  return travel * 100.0;
}

}  // namespace

Motion SpliceCharacter(const ClipLibrary& library, const CharacterState& state,
                       const SpliceOptions& options) {
  const Skeleton& skeleton = library.character;
  const uint32_t channels = skeleton.channel_count();
  std::vector<float> values(static_cast<size_t>(state.total_frames) * channels);
  Motion motion(state.total_frames, channels, library.frame_time, std::move(values));
  for (size_t a = 0; a < state.clips.size(); ++a) {
    const LibraryClip& clip = library.clips[state.clips[a]];
    const PlanarTransform& g = state.placement[a];
    const glm::quat yaw = glm::angleAxis(g.yaw, kUp);
    for (uint32_t f = 0; f < clip.frames; ++f) {
      std::span<const float> source = library.frame(clip, f);
      std::span<float> target = motion.frame(state.start_frame[a] + f);
      std::copy(source.begin(), source.end(), target.begin());
      glm::vec3 t = yaw * LocalTranslation(skeleton, 0, source);
      t.x = g.scale * t.x + g.translation.x;  // the stride warp scales ground travel only
      t.z = g.scale * t.z + g.translation.y;
      SetLocalTranslation(skeleton, 0, t, target);
      SetLocalRotation(skeleton, 0, yaw * LocalRotation(skeleton, 0, source), target);
    }
  }
  // Seams: decay the offset from the previous clip's last pose into the new clip.
  std::vector<glm::quat> offsets(skeleton.joint_count());
  for (size_t a = 1; a < state.clips.size(); ++a) {
    const uint32_t seam = state.start_frame[a];
    if (seam == 0 || seam >= motion.frame_count()) continue;
    BlendSeam(skeleton, seam, std::min(options.blend_frames, library.clips[state.clips[a]].frames),
              offsets, motion);
  }
  return motion;
}

void BlendSeam(const Skeleton& skeleton, uint32_t seam, uint32_t n, std::vector<glm::quat>& offsets,
               Motion& motion) {
  offsets.resize(skeleton.joint_count());
  std::span<const float> before = motion.frame(seam - 1), after = motion.frame(seam);
  for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
    offsets[j] =
        ShortestOffset(LocalRotation(skeleton, j, before), LocalRotation(skeleton, j, after));
  }
  const float height =
      LocalTranslation(skeleton, 0, before).y - LocalTranslation(skeleton, 0, after).y;
  n = std::min(n, motion.frame_count() - seam);
  for (uint32_t i = 0; i < n; ++i) {
    const float w = SmoothDecay(i, n);
    std::span<float> frame = motion.frame(seam + i);
    for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
      if (skeleton.channels(j).rotation_count != 3) continue;
      const glm::quat q =
          glm::slerp(glm::quat(1, 0, 0, 0), offsets[j], w) * LocalRotation(skeleton, j, frame);
      SetLocalRotation(skeleton, j, q, frame);
    }
    glm::vec3 t = LocalTranslation(skeleton, 0, frame);
    t.y += w * height;
    SetLocalTranslation(skeleton, 0, t, frame);
  }
}

int32_t SettleClip(const ClipLibrary& library, const Grammar& grammar) {
  const SymbolId idle = grammar.find_symbol("idle");
  if (idle == kNoSymbol || idle >= library.clips_of_symbol.size()) return -1;
  int32_t best = -1;
  for (uint32_t clip : library.clips_of_symbol[idle]) {
    const LibraryClip& c = library.clips[clip];
    if (c.trimmed_from >= 0 || c.frames < 2) continue;
    if (best < 0 || c.frames > library.clips[static_cast<uint32_t>(best)].frames)
      best = static_cast<int32_t>(clip);
  }
  return best;
}

void AppendSettle(const ClipLibrary& library, const ClipTracks& tracks, uint32_t clip,
                  glm::vec2 position, float heading, uint32_t frames, Motion& motion,
                  const SpliceOptions& options) {
  if (frames == 0) return;
  const Skeleton& skeleton = library.character;
  const uint32_t channels = skeleton.channel_count(), before = motion.frame_count();
  std::vector<float> values(static_cast<size_t>(before + frames) * channels);
  std::copy(motion.values().begin(), motion.values().end(), values.begin());
  motion = Motion(before + frames, channels, library.frame_time, std::move(values));
  const LibraryClip& settle = library.clips[clip];
  const PlanarTransform g = PlaceClip(tracks, clip, position, heading);
  const glm::quat yaw = glm::angleAxis(g.yaw, kUp);
  const uint32_t period = 2 * (settle.frames - 1);  // forward, then back
  for (uint32_t i = 0; i < frames; ++i) {
    const uint32_t k = period > 0 ? i % period : 0;
    const uint32_t f = k < settle.frames ? k : period - k;
    std::span<const float> source = library.frame(settle, f);
    std::span<float> target = motion.frame(before + i);
    std::copy(source.begin(), source.end(), target.begin());
    glm::vec3 t = yaw * LocalTranslation(skeleton, 0, source);
    t.x += g.translation.x;
    t.z += g.translation.y;
    SetLocalTranslation(skeleton, 0, t, target);
    SetLocalRotation(skeleton, 0, yaw * LocalRotation(skeleton, 0, source), target);
  }
  if (before > 0) {
    std::vector<glm::quat> offsets;
    BlendSeam(skeleton, before, 2 * options.blend_frames, offsets, motion);
  }
}

std::vector<RootTarget> RootTargets(const SynthesisProblem& problem,
                                    const SceneEvaluator& /*evaluator*/, const ClipLibrary& library,
                                    const Scene& scene, uint32_t c) {
  std::vector<RootTarget> targets;
  const CharacterState& s = scene.characters[c];
  for (const ActionConstraint& k : problem.characters[c].constraints) {
    if (k.kind != ActionConstraint::Kind::kPosition || k.role_index >= s.role_match.size())
      continue;
    const int32_t a = s.role_match[k.role_index];
    if (a < 0 || s.total_frames == 0) continue;
    if (k.at_start && k.role_index == 0) {
      // The start circle holds at the scene's first frame, as the sampler evaluates it (the
      // player may move before its first role action).
      targets.push_back({0, k.point});
      continue;
    }
    const uint32_t local = k.at_start ? 0 : library.clips[s.clips[a]].frames;
    targets.push_back({std::min(s.start_frame[a] + local, s.total_frames - 1), k.point});
  }
  return targets;
}

std::vector<glm::vec2> SplineDisplacement(
    uint32_t frames, const std::vector<std::pair<uint32_t, glm::vec2>>& residuals) {
  std::vector<glm::vec2> d(frames, glm::vec2(0.0f));
  if (residuals.empty() || frames == 0) return d;
  // Knots: one per frame (residuals at the same frame are averaged), sorted.
  std::map<uint32_t, std::pair<glm::vec2, int>> merged;
  for (const auto& [frame, r] : residuals) {
    auto& slot = merged[std::min(frame, frames - 1)];
    slot.first += r;
    ++slot.second;
  }
  std::vector<double> t;
  std::vector<glm::dvec2> y;
  for (const auto& [frame, sum] : merged) {
    t.push_back(frame);
    y.push_back(glm::dvec2(sum.first) / static_cast<double>(sum.second));
  }
  const size_t n = t.size();
  // Natural cubic spline: second derivatives m from the tridiagonal system, m_0 = m_{n-1} = 0.
  std::vector<glm::dvec2> m(n, glm::dvec2(0.0));
  if (n > 2) {
    std::vector<double> diag(n, 0.0), upper(n, 0.0);
    std::vector<glm::dvec2> rhs(n, glm::dvec2(0.0));
    for (size_t i = 1; i + 1 < n; ++i) {
      const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
      diag[i] = 2.0 * (h0 + h1);
      upper[i] = h1;
      rhs[i] = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
      if (i > 1) {  // eliminate the sub-diagonal h0 against the previous row
        const double factor = h0 / diag[i - 1];
        diag[i] -= factor * upper[i - 1];
        rhs[i] -= factor * rhs[i - 1];
      }
    }
    for (size_t i = n - 2; i >= 1; --i) {
      m[i] = (rhs[i] - upper[i] * m[i + 1]) / diag[i];
      if (i == 1) break;
    }
  }
  size_t segment = 0;
  for (uint32_t f = 0; f < frames; ++f) {
    if (f <= t.front()) {
      d[f] = glm::vec2(y.front());
      continue;
    }
    if (f >= t.back()) {
      d[f] = glm::vec2(y.back());
      continue;
    }
    while (segment + 1 < n && t[segment + 1] < f) ++segment;
    const double h = t[segment + 1] - t[segment];
    const double a = (t[segment + 1] - f) / h, b = (f - t[segment]) / h;
    const glm::dvec2 value =
        a * y[segment] + b * y[segment + 1] +
        ((a * a * a - a) * m[segment] + (b * b * b - b) * m[segment + 1]) * (h * h) / 6.0;
    d[f] = glm::vec2(value);
  }
  return d;
}

Result<double> FootSliding(const Skeleton& skeleton, const Motion& motion,
                           uint32_t* contact_frames) {
  auto feet = FindFootJoints(skeleton);
  if (!feet.ok()) return feet.error();
  Take take;
  take.skeleton = skeleton;
  take.motion = motion;
  auto contacts = DetectContacts(take, feet.value());
  if (!contacts.ok()) return contacts.error();
  std::vector<glm::vec3> positions(skeleton.joint_count());
  std::vector<glm::quat> rotations(skeleton.joint_count());
  std::vector<glm::vec3> left(motion.frame_count()), right(motion.frame_count());
  for (uint32_t f = 0; f < motion.frame_count(); ++f) {
    ComputeGlobalPose(skeleton, motion.frame(f), positions, rotations);
    left[f] = positions[static_cast<uint32_t>(feet->left.foot)];
    right[f] = positions[static_cast<uint32_t>(feet->right.foot)];
  }
  uint32_t frames = 0;
  const double cm =
      SlidingCm(left, contacts->left, frames) + SlidingCm(right, contacts->right, frames);
  if (contact_frames) *contact_frames = frames;
  return frames ? cm / frames : 0.0;
}

Result<PostProcessReport> PostProcess(const Skeleton& skeleton, Motion& motion,
                                      const std::vector<RootTarget>& targets, bool lock_feet) {
  auto report = CorrectRootPath(skeleton, motion, targets);
  if (!report.ok()) return report.error();
  if (Status s = LockFeet(skeleton, motion, lock_feet, report.value()); !s.ok()) return s.error();
  return report;
}

void AddRootDisplacement(const Skeleton& skeleton, std::span<const glm::vec2> d, Motion& motion,
                         PostProcessReport& report) {
  const uint32_t frames = std::min<uint32_t>(motion.frame_count(), static_cast<uint32_t>(d.size()));
  report.added.resize(motion.frame_count(), glm::vec2(0.0f));
  for (uint32_t f = 0; f < frames; ++f) {
    glm::vec3 t = LocalTranslation(skeleton, 0, motion.frame(f));
    t.x += d[f].x;
    t.z += d[f].y;
    SetLocalTranslation(skeleton, 0, t, motion.frame(f));
    report.added[f] += d[f];
  }
  report.max_added_speed_mps = 0.0;
  for (uint32_t f = 1; f < report.added.size(); ++f) {
    report.max_added_speed_mps =
        std::max<double>(report.max_added_speed_mps,
                         glm::length(report.added[f] - report.added[f - 1]) / motion.frame_time());
  }
}

Result<PostProcessReport> CorrectRootPath(const Skeleton& skeleton, Motion& motion,
                                          const std::vector<RootTarget>& targets) {
  auto feet = FindFootJoints(skeleton);
  if (!feet.ok()) return feet.error();
  PostProcessReport report;
  const uint32_t joints = skeleton.joint_count(), frames = motion.frame_count();
  std::vector<glm::vec3> positions(joints);
  std::vector<glm::quat> rotations(joints);
  auto pelvis_at = [&](uint32_t f) {
    ComputeGlobalPose(skeleton, motion.frame(f), positions, rotations);
    const glm::vec3 p = positions[static_cast<uint32_t>(feet->pelvis)];
    return glm::vec2(p.x, p.z);
  };
  // 1. Root path: hit every positional target exactly, spread smoothly.
  std::vector<std::pair<uint32_t, glm::vec2>> residuals;
  for (const RootTarget& target : targets) {
    if (target.frame >= frames) continue;
    const glm::vec2 r = target.position - pelvis_at(target.frame);
    report.max_target_error_before_m =
        std::max<double>(report.max_target_error_before_m, glm::length(r));
    residuals.emplace_back(target.frame, r);
  }
  AddRootDisplacement(skeleton, SplineDisplacement(frames, residuals), motion, report);
  for (const RootTarget& target : targets) {
    if (target.frame >= frames) continue;
    report.max_target_error_after_m = std::max<double>(
        report.max_target_error_after_m, glm::length(target.position - pelvis_at(target.frame)));
  }
  return report;
}

Status LockFeet(const Skeleton& skeleton, Motion& motion, bool lock_feet,
                PostProcessReport& report) {
  auto feet = FindFootJoints(skeleton);
  if (!feet.ok()) return feet.error();
  const uint32_t joints = skeleton.joint_count(), frames = motion.frame_count();
  std::vector<glm::vec3> positions(joints);
  std::vector<glm::quat> rotations(joints);
  // Feet: pin each contact and solve the legs.
  Leg legs[2];
  const LegJoints* sides[2] = {&feet->left, &feet->right};
  for (int s = 0; s < 2; ++s) {
    legs[s].ankle = sides[s]->foot;
    legs[s].knee = legs[s].ankle >= 0 ? skeleton.parent(static_cast<uint32_t>(legs[s].ankle)) : -1;
    legs[s].hip = legs[s].knee >= 0 ? skeleton.parent(static_cast<uint32_t>(legs[s].knee)) : -1;
  }
  Take take;
  take.skeleton = skeleton;
  take.motion = motion;
  auto contacts = DetectContacts(take, feet.value());
  if (!contacts.ok() || frames < 2) return Status::Ok();
  const FootContacts* per_side[2] = {&contacts->left, &contacts->right};
  auto ankle_track = [&](int s) {
    std::vector<glm::vec3> track(frames);
    for (uint32_t f = 0; f < frames; ++f) {
      ComputeGlobalPose(skeleton, motion.frame(f), positions, rotations);
      track[f] = positions[static_cast<uint32_t>(legs[s].ankle)];
    }
    return track;
  };
  double before = 0.0;
  uint32_t counted = 0;
  for (int s = 0; s < 2; ++s) {
    if (legs[s].hip >= 0) before += SlidingCm(ankle_track(s), *per_side[s], counted);
  }
  report.contact_frames = counted;
  report.sliding_before_cm = counted ? before / counted : 0.0;
  if (!lock_feet) {
    report.sliding_after_cm = report.sliding_before_cm;
    return Status::Ok();
  }
  for (int s = 0; s < 2; ++s) {
    const Leg& leg = legs[s];
    if (leg.hip < 0 || skeleton.channels(static_cast<uint32_t>(leg.hip)).rotation_count != 3 ||
        skeleton.channels(static_cast<uint32_t>(leg.knee)).rotation_count != 3) {
      continue;
    }
    const std::vector<glm::vec3> track = ankle_track(s);
    for (const ClipRange& r : per_side[s]->intervals) {
      glm::vec3 pin(0.0f);
      for (uint32_t f = r.first; f < r.end; ++f) pin += track[f];
      pin /= static_cast<float>(r.end - r.first);
      // Fully pinned inside the contact; eased over two frames on either side of it, so the
      // lock neither pops nor adds sliding to the contact frames themselves.
      constexpr uint32_t kEase = 2;
      const uint32_t from = r.first > kEase ? r.first - kEase : 0,
                     to = std::min(frames, r.end + kEase);
      for (uint32_t f = from; f < to; ++f) {
        std::span<float> frame = motion.frame(f);
        ComputeGlobalPose(skeleton, frame, positions, rotations);
        const uint32_t hip = static_cast<uint32_t>(leg.hip), knee = static_cast<uint32_t>(leg.knee),
                       ankle = static_cast<uint32_t>(leg.ankle);
        const uint32_t outside = f < r.first ? r.first - f : (f >= r.end ? f - r.end + 1 : 0);
        const float w = 1.0f - static_cast<float>(outside) / (kEase + 1);
        const glm::vec3 target = glm::mix(positions[ankle], pin, w);
        glm::quat hip_local = LocalRotation(skeleton, hip, frame),
                  knee_local = LocalRotation(skeleton, knee, frame);
        const glm::quat ankle_global = rotations[ankle];
        SolveTwoBone(positions[hip], positions[knee], positions[ankle], target, rotations[hip],
                     rotations[knee], hip_local, knee_local);
        SetLocalRotation(skeleton, hip, hip_local, frame);
        SetLocalRotation(skeleton, knee, knee_local, frame);
        // Keep the foot's global orientation: the ankle counter-rotates the shin's change.
        const int32_t hip_parent = skeleton.parent(hip);
        const glm::quat parent =
            hip_parent >= 0 ? rotations[static_cast<uint32_t>(hip_parent)] : glm::quat(1, 0, 0, 0);
        const glm::quat knee_global = parent * hip_local * knee_local;
        if (skeleton.channels(ankle).rotation_count == 3) {
          SetLocalRotation(skeleton, ankle, glm::inverse(knee_global) * ankle_global, frame);
        }
      }
    }
  }
  double after = 0.0;
  counted = 0;
  for (int s = 0; s < 2; ++s) {
    if (legs[s].hip >= 0) after += SlidingCm(ankle_track(s), *per_side[s], counted);
  }
  report.sliding_after_cm = counted ? after / counted : 0.0;
  return Status::Ok();
}

}  // namespace mogra
