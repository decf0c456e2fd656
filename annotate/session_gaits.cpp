#include "annotate/session_gaits.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/label_choice.h"

namespace mogra {
namespace {

constexpr float kAngleMargin = 30.0f;  // degrees from a direction boundary for full confidence
constexpr float kTinySpeed = 1e-4f;    // froude_speed floor, so that log() stays finite

// 0.5 on the threshold, rising linearly to 1 at `scale` away from it.
float Margin(float value, float threshold, float scale) {
  if (!(scale > 0.0f)) return 1.0f;
  return 0.5f + 0.5f * std::min(1.0f, std::abs(value - threshold) / scale);
}

float LogSpeed(const ClipMeasures& m) {
  return std::log(std::max(m.froude_speed, kTinySpeed));
}

float Median(std::vector<float> values) {
  if (values.empty()) return 0.0f;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (values.size() % 2 == 1) return *mid;
  return 0.5f * (*mid + *std::max_element(values.begin(), mid));
}

bool Moving(const ClipMeasures& m, const RuleOptions& o) {
  return m.froude_speed >= o.idle_froude_speed;
}
bool HasFlight(const ClipMeasures& m, const RuleOptions& o) {
  return m.stride_flight_fraction >= o.min_flight_fraction;
}

bool RunLike(const ClipMeasures& m, const SessionGaits& g, const RuleOptions& o) {
  return HasFlight(m, o) || LogSpeed(m) >= g.walk_run_log_threshold;
}

// A walk's name from its direction relative to the body and, with kCaptureZ, the heading of a
// forward walk; the confidence is the angle margin of the sector decisions taken.
std::pair<std::string, float> WalkSymbol(const ClipMeasures& m, const RuleOptions& o) {
  const float forward = o.forward_degrees;
  const auto sector_margin = [&](float degrees) {
    const float a = std::abs(degrees);
    return Margin(std::min(std::abs(a - forward), std::abs(a - (180.0f - forward))), 0.0f,
                  kAngleMargin);
  };
  const float body = std::abs(m.direction_degrees);
  float confidence = sector_margin(m.direction_degrees);
  if (body >= 180.0f - forward) return {"walk-back", confidence};
  if (body > forward) return {m.direction_degrees > 0 ? "walk-left" : "walk-right", confidence};
  if (o.reference == DirectionReference::kFacing) return {"walk", confidence};
  // A forward walk in the capture frame: along ±Z is a walk, towards ±X walk-left/right.
  confidence = std::min(confidence, sector_margin(m.heading_degrees));
  const float heading = std::abs(m.heading_degrees);
  if (heading <= forward || heading >= 180.0f - forward) return {"walk", confidence};
  return {m.heading_degrees > 0 ? "walk-left" : "walk-right", confidence};
}

// Confidence of a clip in a split group: 0.5 at the threshold, 1 at half the distance between
// the group means.
float SplitMargin(float log_speed, const TwoGroupSplit& split) {
  return Margin(log_speed, split.threshold, 0.5f * (split.high_mean - split.low_mean));
}

LabelProposal Decide(const ClipMeasures& m, const SessionGaits& g, const RuleOptions& o) {
  LabelProposal p;
  p.range = m.range;
  p.measures = m;
  const float idle_margin =
      Margin(m.froude_speed, o.idle_froude_speed, o.margin_fraction * o.idle_froude_speed);
  if (!Moving(m, o)) {
    p.symbol = "idle";
    p.confidence = idle_margin;
    return p;
  }
  const float log_speed = LogSpeed(m);
  // How sure walk-versus-run is, for a clip without flight: its distance to the threshold in
  // log speed, full at margin_fraction (25%) of the speed away.
  const float gait_margin =
      Margin(log_speed, g.walk_run_log_threshold, std::log1p(o.margin_fraction));
  if (!RunLike(m, g, o)) {
    auto [symbol, direction_confidence] = WalkSymbol(m, o);
    p.symbol = std::move(symbol);
    p.confidence = std::min({idle_margin, gait_margin, direction_confidence});
    return p;
  }
  const float run_margin = HasFlight(m, o) ? 1.0f : gait_margin;
  // One gait by a prior band: how far the group's median is from the band's edge.
  const auto band_margin = [&](float edge) {
    return std::min(run_margin,
                    Margin(g.run_log_median, std::log(edge), std::log1p(o.margin_fraction)));
  };
  switch (g.run_groups) {
    case RunGroups::kSplit:
      p.symbol = log_speed >= g.run_split.threshold ? "dash" : "run";
      p.confidence = std::min(run_margin, SplitMargin(log_speed, g.run_split));
      break;
    case RunGroups::kAllDash:
      p.symbol = "dash";
      p.confidence = band_margin(o.clear_dash_froude_speed);
      break;
    case RunGroups::kUndecided: {
      static const std::array<std::string, 2> kPair = {"run", "dash"};
      p.symbol = UndecidedLabel(kPair);
      p.confidence = o.undecided_confidence;
      break;
    }
    case RunGroups::kNone:  // not reached: this clip is run-like
    case RunGroups::kAllRun:
      p.symbol = "run";
      p.confidence = band_margin(o.clear_run_froude_speed);
      break;
  }
  p.confidence = std::min(p.confidence, idle_margin);
  return p;
}

}  // namespace

TwoGroupSplit SplitInTwo(std::span<const float> values) {
  TwoGroupSplit best;
  if (values.size() < 2) return best;
  std::vector<float> v(values.begin(), values.end());
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  // Prefix sums in double: Otsu's criterion for every cut in one pass.
  std::vector<double> sum(n + 1, 0.0), square(n + 1, 0.0);
  for (size_t i = 0; i < n; ++i) {
    sum[i + 1] = sum[i] + v[i];
    square[i + 1] = square[i] + static_cast<double>(v[i]) * v[i];
  }
  const auto variance_sum = [&](size_t a, size_t b) {  // n·variance of v[a, b)
    const double count = static_cast<double>(b - a), s = sum[b] - sum[a];
    return std::max(0.0, (square[b] - square[a]) - s * s / count);
  };
  double best_within = -1.0;
  size_t cut = 0;
  for (size_t k = 1; k < n; ++k) {
    if (v[k] == v[k - 1]) continue;  // a cut between equal values separates nothing
    const double within = variance_sum(0, k) + variance_sum(k, n);
    if (best_within < 0.0 || within < best_within) best_within = within, cut = k;
  }
  if (cut == 0) return best;  // every value equal
  const auto stats = [&](size_t a, size_t b, float& mean, float& spread) {
    const double count = static_cast<double>(b - a);
    mean = static_cast<float>((sum[b] - sum[a]) / count);
    spread = static_cast<float>(std::sqrt(variance_sum(a, b) / count));
  };
  stats(0, cut, best.low_mean, best.low_spread);
  stats(cut, n, best.high_mean, best.high_spread);
  best.low = cut;
  best.high = n - cut;
  best.threshold = 0.5f * (v[cut - 1] + v[cut]);
  best.gap = best.high_mean - best.low_mean;
  return best;
}

SessionGaits AnalyseSessionGaits(std::span<const ClipMeasures> clips, const RuleOptions& o) {
  SessionGaits g;
  for (const ClipMeasures& m : clips) g.moving += Moving(m, o);
  g.walk_run_log_threshold = std::log(o.run_froude_speed);
  std::vector<float> run_like;
  for (const ClipMeasures& m : clips) {
    if (Moving(m, o) && RunLike(m, g, o)) run_like.push_back(LogSpeed(m));
  }
  g.run_like = run_like.size();
  if (run_like.empty()) return g;
  g.run_log_median = Median(run_like);
  g.run_split = SplitInTwo(run_like);
  const size_t smaller = std::min(g.run_split.low, g.run_split.high);
  if (g.run_split.gap >= std::log(o.min_speed_ratio) && smaller >= o.min_group_clips &&
      static_cast<float>(smaller) >= o.min_group_fraction * static_cast<float>(run_like.size())) {
    g.run_groups = RunGroups::kSplit;
  } else if (g.run_log_median < std::log(o.clear_run_froude_speed)) {
    g.run_groups = RunGroups::kAllRun;
  } else if (g.run_log_median >= std::log(o.clear_dash_froude_speed)) {
    g.run_groups = RunGroups::kAllDash;
  } else {
    g.run_groups = RunGroups::kUndecided;
  }
  return g;
}

std::vector<LabelProposal> LabelSession(std::span<const ClipMeasures> clips,
                                        const RuleOptions& options) {
  const SessionGaits gaits = AnalyseSessionGaits(clips, options);
  std::vector<LabelProposal> proposals;
  proposals.reserve(clips.size());
  for (const ClipMeasures& m : clips) proposals.push_back(Decide(m, gaits, options));
  return proposals;
}

}  // namespace mogra
