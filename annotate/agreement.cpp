#include "annotate/agreement.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <tuple>

namespace mogra {
namespace {

constexpr uint32_t kUnlabelled = 0;

// Every symbol either track uses, in byte order, numbered from 1 (0 is unlabelled).
std::map<std::string, uint32_t> NumberSymbols(const std::vector<TakeTracks>& takes) {
  std::map<std::string, uint32_t> symbols;
  for (const TakeTracks& take : takes) {
    for (const auto* track : {&take.a, &take.b}) {
      for (const LabelledSpan& span : *track) symbols.emplace(span.symbol, 0);
    }
  }
  uint32_t next = 1;
  for (auto& [symbol, index] : symbols) index = next++;
  return symbols;
}

// Scratch buffers of one track in one take, kept across takes.
struct TrackFrames {
  std::vector<uint32_t> labels;   // category per frame
  std::vector<int32_t> coverage;  // clips covering each frame (difference array, then sums)
  std::vector<size_t> order;      // paint order of the clips
  std::vector<uint32_t> boundaries;
};

// Paints `spans` into `frames.labels` (proposed clips first, each group by first frame, so a later
// clip holds the frames it shares with an earlier one); returns the frames covered twice or more.
uint64_t Paint(const std::vector<LabelledSpan>& spans, uint32_t take_frames,
               const std::map<std::string, uint32_t>& symbols, TrackFrames& frames) {
  frames.labels.assign(take_frames, kUnlabelled);
  frames.coverage.assign(static_cast<size_t>(take_frames) + 1, 0);
  frames.boundaries.clear();
  frames.order.resize(spans.size());
  std::iota(frames.order.begin(), frames.order.end(), size_t{0});
  std::stable_sort(frames.order.begin(), frames.order.end(), [&](size_t x, size_t y) {
    return std::tie(spans[x].confirmed, spans[x].first) <
           std::tie(spans[y].confirmed, spans[y].first);
  });
  for (size_t index : frames.order) {
    const LabelledSpan& span = spans[index];
    const uint32_t first = std::min(span.first, take_frames);
    const uint32_t end = std::min(span.end, take_frames);
    if (first >= end) continue;
    const uint32_t category = symbols.at(span.symbol);
    std::fill(frames.labels.begin() + first, frames.labels.begin() + end, category);
    ++frames.coverage[first];
    --frames.coverage[end];
    for (uint32_t boundary : {first, end}) {
      if (boundary != 0 && boundary != take_frames) frames.boundaries.push_back(boundary);
    }
  }
  std::sort(frames.boundaries.begin(), frames.boundaries.end());
  frames.boundaries.erase(std::unique(frames.boundaries.begin(), frames.boundaries.end()),
                          frames.boundaries.end());
  uint64_t overlapping = 0;
  int32_t covering = 0;
  for (uint32_t frame = 0; frame < take_frames; ++frame) {
    covering += frames.coverage[frame];
    if (covering > 1) ++overlapping;
  }
  return overlapping;
}

// Matches a's boundaries to b's one to one, closest pairs first, within `tolerance`; appends the
// matched pairs' differences (b - a) and returns how many of a and of b were matched (equal).
size_t MatchBoundaries(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b,
                       uint32_t tolerance, std::vector<std::tuple<uint32_t, size_t, size_t>>& pairs,
                       std::vector<char>& used_a, std::vector<char>& used_b,
                       std::vector<int64_t>& differences) {
  pairs.clear();
  for (size_t i = 0; i < a.size(); ++i) {
    const uint32_t low = a[i] > tolerance ? a[i] - tolerance : 0;
    for (auto j = static_cast<size_t>(std::lower_bound(b.begin(), b.end(), low) - b.begin());
         j < b.size() && b[j] <= a[i] + tolerance; ++j) {
      const uint32_t distance = a[i] > b[j] ? a[i] - b[j] : b[j] - a[i];
      pairs.emplace_back(distance, i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  used_a.assign(a.size(), 0);
  used_b.assign(b.size(), 0);
  size_t matched = 0;
  for (const auto& [distance, i, j] : pairs) {
    if (used_a[i] || used_b[j]) continue;
    used_a[i] = used_b[j] = 1;
    differences.push_back(static_cast<int64_t>(b[j]) - static_cast<int64_t>(a[i]));
    ++matched;
  }
  return matched;
}

}  // namespace

Kappa CohensKappa(uint64_t frames, uint64_t agreed, uint64_t chance_products) {
  Kappa result;
  if (frames == 0) {
    result.undefined_reason = "no frames were compared";
    return result;
  }
  // long double holds these products exactly up to 2^64.
  const long double n = static_cast<long double>(frames);
  const long double square = n * n;
  const long double chance = static_cast<long double>(chance_products);
  result.observed = static_cast<double>(static_cast<long double>(agreed) / n);
  result.chance = static_cast<double>(chance / square);
  if (chance >= square) {
    result.undefined_reason =
        "both annotators gave every frame one and the same category, so chance alone agrees "
        "(p_e = 1)";
    return result;
  }
  result.kappa =
      static_cast<double>((n * static_cast<long double>(agreed) - chance) / (square - chance));
  return result;
}

AgreementReport ComputeAgreement(const std::vector<TakeTracks>& takes,
                                 const AgreementOptions& options) {
  AgreementReport report;
  report.takes = takes.size();
  report.boundaries.tolerance = options.boundary_tolerance;
  const std::map<std::string, uint32_t> symbols = NumberSymbols(takes);
  std::vector<std::string> names(symbols.size() + 1);
  for (const auto& [symbol, index] : symbols) names[index] = symbol;
  std::vector<uint64_t> frames_a(names.size(), 0), frames_b(names.size(), 0),
      frames_both(names.size(), 0);

  TrackFrames a, b;
  std::vector<std::tuple<uint32_t, size_t, size_t>> pairs;
  std::vector<char> used_a, used_b;
  std::vector<int64_t> differences;
  for (const TakeTracks& take : takes) {
    report.overlap_frames_a += Paint(take.a, take.frames, symbols, a);
    report.overlap_frames_b += Paint(take.b, take.frames, symbols, b);
    report.frames += take.frames;
    uint32_t run_first = 0;
    for (uint32_t frame = 0; frame <= take.frames; ++frame) {
      // A run of one disagreeing pair ends where the pair changes (or the take does).
      const bool at_end = frame == take.frames;
      if (frame > run_first && (at_end || a.labels[frame] != a.labels[run_first] ||
                                b.labels[frame] != b.labels[run_first])) {
        const uint32_t la = a.labels[run_first], lb = b.labels[run_first];
        if (la != lb) {
          report.disagreement_frames += frame - run_first;
          if (frame - run_first >= options.min_disagreement_frames) {
            report.disagreements.push_back(
                Disagreement{take.take_id, run_first, frame, names[la], names[lb]});
          } else {
            ++report.unlisted_disagreements;
          }
        }
        run_first = frame;
      }
      if (at_end) break;
      const uint32_t la = a.labels[frame], lb = b.labels[frame];
      ++frames_a[la];
      ++frames_b[lb];
      if (la == lb) {
        ++frames_both[la];
        ++report.agreed_frames;
      }
    }
    const size_t matched = MatchBoundaries(a.boundaries, b.boundaries, options.boundary_tolerance,
                                           pairs, used_a, used_b, differences);
    BoundaryAgreement& boundaries = report.boundaries;
    boundaries.boundaries_a += a.boundaries.size();
    boundaries.boundaries_b += b.boundaries.size();
    boundaries.matched += matched;
    boundaries.unmatched_a += a.boundaries.size() - matched;
    boundaries.unmatched_b += b.boundaries.size() - matched;
  }

  uint64_t chance = 0;
  for (size_t k = 0; k < names.size(); ++k) chance += frames_a[k] * frames_b[k];
  report.overall = CohensKappa(report.frames, report.agreed_frames, chance);
  const uint64_t n = report.frames;
  for (size_t k = 0; k < names.size(); ++k) {
    CategoryAgreement category;
    category.symbol = names[k];
    category.frames_a = frames_a[k];
    category.frames_b = frames_b[k];
    category.frames_both = frames_both[k];
    // "k" against "not k": agreed on k, plus agreed on not-k.
    const uint64_t agreed = frames_both[k] + (n - frames_a[k] - frames_b[k] + frames_both[k]);
    const uint64_t products = frames_a[k] * frames_b[k] + (n - frames_a[k]) * (n - frames_b[k]);
    category.kappa = CohensKappa(n, agreed, products);
    report.categories.push_back(std::move(category));
  }

  if (!differences.empty()) {
    std::vector<uint32_t> absolute(differences.size());
    int64_t signed_sum = 0;
    uint64_t absolute_sum = 0;
    for (size_t i = 0; i < differences.size(); ++i) {
      absolute[i] = static_cast<uint32_t>(differences[i] < 0 ? -differences[i] : differences[i]);
      signed_sum += differences[i];
      absolute_sum += absolute[i];
    }
    std::sort(absolute.begin(), absolute.end());
    const double count = static_cast<double>(absolute.size());
    report.boundaries.mean_frames = static_cast<double>(absolute_sum) / count;
    report.boundaries.mean_signed_frames = static_cast<double>(signed_sum) / count;
    // Nearest rank: the smallest value with at least 90% of the pairs at or below it.
    const size_t rank = (absolute.size() * 9 + 9) / 10;  // ceil(0.9 n)
    report.boundaries.p90_frames = absolute[rank - 1];
  }
  return report;
}

}  // namespace mogra
