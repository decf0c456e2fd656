#include "annotate/segment.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "core/pose_stream.h"

namespace mogra {
namespace {

struct Strike {
  uint32_t frame;
  Foot foot;
};

std::vector<Strike> StrikesOf(const Contacts& contacts) {
  std::vector<Strike> strikes;
  for (const ClipRange& c : contacts.left.intervals) {
    if (c.first > 0) strikes.push_back({c.first, Foot::kLeft});
  }
  for (const ClipRange& c : contacts.right.intervals) {
    if (c.first > 0) strikes.push_back({c.first, Foot::kRight});
  }
  std::sort(strikes.begin(), strikes.end(), [](const Strike& a, const Strike& b) {
    return a.frame != b.frame ? a.frame < b.frame : a.foot < b.foot;
  });
  return strikes;
}

uint32_t SecondsToFrames(double seconds, double frame_time) {
  return static_cast<uint32_t>(std::max(0.0, std::round(seconds / frame_time)));
}

// Centred moving average over frames f ± half (clipped at the ends).
std::vector<float> Smooth(const std::vector<float>& x, uint32_t half) {
  std::vector<double> prefix(x.size() + 1, 0.0);
  for (size_t i = 0; i < x.size(); ++i) prefix[i + 1] = prefix[i] + x[i];
  std::vector<float> out(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    const size_t a = i >= half ? i - half : 0, b = std::min(x.size(), i + half + 1);
    out[i] = static_cast<float>((prefix[b] - prefix[a]) / static_cast<double>(b - a));
  }
  return out;
}

float MaxOver(const std::vector<float>& s, size_t a, size_t b) {  // [a, b)
  return *std::max_element(s.begin() + static_cast<std::ptrdiff_t>(a),
                           s.begin() + static_cast<std::ptrdiff_t>(b));
}

// Local minima that are real pauses: at most `ratio` of the peak within `reach` on each side.
std::vector<uint32_t> ValleyCandidates(const std::vector<float>& s, uint32_t reach, float ratio) {
  std::vector<uint32_t> valleys;
  for (uint32_t f = 1; f + 1 < s.size(); ++f) {
    if (!(s[f] < s[f - 1] && s[f] <= s[f + 1])) continue;
    const float left = MaxOver(s, f >= reach ? f - reach : 0, f + 1);
    const float right = MaxOver(s, f, std::min<size_t>(s.size(), f + reach + 1));
    if (s[f] <= ratio * std::min(left, right)) valleys.push_back(f);
  }
  return valleys;
}

// Splits [first, end) at its slowest frame at least `min_len` from both ends until every piece
// is at most `max_len` long (max_len >= 2 min_len makes the search range non-empty).
void SplitLong(const std::vector<float>& s, ClipRange range, uint32_t min_len, uint32_t max_len,
               std::vector<uint32_t>* cuts) {
  while (range.frames() > max_len) {
    uint32_t best = range.first + min_len;
    for (uint32_t f = best; f <= range.end - min_len; ++f) {
      if (s[f] < s[best]) best = f;
    }
    cuts->push_back(best);
    // The left piece may still be long; the right piece is handled by the loop.
    SplitLong(s, {range.first, best}, min_len, max_len, cuts);
    range.first = best;
  }
}

}  // namespace

std::vector<HalfCycle> SegmentHalfCycles(const Contacts& contacts, double frame_time,
                                         const HalfCycleOptions& options) {
  std::vector<HalfCycle> cycles;
  if (!(frame_time > 0.0)) return cycles;
  const std::vector<Strike> strikes = StrikesOf(contacts);
  for (size_t i = 0; i + 1 < strikes.size(); ++i) {
    const Strike& a = strikes[i];
    const Strike& b = strikes[i + 1];
    if (a.foot == b.foot) continue;  // no alternation: a shuffle, not a half cycle
    const double seconds = (b.frame - a.frame) * frame_time;
    if (seconds < options.min_seconds || seconds > options.max_seconds) continue;
    cycles.push_back({{a.frame, b.frame}, a.foot});
  }
  return cycles;
}

std::vector<float> BodySpeed(const Take& take, const FootJoints& feet) {
  const uint32_t frames = take.motion.frame_count(), n = take.skeleton.joint_count();
  std::vector<float> speed(frames, 0.0f);
  if (frames < 2 || feet.pelvis < 0) return speed;
  const auto pelvis = static_cast<size_t>(feet.pelvis);
  std::vector<glm::vec3> previous(n);  // the previous frame, relative to the pelvis
  PoseStream stream(take.skeleton, take.motion);
  const double scale = 1.0 / (n * take.motion.frame_time());
  for (uint32_t first = 0; first < frames; first += stream.count()) {
    stream.Compute(first);
    for (uint32_t f = first; f < first + stream.count(); ++f) {
      const auto p = stream.positions(f);
      double sum = 0.0;
      for (uint32_t j = 0; j < n; ++j) {
        const glm::vec3 relative = p[j] - p[pelvis];
        if (f > 0) sum += glm::distance(relative, previous[j]);
        previous[j] = relative;
      }
      speed[f] = static_cast<float>(sum * scale);
    }
  }
  speed[0] = speed[1];
  return speed;
}

Result<std::vector<ClipRange>> SegmentSpeedSignal(const std::vector<float>& speed,
                                                  double frame_time,
                                                  const SpeedSegmentOptions& options) {
  if (!(frame_time > 0.0) || !(options.min_seconds > 0.0) ||
      !(options.max_seconds >= 2.0 * options.min_seconds) || !(options.smoothing_seconds >= 0.0)) {
    return MakeError(ErrorCode::kInvalidInput,
                     "speed segmenter: need frame time > 0, min > 0 and max >= 2 * min seconds");
  }
  const auto frames = static_cast<uint32_t>(speed.size());
  if (frames == 0) return std::vector<ClipRange>{};
  const uint32_t min_len = std::max<uint32_t>(1, SecondsToFrames(options.min_seconds, frame_time));
  const uint32_t max_len = std::max(2 * min_len, SecondsToFrames(options.max_seconds, frame_time));
  const std::vector<float> s =
      Smooth(speed, SecondsToFrames(options.smoothing_seconds / 2.0, frame_time));

  // The deepest pauses first; each accepted cut keeps min_len from the ends and the other cuts.
  std::vector<uint32_t> candidates = ValleyCandidates(s, min_len, options.valley_ratio);
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&](uint32_t a, uint32_t b) { return s[a] < s[b]; });
  std::vector<uint32_t> cuts;
  for (uint32_t c : candidates) {
    if (c < min_len || frames - c < min_len) continue;
    const bool clear = std::all_of(cuts.begin(), cuts.end(),
                                   [&](uint32_t k) { return (c > k ? c - k : k - c) >= min_len; });
    if (clear) cuts.push_back(c);
  }
  std::sort(cuts.begin(), cuts.end());
  std::vector<uint32_t> bounds = {0};
  bounds.insert(bounds.end(), cuts.begin(), cuts.end());
  bounds.push_back(frames);
  std::vector<uint32_t> extra;
  for (size_t i = 0; i + 1 < bounds.size(); ++i) {
    SplitLong(s, {bounds[i], bounds[i + 1]}, min_len, max_len, &extra);
  }
  bounds.insert(bounds.end(), extra.begin(), extra.end());
  std::sort(bounds.begin(), bounds.end());
  std::vector<ClipRange> clips;
  for (size_t i = 0; i + 1 < bounds.size(); ++i) clips.push_back({bounds[i], bounds[i + 1]});
  return clips;
}

std::vector<uint32_t> SpeedValleys(const std::vector<float>& speed, double frame_time,
                                   const SpeedSegmentOptions& options) {
  if (!(frame_time > 0.0) || speed.empty()) return {};
  const uint32_t reach = std::max<uint32_t>(1, SecondsToFrames(options.min_seconds, frame_time));
  return ValleyCandidates(
      Smooth(speed, SecondsToFrames(options.smoothing_seconds / 2.0, frame_time)), reach,
      options.valley_ratio);
}

Result<std::vector<ClipRange>> SegmentBySpeed(const Take& take, const FootJoints& feet,
                                              const SpeedSegmentOptions& options) {
  return SegmentSpeedSignal(BodySpeed(take, feet), take.motion.frame_time(), options);
}

}  // namespace mogra
