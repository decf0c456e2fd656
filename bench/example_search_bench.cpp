// mogra_bench_examples: segmentation by example (issue 15, point 1) on the shared corpus.
//
// Bandai Namco dataset 1, leave one style out. The four gesture contents captured in all 15
// styles (bow, bye, byebye, guide) are the symbols. For each held-out style, `--examples` clips
// of each symbol from other styles (the next styles in name order after the held-out one) are
// the examples; the targets are every take of the held-out style: its four gestures, its other
// non-locomotion takes (respond, call, punch, kick, slash, dance-short, where it has them) and,
// unless --no-distractors, its six locomotion takes. All four symbols are searched at once
// (ExampleMatcher over every example), as a person would after marking a few clips of each.
//
// Ground truth. A Bandai take holds one performance of its content (the dataset's label,
// `content_label.txt`); the frames it spans are not labelled. They are taken here as the
// take's activity span: the first to the last frame where the whole-body speed relative to the
// pelvis (BodySpeed, smoothed over 0.2 s) exceeds rest + 15% of (peak − rest), where rest is
// its 10th percentile over the take and peak its maximum: the performer stands still before
// and after each gesture. `--truth` prints every span with its speeds for review. A different
// rule (its own threshold, no DTW, no cues) from what the matcher does, so the matcher's
// boundaries are not the ground truth's by construction.
//
// CMU basketball: the dribbles of examples/basketball_library.csv (06_03: six forward dribbles,
// 06_14: two crossover / in-place dribbles), cut by hand from the right hand's down-up cycles
// when the curated library was built (docs/library.md). Two folds: the first `--examples`
// dribbles of 06_03 find the rest of 06_03 and 06_14's; 06_14's two find 06_03's six. Targets:
// every CMU basketball take (102_08 run, 102_09 calibration, 102_14 offensive move, 102_27
// defensive shuffle are distractors); the examples' own frames are excluded.
//
// Metrics: a proposal is a true positive when its symbol is the ground truth's and their IoU is
// >= 0.5 (each ground-truth segment matched once, most confident proposal first); precision,
// recall and F1 per symbol and overall; boundary error = mean |Δfirst| and |Δend| in frames of
// the take (30 fps Bandai, 120 fps CMU) over true positives, after refinement and before.
//
// Exit codes: 0 measured, 1 error, 2 bad usage, 77 the corpus is missing (CTest: skipped).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "annotate/example_search.h"
#include "annotate/segment.h"
#include "bench/bandai_corpus.h"
#include "bench/bench_support.h"
#include "body/body_joints.h"
#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"

namespace mogra::bench {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kSymbols = {"bow", "bye", "byebye", "guide"};
const std::vector<std::string> kOtherGestures = {"respond", "call",  "punch",
                                                 "kick",    "slash", "dance-short"};

struct Options {
  std::string samples;
  uint32_t examples = 3;
  bool distractors = true;
  bool truth = false;
  bool cmu = true;
  bool closed = false;  // targets: only the takes of the four symbols
  bool costs = false;   // print every gesture take's best cost per symbol
  size_t styles = 0;    // 0: all
  ExampleSearchOptions search;
  MotionFeatureOptions features;
};

struct Segment {
  ClipRange range;
  std::string symbol;
};

struct TakeData {
  std::string stem, content, style;
  Take take;
  ExampleSearchTake search;
  std::vector<Segment> truth;
  float rest_speed = 0.0f, peak_speed = 0.0f;
};

bool Contains(const std::vector<std::string>& list, const std::string& s) {
  return std::find(list.begin(), list.end(), s) != list.end();
}

Result<TakeData> LoadTake(const fs::path& file, const MotionFeatureOptions& features) {
  auto take = ReadTakeFile(file);
  if (!take) return take.error();
  TakeData data;
  data.stem = file.stem().string();
  data.take = std::move(*take);
  auto search = PrepareExampleSearch(data.take, features);
  if (!search) return MakeError(search.error().code, file.string() + ": " + search.error().message);
  data.search = std::move(*search);
  return data;
}

// The activity span (file comment): one ground-truth segment.
Status ActivitySpan(TakeData& data) {
  auto span = FindActivitySpan(data.take, data.stem);
  if (!span) return span.error();
  data.rest_speed = span->rest_speed;
  data.peak_speed = span->peak_speed;
  data.truth.push_back({span->range, data.content});
  return Status::Ok();
}

struct Counts {
  size_t tp = 0, fp = 0, fn = 0;
  double first_error = 0.0, end_error = 0.0;  // sums over true positives, frames
  double raw_first_error = 0.0, raw_end_error = 0.0;
  void operator+=(const Counts& o) {
    tp += o.tp;
    fp += o.fp;
    fn += o.fn;
    first_error += o.first_error;
    end_error += o.end_error;
    raw_first_error += o.raw_first_error;
    raw_end_error += o.raw_end_error;
  }
  double Precision() const { return tp + fp ? double(tp) / double(tp + fp) : 0.0; }
  double Recall() const { return tp + fn ? double(tp) / double(tp + fn) : 0.0; }
  double F1() const {
    const double p = Precision(), r = Recall();
    return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
  }
};

double IoU(ClipRange a, ClipRange b) {
  const uint32_t first = std::max(a.first, b.first), end = std::min(a.end, b.end);
  const double inter = end > first ? end - first : 0;
  const double uni = double(a.frames()) + double(b.frames()) - inter;
  return uni > 0 ? inter / uni : 0.0;
}

// Scores one take's proposals against its ground truth, per symbol, for the searched symbols.
void Score(const std::vector<ExampleProposal>& proposals, const std::vector<Segment>& truth,
           const std::vector<std::string>& searched, std::map<std::string, Counts>& counts) {
  std::vector<size_t> order(proposals.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return proposals[a].confidence > proposals[b].confidence;
  });
  std::vector<bool> matched(truth.size(), false);
  for (size_t i : order) {
    const ExampleProposal& p = proposals[i];
    size_t best = truth.size();
    double best_iou = 0.5;
    for (size_t t = 0; t < truth.size(); ++t) {
      if (matched[t] || truth[t].symbol != p.symbol) continue;
      const double iou = IoU(p.range, truth[t].range);
      if (iou >= best_iou) {
        best_iou = iou;
        best = t;
      }
    }
    Counts& c = counts[p.symbol];
    if (best == truth.size()) {
      ++c.fp;
      continue;
    }
    matched[best] = true;
    ++c.tp;
    const ClipRange g = truth[best].range;
    c.first_error += std::abs(double(p.range.first) - g.first);
    c.end_error += std::abs(double(p.range.end) - g.end);
    c.raw_first_error += std::abs(double(p.matched.first) - g.first);
    c.raw_end_error += std::abs(double(p.matched.end) - g.end);
  }
  for (size_t t = 0; t < truth.size(); ++t) {
    if (!matched[t] && Contains(searched, truth[t].symbol)) ++counts[truth[t].symbol].fn;
  }
}

void PrintCounts(const std::string& title, const std::map<std::string, Counts>& counts,
                 double seconds_per_frame) {
  std::printf("%s\n", title.c_str());
  std::printf("  %-10s %4s %4s %4s  %9s %6s %6s  %s\n", "symbol", "tp", "fp", "fn", "precision",
              "recall", "F1", "boundary error, frames: first/end refined (matched)");
  Counts total;
  const auto row = [&](const std::string& name, const Counts& c) {
    const double n = c.tp ? double(c.tp) : 1.0;
    std::printf("  %-10s %4zu %4zu %4zu  %9.3f %6.3f %6.3f  %.1f/%.1f (%.1f/%.1f) = %.2f s mean\n",
                name.c_str(), c.tp, c.fp, c.fn, c.Precision(), c.Recall(), c.F1(),
                c.first_error / n, c.end_error / n, c.raw_first_error / n, c.raw_end_error / n,
                (c.first_error + c.end_error) / (2 * n) * seconds_per_frame);
  };
  for (const auto& [symbol, c] : counts) {
    row(symbol, c);
    total += c;
  }
  row("overall", total);
}

struct CostTally {
  size_t takes = 0, min_right = 0, mean_right = 0, min_ratio_right = 0, mean_ratio_right = 0,
         impostor_right = 0, iou_right = 0, span_right = 0;
};

// --costs: one line per gesture take, each symbol's min and mean best cost over its examples,
// and which symbol each way of deciding would pick: the lowest cost (what Search does), the
// lowest mean over a symbol's examples (a vote of all of them), either over the symbol's
// reference, and each example's cost over its distance to the nearest example of another
// symbol (an example that resembles everything counts for less); and, given the true segment,
// the example that explains all of it best (the classification an ideal segmenter would get).
void PrintCosts(const ExampleMatcher& matcher, const TakeData& t, ExampleSearchWorkspace& ws,
                CostTally& tally) {
  const auto best = matcher.BestMatches(t.search.track, ws);
  const size_t symbols = matcher.symbols().size();
  std::vector<float> min(symbols, INFINITY), sum(symbols, 0.0f), min_imp(symbols, INFINITY);
  std::vector<size_t> n(symbols, 0), argmin(symbols, 0);
  for (size_t e = 0; e < best.size(); ++e) {
    const uint32_t s = matcher.example_symbol(e);
    if (best[e].cost < min[s]) {
      min[s] = best[e].cost;
      argmin[s] = e;
    }
    sum[s] += best[e].cost;
    ++n[s];
    float impostor = INFINITY;
    for (size_t b = 0; b < best.size(); ++b) {
      if (matcher.example_symbol(b) != s) impostor = std::min(impostor, matcher.pair_cost(e, b));
    }
    min_imp[s] = std::min(min_imp[s], best[e].cost / impostor);
  }
  std::string line = "    " + t.stem + ":";
  const auto lowest = [&](auto value) {
    size_t b = 0;
    for (size_t s = 1; s < symbols; ++s)
      if (value(s) < value(b)) b = s;
    return matcher.symbols()[b];
  };
  for (size_t s = 0; s < symbols; ++s) {
    char buffer[96];
    const ClipRange r = best[argmin[s]].range;
    std::snprintf(buffer, sizeof buffer, " %s %.2f/%.2f [%u,%u)", matcher.symbols()[s].c_str(),
                  min[s], sum[s] / float(n[s]), r.first, r.end);
    line += buffer;
  }
  const std::string by_min = lowest([&](size_t s) { return min[s]; });
  const std::string by_mean = lowest([&](size_t s) { return sum[s] / float(n[s]); });
  // Given the true segment (an oracle segmentation), the example that explains all of it best.
  const auto span = matcher.SpanCosts(t.search.track, t.truth.front().range, ws);
  std::vector<float> span_min(symbols, INFINITY);
  for (size_t e = 0; e < span.size(); ++e) {
    float& m = span_min[matcher.example_symbol(e)];
    m = std::min(m, span[e]);
  }
  tally.span_right += lowest([&](size_t s) { return span_min[s]; }) == t.content;
  ++tally.takes;
  tally.min_right += by_min == t.content;
  tally.mean_right += by_mean == t.content;
  tally.min_ratio_right +=
      lowest([&](size_t s) { return min[s] / matcher.references()[s]; }) == t.content;
  tally.mean_ratio_right +=
      lowest([&](size_t s) { return sum[s] / float(n[s]) / matcher.references()[s]; }) == t.content;
  tally.impostor_right += lowest([&](size_t s) { return min_imp[s]; }) == t.content;
  const auto own = std::find(matcher.symbols().begin(), matcher.symbols().end(), t.content) -
                   matcher.symbols().begin();
  const double iou = IoU(best[argmin[static_cast<size_t>(own)]].range, t.truth.front().range);
  tally.iou_right += iou >= 0.5;
  char tail[128];
  std::snprintf(tail, sizeof tail, "  -> %s/%s, own IoU %.2f, truth [%u,%u)", by_min.c_str(),
                by_mean.c_str(), iou, t.truth.front().range.first, t.truth.front().range.end);
  std::printf("%s%s\n", line.c_str(), tail);
}

int RunBandai(const Options& options) {
  const fs::path dir = BandaiDir(options.samples);
  if (!fs::is_directory(dir)) {
    std::fprintf(stderr, "bench: no Bandai Namco corpus under '%s'\n", options.samples.c_str());
    return kExitSkip;
  }
  const std::vector<fs::path> files = BandaiFiles(dir, [&](const std::string& content) {
    return Contains(kSymbols, content) || Contains(kOtherGestures, content) ||
           (options.distractors && Contains(kBandaiLocomotion, content));
  });
  const auto load_start = std::chrono::steady_clock::now();
  std::vector<TakeData> takes;
  for (const fs::path& file : files) {
    auto take = LoadTake(file, options.features);
    if (!take) {
      std::fprintf(stderr, "bench: %s\n", take.error().message.c_str());
      return 1;
    }
    std::tie(take->content, take->style) = ContentAndStyle(take->stem);
    if (!Contains(kBandaiLocomotion, take->content)) {
      if (Status s = ActivitySpan(*take); !s) {
        std::fprintf(stderr, "bench: %s\n", s.error().message.c_str());
        return 1;
      }
    }
    takes.push_back(std::move(*take));
  }
  const double load_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count();
  std::set<std::string> style_set;
  for (const TakeData& t : takes) {
    if (Contains(kSymbols, t.content)) style_set.insert(t.style);
  }
  std::vector<std::string> styles(style_set.begin(), style_set.end());
  if (options.styles) styles.resize(std::min(styles.size(), options.styles));
  std::printf("Bandai Namco dataset 1: %zu takes (%zu styles), features and cues in %.2f s\n",
              takes.size(), styles.size(), load_seconds);
  if (options.truth) {
    for (const TakeData& t : takes) {
      for (const Segment& s : t.truth) {
        std::printf("  truth %-36s %-8s [%u, %u) of %u  rest %.3f peak %.3f m/s\n", t.stem.c_str(),
                    s.symbol.c_str(), s.range.first, s.range.end, t.take.motion.frame_count(),
                    t.rest_speed, t.peak_speed);
      }
    }
  }

  const ExampleSearchOptions& search_options = options.search;
  std::map<std::string, Counts> counts;
  CostTally cost_tally;
  std::vector<std::string> missed;
  std::vector<float> references;  // measured, per fold and symbol
  double search_seconds = 0.0;
  size_t searched_takes = 0;
  ExampleSearchWorkspace workspace;
  for (size_t s = 0; s < styles.size(); ++s) {
    // Examples: for each symbol, the takes of the next styles (in name order) after this one.
    std::vector<ExampleClip> examples;
    for (const std::string& symbol : kSymbols) {
      std::vector<const TakeData*> candidates;
      for (size_t k = 1; k < style_set.size() && candidates.size() < options.examples; ++k) {
        const std::string& other = *std::next(
            style_set.begin(),
            static_cast<long>((std::distance(style_set.begin(), style_set.find(styles[s])) +
                               static_cast<long>(k)) %
                              static_cast<long>(style_set.size())));
        for (const TakeData& t : takes) {
          if (t.content == symbol && t.style == other && !t.truth.empty()) {
            candidates.push_back(&t);
            break;
          }
        }
      }
      for (const TakeData* t : candidates)
        examples.push_back({symbol, &t->search.track, t->truth.front().range});
    }
    auto matcher = ExampleMatcher::Build(examples, search_options);
    if (!matcher) {
      std::fprintf(stderr, "bench: %s\n", matcher.error().message.c_str());
      return 1;
    }
    for (size_t k = 0; k < matcher->symbols().size(); ++k) {
      if (matcher->references_measured()[k]) references.push_back(matcher->references()[k]);
    }
    const auto start = std::chrono::steady_clock::now();
    for (const TakeData& t : takes) {
      if (t.style != styles[s]) continue;
      if (options.closed && !Contains(kSymbols, t.content)) continue;
      auto proposals = matcher->Search(t.search.track, t.search.cues, {}, workspace);
      if (!proposals) {
        std::fprintf(stderr, "bench: %s\n", proposals.error().message.c_str());
        return 1;
      }
      ++searched_takes;
      if (options.costs && Contains(kSymbols, t.content))
        PrintCosts(*matcher, t, workspace, cost_tally);
      std::map<std::string, Counts> here;
      Score(*proposals, t.truth, kSymbols, here);
      for (const auto& [symbol, c] : here) {
        counts[symbol] += c;
        if (c.fn || c.fp) {
          std::string line = t.stem + ":";
          for (const ExampleProposal& p : *proposals) {
            line += " " + p.symbol + "[" + std::to_string(p.range.first) + "," +
                    std::to_string(p.range.end) + ")@" + std::to_string(p.confidence).substr(0, 4);
          }
          if (!t.truth.empty()) {
            line += "  truth " + t.truth.front().symbol + "[" +
                    std::to_string(t.truth.front().range.first) + "," +
                    std::to_string(t.truth.front().range.end) + ")";
          }
          if (missed.empty() || missed.back() != line) missed.push_back(line);
        }
      }
    }
    search_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  PrintCounts("BANDAI leave one style out: " + std::to_string(options.examples) +
                  " example(s) per symbol, IoU >= 0.5" +
                  (options.distractors ? ", locomotion takes as distractors" : ""),
              counts, 1.0 / 30.0);
  std::printf("  search: %zu take searches in %.3f s (%.2f ms per take, 4 symbols)\n",
              searched_takes, search_seconds, 1e3 * search_seconds / double(searched_takes));
  if (!references.empty()) {
    std::sort(references.begin(), references.end());
    std::printf("  reference costs measured between examples: median %.3f, range %.3f-%.3f (%zu)\n",
                references[references.size() / 2], references.front(), references.back(),
                references.size());
  }
  if (options.costs) {
    std::printf(
        "  lowest symbol is the content: min %zu, mean %zu, min/reference %zu, "
        "mean/reference %zu, min/impostor %zu, over the whole true segment %zu of %zu; its best "
        "match at IoU >= 0.5: %zu\n",
        cost_tally.min_right, cost_tally.mean_right, cost_tally.min_ratio_right,
        cost_tally.mean_ratio_right, cost_tally.impostor_right, cost_tally.span_right,
        cost_tally.takes, cost_tally.iou_right);
  }
  std::printf("  takes with a miss or a false proposal (%zu):\n", missed.size());
  for (const std::string& line : missed) std::printf("    %s\n", line.c_str());
  return 0;
}

// Dribble rows of the curated library: take, first, end.
std::vector<std::pair<std::string, ClipRange>> LibraryDribbles(const std::string& source) {
  std::vector<std::pair<std::string, ClipRange>> rows;
  std::ifstream in(source + "/examples/basketball_library.csv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream fields(line);
    std::string take, first, end, symbol;
    if (!std::getline(fields, take, ',') || !std::getline(fields, first, ',') ||
        !std::getline(fields, end, ',') || !std::getline(fields, symbol, ','))
      continue;
    if (symbol != "dribble") continue;
    rows.push_back(
        {take, {static_cast<uint32_t>(std::stoul(first)), static_cast<uint32_t>(std::stoul(end))}});
  }
  return rows;
}

int RunCmu(const Options& options) {
  const fs::path dir = fs::path(options.samples) / "cmu";
  if (!fs::is_directory(dir)) {
    std::fprintf(stderr, "bench: no CMU corpus under '%s'\n", options.samples.c_str());
    return kExitSkip;
  }
  const auto dribbles = LibraryDribbles(MOGRA_BENCH_SOURCE_DIR);
  if (dribbles.empty()) {
    std::fprintf(stderr, "bench: no dribble rows in examples/basketball_library.csv\n");
    return 1;
  }
  std::vector<TakeData> takes;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".bvh") continue;
    auto take = LoadTake(entry.path(), options.features);
    if (!take) {
      std::fprintf(stderr, "bench: %s\n", take.error().message.c_str());
      return 1;
    }
    for (const auto& [name, range] : dribbles) {
      if (name == take->stem) take->truth.push_back({range, "dribble"});
    }
    takes.push_back(std::move(*take));
  }
  std::sort(takes.begin(), takes.end(),
            [](const TakeData& a, const TakeData& b) { return a.stem < b.stem; });
  const ExampleSearchOptions& search_options = options.search;
  std::map<std::string, Counts> counts;
  ExampleSearchWorkspace workspace;
  for (const std::string& source : {std::string("06_03"), std::string("06_14")}) {
    std::vector<ExampleClip> examples;
    std::vector<ClipRange> used;
    const TakeData* example_take = nullptr;
    for (const TakeData& t : takes) {
      if (t.stem != source) continue;
      example_take = &t;
      for (const Segment& s : t.truth) {
        if (examples.size() >= options.examples) break;
        examples.push_back({"dribble", &t.search.track, s.range});
        used.push_back(s.range);
      }
    }
    if (!example_take) continue;
    auto matcher = ExampleMatcher::Build(examples, search_options);
    if (!matcher) {
      std::fprintf(stderr, "bench: %s\n", matcher.error().message.c_str());
      return 1;
    }
    std::printf("CMU fold: %zu dribble example(s) from %s (reference cost %.3f)\n", examples.size(),
                source.c_str(), matcher->references().front());
    for (const TakeData& t : takes) {
      const bool own = &t == example_take;
      std::vector<Segment> truth;
      for (const Segment& s : t.truth) {
        const bool is_example = own && std::find(used.begin(), used.end(), s.range) != used.end();
        if (!is_example) truth.push_back(s);
      }
      auto proposals = matcher->Search(
          t.search.track, t.search.cues,
          own ? std::span<const ClipRange>(used) : std::span<const ClipRange>(), workspace);
      if (!proposals) {
        std::fprintf(stderr, "bench: %s\n", proposals.error().message.c_str());
        return 1;
      }
      std::string line = "  " + t.stem + ":";
      for (const ExampleProposal& p : *proposals) {
        line += " [" + std::to_string(p.range.first) + "," + std::to_string(p.range.end) + ")@" +
                std::to_string(p.confidence).substr(0, 4);
      }
      line += "  truth";
      for (const Segment& s : truth)
        line += " [" + std::to_string(s.range.first) + "," + std::to_string(s.range.end) + ")";
      std::printf("%s\n", line.c_str());
      Score(*proposals, truth, {"dribble"}, counts);
    }
  }
  PrintCounts(
      "CMU basketball dribbles, leave the example take's other dribbles and the other "
      "take out: IoU >= 0.5",
      counts, 1.0 / 120.0);
  return 0;
}

int Main(int argc, char** argv) {
  Options options;
  options.samples = SampleCorpus(MOGRA_BENCH_SOURCE_DIR);
  CLI::App app{"mogra segmentation by example: Bandai Namco leave one style out, CMU dribbles"};
  app.add_option("--samples", options.samples, "corpus root ($MOGRA_SAMPLES)");
  app.add_option("--examples", options.examples, "example clips per symbol")
      ->check(CLI::Range(1, 14));
  app.add_option("--styles", options.styles, "hold out only the first N styles (0 = all)");
  app.add_flag("!--no-distractors", options.distractors,
               "leave the locomotion takes out of the targets");
  app.add_flag("!--no-cmu", options.cmu, "skip the CMU dribbles");
  app.add_flag("--closed", options.closed,
               "targets: only the held-out style's bow, bye, byebye and guide takes");
  app.add_flag("--costs", options.costs,
               "print each gesture take's best match cost per symbol (min and mean over the "
               "symbol's examples) and how often the lowest is the take's content");
  app.add_flag("--truth", options.truth, "print the ground-truth span of every Bandai take");
  app.add_option("--min-confidence", options.search.min_confidence, "ExampleSearchOptions")
      ->capture_default_str();
  app.add_option("--single-reference", options.search.single_reference, "ExampleSearchOptions")
      ->capture_default_str();
  app.add_option("--max-still-ratio", options.search.max_still_ratio, "ExampleSearchOptions")
      ->capture_default_str();
  app.add_option("--refine-seconds", options.search.refine_seconds, "ExampleSearchOptions")
      ->capture_default_str();
  app.add_flag("!--no-mirror", options.search.mirror, "ExampleSearchOptions::mirror off");
  app.add_option("--max-step", options.search.dtw.max_step, "SubsequenceDtwOptions")
      ->capture_default_str();
  app.add_option("--velocity-seconds", options.features.velocity_seconds, "MotionFeatureOptions")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::printf("load %s\n", LoadAverage().c_str());
  const int bandai = RunBandai(options);
  if (bandai != 0) return bandai;
  if (options.cmu) {
    const int cmu = RunCmu(options);
    if (cmu != 0 && cmu != kExitSkip) return cmu;
  }
  std::printf("load %s\n", LoadAverage().c_str());
  return 0;
}

}  // namespace
}  // namespace mogra::bench

int main(int argc, char** argv) {
  return mogra::bench::GuardedMain("mogra_bench_examples", argc, argv, mogra::bench::Main);
}
