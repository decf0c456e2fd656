#include "body/contacts.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "core/pose_stream.h"

namespace mogra {
namespace {

// The points whose lowest one touches the floor: the foot joint, every joint below it and
// their end sites.
struct FootPoints {
  std::vector<uint32_t> joints;
  std::vector<uint32_t> sites;  // indices into skeleton.end_sites()
  size_t size() const { return joints.size() + sites.size(); }
};

FootPoints CollectFootPoints(const Skeleton& skeleton, int32_t foot) {
  FootPoints points;
  std::vector<uint8_t> below(skeleton.joint_count(), 0);
  below[static_cast<size_t>(foot)] = 1;
  points.joints.push_back(static_cast<uint32_t>(foot));
  // Parents come first, so one forward pass marks the whole subtree.
  for (uint32_t j = static_cast<uint32_t>(foot) + 1; j < skeleton.joint_count(); ++j) {
    if (skeleton.parent(j) >= 0 && below[static_cast<size_t>(skeleton.parent(j))]) {
      below[j] = 1;
      points.joints.push_back(j);
    }
  }
  const auto sites = skeleton.end_sites();
  for (uint32_t e = 0; e < sites.size(); ++e) {
    if (below[sites[e].parent]) points.sites.push_back(e);
  }
  return points;
}

// Copies the positions of `points` in the stream's current chunk into `track` (frames × points,
// frame-major).
void TrackPoints(const PoseStream& stream, const FootPoints& points,
                 std::vector<glm::vec3>* track) {
  const size_t p = points.size();
  for (uint32_t f = stream.first(); f < stream.first() + stream.count(); ++f) {
    glm::vec3* out = track->data() + static_cast<size_t>(f) * p;
    const auto positions = stream.positions(f);
    const auto sites = stream.end_sites(f);
    for (uint32_t j : points.joints) *out++ = positions[j];
    for (uint32_t e : points.sites) *out++ = sites[e];
  }
}

// Height and speed of the lowest point per frame from a frames × p track.
void SignalsOfTrack(const std::vector<glm::vec3>& track, size_t p, uint32_t frames,
                    uint32_t half_window, double frame_time, FootSignals* out) {
  out->height.assign(frames, 0.0f);
  out->speed.assign(frames, 0.0f);
  out->ground_position.assign(frames, glm::vec2(0.0f));
  for (uint32_t f = 0; f < frames; ++f) {
    const glm::vec3* row = track.data() + static_cast<size_t>(f) * p;
    size_t lowest = 0;
    for (size_t i = 1; i < p; ++i) {
      if (row[i].y < row[lowest].y) lowest = i;
    }
    out->height[f] = row[lowest].y;
    // The foot joint (row[0]), not the lowest point, which jumps from heel to toe as it rolls.
    out->ground_position[f] = glm::vec2(row[0].x, row[0].z);
    const uint32_t a = f >= half_window ? f - half_window : 0;
    const uint32_t b = std::min(frames - 1, f + half_window);
    if (b > a) {
      const glm::vec3 delta =
          track[static_cast<size_t>(b) * p + lowest] - track[static_cast<size_t>(a) * p + lowest];
      out->speed[f] = static_cast<float>(glm::length(delta) / ((b - a) * frame_time));
    }
  }
}

Status CheckOptions(const ContactOptions& o, double frame_time) {
  const auto fail = [](const std::string& what) {
    return Status(MakeError(ErrorCode::kInvalidInput, "contact options: " + what));
  };
  if (!(frame_time > 0.0)) return fail("frame time must be positive");
  if (!(o.enter_height <= o.exit_height)) return fail("exit_height must be >= enter_height");
  if (!(o.enter_speed >= 0.0f && o.enter_speed <= o.exit_speed)) {
    return fail("need 0 <= enter_speed <= exit_speed");
  }
  if (!(o.ground_quantile >= 0.0f && o.ground_quantile <= 1.0f)) {
    return fail("ground_quantile must be in [0, 1]");
  }
  if (!(o.min_contact_seconds >= 0.0 && o.max_gap_seconds >= 0.0 && o.speed_window_seconds >= 0.0 &&
        o.ground_window_seconds >= 0.0 && o.pivot_gap_seconds >= 0.0)) {
    return fail("durations must be >= 0");
  }
  return Status::Ok();
}

// The ground under the feet at each frame: the lowest point of either foot over frames
// f ± window, but never below a low quantile of that point over the whole take. The window
// follows floors that are not level in the capture volume (131_01 drifts by 8 cm from one end to
// the other); the quantile floor keeps a glitch or a foot sliding on its side (the 131_01
// lunge) from dragging the ground down for the whole take.
std::vector<float> EstimateGround(const FootSignals& left, const FootSignals& right,
                                  uint32_t half_window, float quantile) {
  const size_t frames = left.height.size();
  std::vector<float> lowest(frames);
  for (size_t f = 0; f < frames; ++f) lowest[f] = std::min(left.height[f], right.height[f]);
  if (lowest.empty()) return lowest;
  std::vector<float> sorted = lowest;
  const size_t k = std::min(frames - 1, static_cast<size_t>(quantile * static_cast<float>(frames)));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end());
  const float floor = sorted[k];
  // Sliding minimum with a monotonic deque of frame indices; each index enters once.
  std::vector<float> ground(frames);
  std::vector<size_t> deque(frames);
  size_t head = 0, tail = 0, next = 0;
  for (size_t f = 0; f < frames; ++f) {
    for (; next < frames && next <= f + half_window; ++next) {
      while (tail > head && lowest[deque[tail - 1]] >= lowest[next]) --tail;
      deque[tail++] = next;
    }
    while (deque[head] + half_window < f) ++head;
    ground[f] = std::max(floor, lowest[deque[head]]);
  }
  return ground;
}

// Sets `flags` in [first, end) to `value`.
void Fill(std::vector<uint8_t>* flags, ClipRange range, uint8_t value) {
  std::fill(flags->begin() + range.first, flags->begin() + range.end, value);
}

FootContacts DetectFoot(const FootSignals& s, const std::vector<float>& ground, double frame_time,
                        const ContactOptions& o) {
  FootContacts out;
  const size_t frames = s.height.size();
  out.in_contact.assign(frames, 0);
  bool planted = false;
  for (size_t f = 0; f < frames; ++f) {
    const float h = s.height[f] - ground[f], v = s.speed[f];
    planted = planted ? (h <= o.exit_height && v <= o.exit_speed)
                      : (h <= o.enter_height && v <= o.enter_speed);
    out.in_contact[f] = planted ? 1 : 0;
  }
  // A small tolerance so that "0.04 s" means 0.04 s at 25 fps despite rounding of frame times.
  constexpr double kSlack = 1e-6;
  const std::vector<ClipRange> runs = RunsOf(out.in_contact);
  for (size_t i = 1; i < runs.size(); ++i) {
    const ClipRange gap{runs[i - 1].end, runs[i].first};
    const double seconds = gap.frames() * frame_time;
    const bool in_place = glm::distance(s.ground_position[gap.first - 1],
                                        s.ground_position[gap.end]) < o.min_step_distance;
    if (seconds <= o.max_gap_seconds + kSlack ||
        (in_place && seconds <= o.pivot_gap_seconds + kSlack)) {
      Fill(&out.in_contact, gap, 1);
    }
  }
  for (const ClipRange& run : RunsOf(out.in_contact)) {
    if (run.frames() * frame_time < o.min_contact_seconds - kSlack) Fill(&out.in_contact, run, 0);
  }
  out.intervals = RunsOf(out.in_contact);
  return out;
}

}  // namespace

std::vector<ClipRange> RunsOf(const std::vector<uint8_t>& flags) {
  std::vector<ClipRange> runs;
  for (uint32_t f = 0; f < flags.size(); ++f) {
    if (!flags[f]) continue;
    if (runs.empty() || runs.back().end != f) runs.push_back({f, f});
    runs.back().end = f + 1;
  }
  return runs;
}

Status ComputeFootSignals(const Take& take, const FootJoints& feet, const ContactOptions& options,
                          FootSignals* left, FootSignals* right) {
  const Skeleton& skeleton = take.skeleton;
  const uint32_t frames = take.motion.frame_count();
  const double frame_time = take.motion.frame_time();
  MOGRA_TRY(CheckOptions(options, frame_time));
  const auto valid = [&](int32_t j) {
    return j >= 0 && static_cast<uint32_t>(j) < skeleton.joint_count();
  };
  if (!valid(feet.left.foot) || !valid(feet.right.foot)) {
    return MakeError(ErrorCode::kInvalidInput, "foot joints do not belong to the skeleton");
  }
  const FootPoints lp = CollectFootPoints(skeleton, feet.left.foot);
  const FootPoints rp = CollectFootPoints(skeleton, feet.right.foot);
  std::vector<glm::vec3> left_track(static_cast<size_t>(frames) * lp.size());
  std::vector<glm::vec3> right_track(static_cast<size_t>(frames) * rp.size());
  PoseStream stream(skeleton, take.motion);
  for (uint32_t first = 0; first < frames; first += stream.count()) {
    stream.Compute(first);
    TrackPoints(stream, lp, &left_track);
    TrackPoints(stream, rp, &right_track);
  }
  const uint32_t half_window = std::max<uint32_t>(
      1, static_cast<uint32_t>(std::lround(options.speed_window_seconds / 2.0 / frame_time)));
  SignalsOfTrack(left_track, lp.size(), frames, half_window, frame_time, left);
  SignalsOfTrack(right_track, rp.size(), frames, half_window, frame_time, right);
  return Status::Ok();
}

Result<Contacts> DetectContactsFromSignals(const FootSignals& left, const FootSignals& right,
                                           double frame_time, const ContactOptions& options) {
  MOGRA_TRY(CheckOptions(options, frame_time));
  const auto consistent = [](const FootSignals& s) {
    return s.speed.size() == s.height.size() && s.ground_position.size() == s.height.size();
  };
  if (left.height.size() != right.height.size() || !consistent(left) || !consistent(right)) {
    return MakeError(ErrorCode::kInvalidInput, "foot signals differ in length");
  }
  Contacts contacts;
  const uint32_t half_window =
      static_cast<uint32_t>(std::lround(options.ground_window_seconds / 2.0 / frame_time));
  contacts.ground = EstimateGround(left, right, half_window, options.ground_quantile);
  contacts.left = DetectFoot(left, contacts.ground, frame_time, options);
  contacts.right = DetectFoot(right, contacts.ground, frame_time, options);
  return contacts;
}

Result<Contacts> DetectContacts(const Take& take, const FootJoints& feet,
                                const ContactOptions& options) {
  FootSignals left, right;
  MOGRA_TRY(ComputeFootSignals(take, feet, options, &left, &right));
  return DetectContactsFromSignals(left, right, take.motion.frame_time(), options);
}

}  // namespace mogra
