#include "annotate/example_search.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include "body/body_joints.h"

namespace mogra {
namespace {

Error Invalid(std::string message) {
  return MakeError(ErrorCode::kInvalidInput, std::move(message));
}

uint32_t OverlapFrames(ClipRange a, ClipRange b) {
  const uint32_t first = std::max(a.first, b.first), end = std::min(a.end, b.end);
  return end > first ? end - first : 0;
}

bool OverlapsTooMuch(ClipRange a, ClipRange b, float max_overlap) {
  const uint32_t shorter = std::min(a.frames(), b.frames());
  return static_cast<float>(OverlapFrames(a, b)) > max_overlap * static_cast<float>(shorter);
}

// The cue nearest to `frame` in a sorted list, at most `radius` away; `frame` itself when none.
// Returns the distance through `distance` (UINT32_MAX when none).
uint32_t NearestCue(const std::vector<uint32_t>& cues, uint32_t frame, uint32_t radius,
                    uint32_t* distance) {
  *distance = UINT32_MAX;
  uint32_t best = frame;
  const auto it = std::lower_bound(cues.begin(), cues.end(), frame);
  const auto consider = [&](uint32_t cue) {
    const uint32_t d = cue > frame ? cue - frame : frame - cue;
    if (d <= radius && d < *distance) {
      *distance = d;
      best = cue;
    }
  };
  if (it != cues.end()) consider(*it);
  if (it != cues.begin()) consider(*(it - 1));
  return best;
}

uint32_t RefineBoundary(const BoundaryCues& cues, uint32_t frame, uint32_t radius) {
  uint32_t contact_distance = 0, speed_distance = 0;
  const uint32_t contact = NearestCue(cues.contact_changes, frame, radius, &contact_distance);
  const uint32_t speed = NearestCue(cues.speed_minima, frame, radius, &speed_distance);
  if (contact_distance == UINT32_MAX && speed_distance == UINT32_MAX) return frame;
  return contact_distance <= speed_distance ? contact : speed;
}

void SortUnique(std::vector<uint32_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

// Query rows of one example: its track rows at half rate, first and last row included.
void AppendQuery(const FeatureTrack& track, uint32_t first_row, uint32_t last_row,
                 std::vector<float>& out, uint32_t* rows) {
  const uint32_t span = last_row - first_row;
  const uint32_t count = span / 2 + 1 + (span % 2);  // every other row, and the last
  for (uint32_t i = 0; i < count; ++i) {
    const uint32_t r = std::min(first_row + 2 * i, last_row);
    const auto row = track.row(r);
    out.insert(out.end(), row.begin(), row.end());
  }
  *rows = count;
}

}  // namespace

// The query of example q performed with the other side: left and right feet and hands swapped,
// every lateral component and the turn rate negated (motion_features.h's layout).
void ExampleMatcher::AppendMirrored(ExampleMatcher& matcher, size_t q) {
  constexpr uint32_t kPositions = 0, kVelocities = 15, kPelvisLateral = 30, kTurn = 34;
  matcher.query_offset_.push_back(matcher.queries_.size());
  matcher.query_rows_.push_back(matcher.query_rows_[q]);
  matcher.query_example_.push_back(static_cast<uint32_t>(q));
  for (uint32_t r = 0; r < matcher.query_rows_[q]; ++r) {
    const size_t from = matcher.query_offset_[q] + size_t{r} * kMotionFeatureDimension;
    std::array<float, kMotionFeatureDimension> row{};
    std::copy_n(matcher.queries_.begin() + static_cast<std::ptrdiff_t>(from),
                kMotionFeatureDimension, row.begin());
    for (uint32_t block : {kPositions, kVelocities}) {
      for (uint32_t pair : {0u, 6u}) {  // the feet, then the hands
        for (uint32_t c = 0; c < 3; ++c)
          std::swap(row[block + pair + c], row[block + pair + 3 + c]);
      }
      for (uint32_t joint = 0; joint < 5; ++joint) row[block + 3 * joint] = -row[block + 3 * joint];
    }
    row[kPelvisLateral] = -row[kPelvisLateral];
    row[kTurn] = -row[kTurn];
    matcher.queries_.insert(matcher.queries_.end(), row.begin(), row.end());
  }
}

BoundaryCues ComputeBoundaryCues(const Contacts& contacts, const std::vector<float>& body_speed,
                                 double frame_time, const SpeedSegmentOptions& valleys) {
  BoundaryCues cues;
  for (const FootContacts* foot : {&contacts.left, &contacts.right}) {
    for (const ClipRange& interval : foot->intervals) {
      if (interval.first > 0) cues.contact_changes.push_back(interval.first);
      if (interval.end < foot->in_contact.size()) cues.contact_changes.push_back(interval.end);
    }
  }
  SortUnique(cues.contact_changes);
  cues.speed_minima = SpeedValleys(body_speed, frame_time, valleys);
  SortUnique(cues.speed_minima);
  return cues;
}

ClipRange RefineBoundaries(ClipRange range, const BoundaryCues& cues, uint32_t radius,
                           uint32_t min_frames, uint32_t take_frames) {
  ClipRange refined{RefineBoundary(cues, range.first, radius),
                    RefineBoundary(cues, range.end, radius)};
  refined.end = std::min(refined.end, take_frames);
  if (refined.end <= refined.first || refined.frames() < std::max(1u, min_frames)) return range;
  return refined;
}

std::vector<size_t> SuppressNonMaxima(std::span<const ScoredRange> segments, float max_overlap) {
  std::vector<size_t> order(segments.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return segments[a].score > segments[b].score; });
  std::vector<size_t> kept;
  for (size_t i : order) {
    const bool clear = std::none_of(kept.begin(), kept.end(), [&](size_t k) {
      return OverlapsTooMuch(segments[i].range, segments[k].range, max_overlap);
    });
    if (clear) kept.push_back(i);
  }
  return kept;
}

Result<ExampleMatcher> ExampleMatcher::Build(std::span<const ExampleClip> examples,
                                             const ExampleSearchOptions& options) {
  if (examples.empty()) return Invalid("segmentation by example needs at least one example clip");
  if (!(options.min_confidence >= 0.0f && options.min_confidence < 1.0f) ||
      !(options.single_reference > 0.0f) ||
      !(options.max_overlap >= 0.0f && options.max_overlap <= 1.0f) ||
      !(options.refine_seconds >= 0.0) || options.min_example_rows < 2 ||
      !(options.max_still_ratio > 0.0f) || options.dtw.max_step < 1) {
    return Invalid(
        "example search: need min_confidence in [0, 1), single_reference > 0, max_overlap in "
        "[0, 1], max_still_ratio > 0, refine_seconds >= 0, min_example_rows >= 2 and "
        "max_step >= 1");
  }
  ExampleMatcher matcher;
  matcher.options_ = options;
  for (size_t i = 0; i < examples.size(); ++i) {
    const ExampleClip& example = examples[i];
    const std::string where = "example " + std::to_string(i + 1);
    if (example.symbol.empty()) return Invalid(where + ": the symbol is empty");
    if (example.track == nullptr || example.track->rows() == 0)
      return Invalid(where + ": no feature track");
    const FeatureTrack& track = *example.track;
    const ClipRange range = example.range;
    if (!(range.first < range.end && range.end <= track.take_frames)) {
      return Invalid(where + " (" + example.symbol + "): frames [" + std::to_string(range.first) +
                     ", " + std::to_string(range.end) + ") are empty or outside its take's " +
                     std::to_string(track.take_frames) + " frames");
    }
    const uint32_t first_row = track.RowOf(range.first);
    const uint32_t last_row = std::max(first_row, track.RowOf(range.end - 1));
    if (last_row - first_row + 1 < options.min_example_rows) {
      return Invalid(where + " (" + example.symbol + "): expected at least " +
                     std::to_string(options.min_example_rows) + " feature rows (" +
                     std::to_string(options.min_example_rows * track.stride) + " frames), found " +
                     std::to_string(range.frames()) + " frames");
    }
    auto it = std::find(matcher.symbols_.begin(), matcher.symbols_.end(), example.symbol);
    matcher.example_symbol_.push_back(static_cast<uint32_t>(it - matcher.symbols_.begin()));
    if (it == matcher.symbols_.end()) matcher.symbols_.push_back(example.symbol);
    matcher.query_offset_.push_back(matcher.queries_.size());
    uint32_t rows = 0;
    AppendQuery(track, first_row, last_row, matcher.queries_, &rows);
    matcher.query_rows_.push_back(rows);
  }

  const size_t own_queries = matcher.query_offset_.size();
  for (size_t q = 0; q < own_queries; ++q)
    matcher.query_example_.push_back(static_cast<uint32_t>(q));
  if (options.mirror) {
    for (size_t q = 0; q < own_queries; ++q) AppendMirrored(matcher, q);
  }
  // Every example found within every other one (the best match ending anywhere inside the
  // other's rows): the references are the mean over pairs of one symbol.
  const size_t count = examples.size();
  matcher.pair_cost_.assign(count * count, std::numeric_limits<float>::infinity());
  DtwWorkspace workspace;
  std::vector<float> cost;
  std::vector<uint32_t> start;
  for (size_t a = 0; a < count; ++a) {
    for (size_t b = 0; b < count; ++b) {
      if (a == b) continue;
      const FeatureTrack& track = *examples[b].track;
      const uint32_t first_row = track.RowOf(examples[b].range.first);
      const uint32_t end_row = std::max(first_row + 1, track.RowOf(examples[b].range.end - 1) + 1);
      const auto target = std::span(track.values)
                              .subspan(size_t{first_row} * kMotionFeatureDimension,
                                       size_t{end_row - first_row} * kMotionFeatureDimension);
      cost.resize(end_row - first_row);
      start.resize(end_row - first_row);
      SubsequenceDtw(matcher.Query(a), target, kMotionFeatureDimension, options.dtw, workspace,
                     cost, start);
      matcher.pair_cost_[a * count + b] = *std::min_element(cost.begin(), cost.end());
    }
  }
  const size_t symbols = matcher.symbols_.size();
  std::vector<double> sum(symbols, 0.0);
  std::vector<size_t> pairs(symbols, 0);
  for (size_t a = 0; a < count; ++a) {
    for (size_t b = 0; b < count; ++b) {
      const uint32_t s = matcher.example_symbol_[a];
      const float c = matcher.pair_cost_[a * count + b];
      if (a == b || matcher.example_symbol_[b] != s || !std::isfinite(c)) continue;
      sum[s] += c;
      ++pairs[s];
    }
  }
  for (size_t s = 0; s < symbols; ++s) {
    const bool measured = pairs[s] > 0 && sum[s] > 0.0;
    matcher.measured_.push_back(measured);
    matcher.references_.push_back(measured ? static_cast<float>(sum[s] / pairs[s])
                                           : options.single_reference);
  }
  return matcher;
}

std::span<const float> ExampleMatcher::Query(size_t query) const {
  return std::span(queries_).subspan(query_offset_[query],
                                     size_t{query_rows_[query]} * kMotionFeatureDimension);
}

Result<std::vector<ExampleProposal>> ExampleMatcher::Search(const FeatureTrack& target,
                                                            const BoundaryCues& cues,
                                                            std::span<const ClipRange> exclude,
                                                            ExampleSearchWorkspace& ws) const {
  std::vector<ExampleProposal> proposals;
  const uint32_t n = target.rows();
  if (n == 0) return proposals;
  ws.cost.resize(n);
  ws.start.resize(n);
  ws.candidates.clear();
  ws.candidate_example.clear();
  ws.candidate_cost.clear();
  // Prefix sums of the rows and of their squared norms: the spread of any stretch of rows about
  // its own mean (the cost of explaining it by a body that holds one pose) in O(dimension).
  std::vector<double>& prefix = ws.prefix;
  std::vector<double>& prefix2 = ws.prefix_squared;
  prefix.assign(size_t{n + 1} * kMotionFeatureDimension, 0.0);
  prefix2.assign(n + 1, 0.0);
  for (uint32_t r = 0; r < n; ++r) {
    double norm = 0.0;
    for (uint32_t d = 0; d < kMotionFeatureDimension; ++d) {
      const double x = target.values[size_t{r} * kMotionFeatureDimension + d];
      prefix[size_t{r + 1} * kMotionFeatureDimension + d] =
          prefix[size_t{r} * kMotionFeatureDimension + d] + x;
      norm += x * x;
    }
    prefix2[r + 1] = prefix2[r] + norm;
  }
  const auto spread = [&](uint32_t a, uint32_t b) {  // rows [a, b]
    const double count = b - a + 1;
    double mean2 = 0.0;
    for (uint32_t d = 0; d < kMotionFeatureDimension; ++d) {
      const double m = (prefix[size_t{b + 1} * kMotionFeatureDimension + d] -
                        prefix[size_t{a} * kMotionFeatureDimension + d]) /
                       count;
      mean2 += m * m;
    }
    return static_cast<float>(
        std::sqrt(std::max(0.0, (prefix2[b + 1] - prefix2[a]) / count - mean2)));
  };
  const auto to_frames = [&](uint32_t first_row, uint32_t last_row) {
    return ClipRange{target.FrameOf(first_row),
                     std::min(target.take_frames, target.FrameOf(last_row) + target.stride)};
  };
  for (size_t q = 0; q < query_offset_.size(); ++q) {
    const uint32_t e = query_example_[q];
    SubsequenceDtw(Query(q), target.values, kMotionFeatureDimension, options_.dtw, ws.dtw, ws.cost,
                   ws.start);
    const float reference = references_[example_symbol_[e]];
    // A candidate per local minimum of the cost profile within half the example's length.
    const uint32_t reach = std::max<uint32_t>(1, query_rows_[q] / 2);
    for (uint32_t j = 0; j < n; ++j) {
      const float c = ws.cost[j];
      if (!std::isfinite(c)) continue;
      const float ratio = c / reference;
      const float confidence = std::exp(-0.5f * ratio * ratio);
      if (confidence < options_.min_confidence) continue;
      bool minimum = true;
      for (uint32_t k = j > reach ? j - reach : 0; k < std::min(n, j + reach + 1) && minimum; ++k) {
        minimum = !(ws.cost[k] < c || (ws.cost[k] == c && k < j));
      }
      if (!minimum) continue;
      const ClipRange range = to_frames(ws.start[j], j);
      const bool excluded = std::any_of(exclude.begin(), exclude.end(), [&](ClipRange x) {
        return x.end > x.first && OverlapsTooMuch(range, x, options_.max_overlap);
      });
      if (excluded) continue;
      // A stretch the example explains no better than a body holding one pose would is not a
      // performance of it (a standing start matched by a slow bow).
      if (c > options_.max_still_ratio * spread(ws.start[j], j)) continue;
      ws.candidates.push_back({range, -c});
      ws.candidate_example.push_back(e);
      ws.candidate_cost.push_back(c);
    }
  }
  const std::vector<size_t> kept = SuppressNonMaxima(ws.candidates, options_.max_overlap);
  const auto radius_limit =
      static_cast<uint32_t>(std::lround(options_.refine_seconds / target.frame_time));
  const uint32_t min_frames = options_.min_example_rows * target.stride / 2;
  proposals.reserve(kept.size());
  for (size_t i : kept) {
    const ScoredRange& candidate = ws.candidates[i];
    const uint32_t e = ws.candidate_example[i];
    ExampleProposal proposal;
    proposal.matched = candidate.range;
    proposal.range = RefineBoundaries(candidate.range, cues,
                                      std::min(radius_limit, candidate.range.frames() / 4),
                                      min_frames, target.take_frames);
    proposal.symbol = symbols_[example_symbol_[e]];
    const float ratio = ws.candidate_cost[i] / references_[example_symbol_[e]];
    proposal.confidence = std::exp(-0.5f * ratio * ratio);
    proposal.cost = ws.candidate_cost[i];
    proposal.example = e;
    proposals.push_back(std::move(proposal));
  }
  std::sort(proposals.begin(), proposals.end(),
            [](const ExampleProposal& a, const ExampleProposal& b) {
              return a.range.first < b.range.first;
            });
  // Refinement may have pushed neighbours into each other: they meet halfway.
  for (size_t i = 1; i < proposals.size(); ++i) {
    ClipRange& left = proposals[i - 1].range;
    ClipRange& right = proposals[i].range;
    if (left.end > right.first && right.first > left.first && left.end < right.end) {
      const uint32_t middle = (left.end + right.first) / 2;
      left.end = std::max(middle, left.first + 1);
      right.first = std::min(left.end, right.end - 1);
    }
  }
  return proposals;
}

std::vector<ExampleMatcher::BestMatch> ExampleMatcher::BestMatches(
    const FeatureTrack& target, ExampleSearchWorkspace& ws) const {
  std::vector<BestMatch> best(example_symbol_.size(), {std::numeric_limits<float>::infinity(), {}});
  const uint32_t n = target.rows();
  if (n == 0) return best;
  ws.cost.resize(n);
  ws.start.resize(n);
  for (size_t q = 0; q < query_offset_.size(); ++q) {
    SubsequenceDtw(Query(q), target.values, kMotionFeatureDimension, options_.dtw, ws.dtw, ws.cost,
                   ws.start);
    BestMatch& b = best[query_example_[q]];
    for (uint32_t j = 0; j < n; ++j) {
      if (ws.cost[j] < b.cost) {
        b.cost = ws.cost[j];
        b.range = {target.FrameOf(ws.start[j]),
                   std::min(target.take_frames, target.FrameOf(j) + target.stride)};
      }
    }
  }
  return best;
}

std::vector<float> ExampleMatcher::SpanCosts(const FeatureTrack& target, ClipRange range,
                                             ExampleSearchWorkspace& ws) const {
  std::vector<float> costs(example_symbol_.size(), std::numeric_limits<float>::infinity());
  if (target.rows() == 0 || range.end <= range.first) return costs;
  const uint32_t first = target.RowOf(range.first);
  const uint32_t end = std::max(first + 1, target.RowOf(range.end - 1) + 1);
  const auto rows = std::span(target.values)
                        .subspan(size_t{first} * kMotionFeatureDimension,
                                 size_t{end - first} * kMotionFeatureDimension);
  SubsequenceDtwOptions anchored = options_.dtw;
  anchored.anchored_start = true;
  ws.cost.resize(end - first);
  ws.start.resize(end - first);
  for (size_t q = 0; q < query_offset_.size(); ++q) {
    SubsequenceDtw(Query(q), rows, kMotionFeatureDimension, anchored, ws.dtw, ws.cost, ws.start);
    float& c = costs[query_example_[q]];
    c = std::min(c, ws.cost[end - first - 1]);
  }
  return costs;
}

Result<ExampleSearchTake> PrepareExampleSearch(const Take& take,
                                               const MotionFeatureOptions& features,
                                               const SpeedSegmentOptions& valleys) {
  auto body = FindBodyJoints(take.skeleton);
  if (!body) return body.error();
  auto track = ComputeFeatureTrack(take, *body, features);
  if (!track) return track.error();
  auto contacts = DetectContacts(take, body->feet);
  if (!contacts) return contacts.error();
  ExampleSearchTake out;
  out.cues = ComputeBoundaryCues(*contacts, BodySpeed(take, body->feet), take.motion.frame_time(),
                                 valleys);
  out.track = std::move(*track);
  return out;
}

}  // namespace mogra
