// mogra_bench_effort: labelling effort with the learning loop (issue 15, point 4).
//
// A simulated person labels a new capture session: each step they take the clip the tool offers
// next and confirm it (when its proposal is right) or correct it (when it is not): either way the
// clip becomes confirmed with its true symbol, and the loop (annotate/label_loop.h, what the
// annotator runs) re-proposes every other clip. Measured: how many confirmations before the
// session's remaining proposals are 90% and 95% right, for the tool's order (kExpectedGain,
// the annotator's default queue), least certain first, and a person picking at random (mean of
// --random-runs shuffles).
//
// Bandai Namco dataset 1, leave one style out: the 14 other styles are confirmed (the database
// the session joins), the held-out style's clips are the new session. Two sets:
//   locomotion      walk, walk-back, walk-left, walk-right, run, dash takes cut into half cycles
//                   by the `contacts` segmenter (as mogra_bench_labels); truth = the file's
//                   content.
//   non-locomotion  bow, bye, byebye, guide, respond, call, punch, kick, slash, dance-short: one
//                   clip per take, its activity span (bench/bandai_corpus.h); truth = content.
// And a cold start on each set: nothing confirmed, the whole set is the session (capped at
// --max-percent of its clips).
//
// kNN features with the capture-z reference (Bandai's walk-left/right are world directions, see
// mogra_bench_labels), k = --k; the non-locomotion set weighs them as GestureKnnFeatureOptions
// (the pose profile only) unless --locomotion-features. The learning curve (mean accuracy of the
// remaining proposals against the percentage of the session confirmed, per policy) goes to --svg.
//
// Exit codes: 0 measured, 1 error, 2 bad usage, 77 the corpus is missing (CTest: skipped).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "annotate/knn_labels.h"
#include "annotate/label_loop.h"
#include "annotate/segment_take.h"
#include "bench/bandai_corpus.h"
#include "bench/bench_support.h"
#include "core/file_io.h"

namespace mogra::bench {
namespace {

namespace fs = std::filesystem;

struct Options {
  std::string samples;
  uint32_t k = 5;
  size_t random_runs = 20;
  uint32_t seed = 1;
  double max_percent = 30.0;  // the curve's x range, and the cold start's cap
  size_t styles = 0;          // hold out only the first N styles (0: all)
  bool cold_start = true;
  bool shared_gestures = false;  // non-locomotion: only the four contents of all 15 styles
  bool gesture_features = true;  // non-locomotion: GestureKnnFeatureOptions' block weights
  std::string svg;
};

struct ClipSet {
  std::string name;
  std::vector<std::string> truth, style;  // per clip
  std::vector<float> features;            // clips × dim
};

// The two sets (file comment).
Result<std::vector<ClipSet>> LoadSets(const Options& options, const KnnFeatureOptions& fo) {
  const fs::path dir = BandaiDir(options.samples);
  ClipSet locomotion{"locomotion", {}, {}, {}}, gestures{"non-locomotion", {}, {}, {}};
  const auto is_locomotion = [](const std::string& content) {
    return std::find(kBandaiLocomotion.begin(), kBandaiLocomotion.end(), content) !=
           kBandaiLocomotion.end();
  };
  SegmentTakeOptions segment;
  segment.method = *SegmentMethodFromName("contacts");
  for (const fs::path& file : BandaiFiles(dir, [](const std::string& c) { return !c.empty(); })) {
    const std::string stem = file.stem().string();
    auto [content, style] = ContentAndStyle(stem);
    auto take = ReadTakeFile(file);
    if (!take) return take.error();
    auto feet = FindFootJoints(take->skeleton);
    if (!feet) return MakeError(feet.error().code, stem + ": " + feet.error().message);
    if (options.shared_gestures && !is_locomotion(content) && content != "bow" &&
        content != "bye" && content != "byebye" && content != "guide")
      continue;
    std::vector<ClipRange> ranges;
    ClipSet* set = &gestures;
    if (is_locomotion(content)) {
      auto segmentation = SegmentTake(*take, segment);
      if (!segmentation) return segmentation.error();
      ranges = segmentation->ranges;
      set = &locomotion;
    } else {
      auto span = FindActivitySpan(*take, stem);
      if (!span) return span.error();
      ranges = {span->range};
    }
    auto rows = ClipFeatures(*take, *feet, ranges, fo);
    if (!rows) return MakeError(rows.error().code, stem + ": " + rows.error().message);
    set->features.insert(set->features.end(), rows->begin(), rows->end());
    set->truth.insert(set->truth.end(), ranges.size(), content);
    set->style.insert(set->style.end(), ranges.size(), style);
  }
  return std::vector<ClipSet>{std::move(locomotion), std::move(gestures)};
}

enum class Policy { kTool, kUncertain, kRandom };
const char* PolicyName(Policy p) {
  return p == Policy::kTool ? "tool" : p == Policy::kUncertain ? "least certain" : "random";
}

// Accuracy of the remaining proposals of `session` (1 when none remains).
double Accuracy(const LabelLoop& loop, const std::vector<size_t>& session,
                const std::vector<std::string>& truth) {
  size_t remaining = 0, right = 0;
  for (size_t row : session) {
    if (loop.state(row) != LabelLoop::RowState::kProposedRow) continue;
    ++remaining;
    const LabelLoop::Prediction& p = loop.prediction(row);
    right += p.known && loop.vocabulary()[p.label] == truth[row];
  }
  return remaining ? double(right) / double(remaining) : 1.0;
}

// accuracy[t] after t confirmations, t = 0 … steps. `loop` has every other clip confirmed.
std::vector<double> Simulate(LabelLoop loop, const std::vector<size_t>& session,
                             const std::vector<std::string>& truth, Policy policy, size_t steps,
                             std::mt19937& rng, double& ms_per_confirm) {
  std::vector<size_t> order = session;
  if (policy == Policy::kRandom) std::shuffle(order.begin(), order.end(), rng);
  std::vector<double> curve = {Accuracy(loop, session, truth)};
  std::vector<size_t> changed;
  double seconds = 0.0;
  for (size_t t = 0; t < steps; ++t) {
    size_t row = order[t];
    if (policy != Policy::kRandom) {
      const auto next = loop.Queue(policy == Policy::kTool ? LabelLoop::QueueOrder::kExpectedGain
                                                           : LabelLoop::QueueOrder::kLeastCertain,
                                   1);
      if (next.empty()) break;
      row = next.front().row;
    }
    changed.clear();
    const auto start = std::chrono::steady_clock::now();
    (void)loop.Confirm(row, truth[row], changed);  // a confirm or a correction
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    curve.push_back(Accuracy(loop, session, truth));
  }
  ms_per_confirm = curve.size() > 1 ? 1e3 * seconds / double(curve.size() - 1) : 0.0;
  return curve;
}

// Confirmations before the curve reaches `target`; infinity when it never does (a capped run).
double Needed(const std::vector<double>& curve, double target) {
  for (size_t t = 0; t < curve.size(); ++t) {
    if (curve[t] >= target - 1e-12) return double(t);
  }
  return std::numeric_limits<double>::infinity();
}

// "12.0", or "> 20" when a capped run never got there.
std::string Count(double n, size_t cap) {
  char text[32];
  if (std::isinf(n)) {
    std::snprintf(text, sizeof text, "> %zu", cap);
  } else {
    std::snprintf(text, sizeof text, "%.1f", n);
  }
  return text;
}

struct SessionResult {
  std::string style;
  size_t clips = 0, steps = 0;
  double start = 0.0;
  std::map<Policy, double> need90, need95;
  std::map<Policy, std::vector<double>> curve;  // mean accuracy per percent 0 … max_percent
  // Before the first confirmation: the distance to the nearest confirmed clip of the proposals
  // that are right and of those that are wrong (normalised units).
  std::vector<float> right_distance, wrong_distance;
};

// The curve sampled at whole percents of the session's clips.
std::vector<double> PerPercent(const std::vector<double>& curve, size_t clips, double max_percent) {
  std::vector<double> out;
  for (int x = 0; x <= int(max_percent); ++x) {
    const auto t = static_cast<size_t>(std::lround(x / 100.0 * double(clips)));
    out.push_back(curve[std::min(t, curve.size() - 1)]);
  }
  return out;
}

SessionResult RunSession(const LabelLoop& all, const ClipSet& set,
                         const std::vector<size_t>& session, const std::string& style,
                         const Options& options, double& ms_per_confirm) {
  LabelLoop loop = all;
  std::vector<size_t> changed;
  std::vector<bool> in_session(set.truth.size(), false);
  for (size_t row : session) in_session[row] = true;
  for (size_t row = 0; row < set.truth.size(); ++row) {
    if (!in_session[row]) (void)loop.Confirm(row, set.truth[row], changed);
  }
  SessionResult result;
  result.style = style;
  result.clips = session.size();
  result.start = Accuracy(loop, session, set.truth);
  for (size_t row : session) {
    const LabelLoop::Prediction& p = loop.prediction(row);
    if (!p.known) continue;
    (loop.vocabulary()[p.label] == set.truth[row] ? result.right_distance : result.wrong_distance)
        .push_back(p.nearest_distance);
  }
  const bool cold = session.size() == set.truth.size();
  // A cold start stops at max_percent of a large set (each step weighs 64 candidates against every
  // clip); small sets and the held-out sessions run to the end.
  const size_t steps =
      cold && session.size() > 500
          ? std::min(session.size(), static_cast<size_t>(std::ceil(options.max_percent / 100.0 *
                                                                   double(session.size()))))
          : session.size();
  result.steps = steps;
  std::mt19937 rng(options.seed);
  for (Policy policy : {Policy::kTool, Policy::kUncertain, Policy::kRandom}) {
    const size_t runs = policy == Policy::kRandom ? options.random_runs : 1;
    std::vector<double> mean(size_t(options.max_percent) + 1, 0.0);
    double n90 = 0.0, n95 = 0.0;
    for (size_t run = 0; run < runs; ++run) {
      double ms = 0.0;
      const std::vector<double> curve = Simulate(loop, session, set.truth, policy, steps, rng, ms);
      if (policy == Policy::kTool) ms_per_confirm = ms;
      n90 += Needed(curve, 0.90);
      n95 += Needed(curve, 0.95);
      const std::vector<double> sampled = PerPercent(curve, session.size(), options.max_percent);
      for (size_t x = 0; x < mean.size(); ++x) mean[x] += sampled[x];
    }
    for (double& y : mean) y /= double(runs);
    result.need90[policy] = n90 / double(runs);
    result.need95[policy] = n95 / double(runs);
    result.curve[policy] = std::move(mean);
  }
  return result;
}

struct Panel {
  std::string title;
  std::map<Policy, std::vector<double>> curve;  // mean over sessions
};

void PrintSessions(const std::string& title, const std::string& panel_title,
                   const std::vector<SessionResult>& sessions, std::vector<Panel>& panels,
                   double max_percent) {
  std::printf("\n== %s\n", title.c_str());
  std::printf("%-14s %6s %6s  %-17s %-17s %-17s   (confirmations to 90%% / 95%% right)\n",
              "session", "clips", "start", "tool", "least certain", "random");
  size_t clips = 0;
  std::map<Policy, double> total90, total95;
  std::map<Policy, size_t> met;
  Panel panel{panel_title, {}};
  for (const SessionResult& s : sessions) {
    std::printf("%-14s %6zu %6.3f", s.style.c_str(), s.clips, s.start);
    for (Policy p : {Policy::kTool, Policy::kUncertain, Policy::kRandom}) {
      std::printf("  %7s / %7s", Count(s.need90.at(p), s.steps).c_str(),
                  Count(s.need95.at(p), s.steps).c_str());
      total90[p] += s.need90.at(p);
      total95[p] += s.need95.at(p);
      met[p] += s.need95.at(p) <= 0.05 * double(s.clips) + 1e-9;
      auto& mean = panel.curve[p];
      mean.resize(size_t(max_percent) + 1, 0.0);
      for (size_t x = 0; x < mean.size(); ++x)
        mean[x] += s.curve.at(p)[x] / double(sessions.size());
    }
    std::printf("\n");
    clips += s.clips;
  }
  size_t steps = 0;
  for (const SessionResult& s : sessions) steps += s.steps;
  std::printf("%-14s %6zu %6s", "all", clips, "");
  for (Policy p : {Policy::kTool, Policy::kUncertain, Policy::kRandom}) {
    std::printf("  %7s / %7s", Count(total90[p], steps).c_str(), Count(total95[p], steps).c_str());
  }
  std::printf("\n%-21s", "  % of the clips");
  for (Policy p : {Policy::kTool, Policy::kUncertain, Policy::kRandom}) {
    const auto percent = [&](double n) {
      char text[32];
      if (std::isinf(n)) {
        std::snprintf(text, sizeof text, "> %.0f%%", 100.0 * double(steps) / double(clips));
      } else {
        std::snprintf(text, sizeof text, "%.2f%%", 100.0 * n / double(clips));
      }
      return std::string(text);
    };
    std::printf("  %7s / %7s", percent(total90[p]).c_str(), percent(total95[p]).c_str());
  }
  std::vector<float> right, wrong;
  for (const SessionResult& s : sessions) {
    right.insert(right.end(), s.right_distance.begin(), s.right_distance.end());
    wrong.insert(wrong.end(), s.wrong_distance.begin(), s.wrong_distance.end());
  }
  const auto quantiles = [](std::vector<float> v) {
    if (v.empty()) return std::string("-");
    std::sort(v.begin(), v.end());
    char text[64];
    std::snprintf(text, sizeof text, "%.2f / %.2f / %.2f", v[v.size() / 10], v[v.size() / 2],
                  v[v.size() * 9 / 10]);
    return std::string(text);
  };
  if (!right.empty() || !wrong.empty()) {
    std::printf(
        "\n  nearest confirmed clip before the first confirm, p10 / median / p90: right "
        "proposals %s, wrong %s",
        quantiles(right).c_str(), quantiles(wrong).c_str());
  }
  std::printf("\n  sessions at 95%% right after confirming <= 5%% of their clips:");
  for (Policy p : {Policy::kTool, Policy::kUncertain, Policy::kRandom}) {
    std::printf(" %s %zu/%zu;", PolicyName(p), met[p], sessions.size());
  }
  std::printf("\n");
  panels.push_back(std::move(panel));
}

// The learning curves, one panel per scenario.
std::string CurvesSvg(const std::vector<Panel>& panels, double max_percent) {
  const double w = 360, h = 260, left = 50, top = 40, pw = 290, ph = 180;
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w * double(panels.size())
      << "\" height=\"" << h + 30 << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  const std::map<Policy, const char*> colour = {
      {Policy::kTool, "#1f77b4"}, {Policy::kUncertain, "#2ca02c"}, {Policy::kRandom, "#d62728"}};
  for (size_t i = 0; i < panels.size(); ++i) {
    // The accuracy axis from the lowest tenth any curve of the panel reaches (at most 90%).
    double low = 0.9;
    for (const auto& [policy, curve] : panels[i].curve) {
      for (double y : curve) low = std::min(low, std::floor(y * 10.0) / 10.0);
    }
    const double y0 = std::max(low, 0.0);
    const double ox = w * double(i) + left;
    const auto px = [&](double x) { return ox + x / max_percent * pw; };
    const auto py = [&](double y) {
      return top + (1.0 - (std::max(y, y0) - y0) / (1.0 - y0)) * ph;
    };
    svg << "<text x=\"" << ox << "\" y=\"20\" font-weight=\"bold\">" << panels[i].title
        << "</text>\n";
    for (double y : {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 1.0}) {
      if (y < y0 - 1e-9) continue;
      svg << "<line x1=\"" << px(0) << "\" x2=\"" << px(max_percent) << "\" y1=\"" << py(y)
          << "\" y2=\"" << py(y) << "\" stroke=\"" << (y == 0.95 ? "#999" : "#ddd")
          << "\" stroke-dasharray=\"" << (y == 0.95 ? "4 2" : "") << "\"/>\n"
          << "<text x=\"" << ox - 6 << "\" y=\"" << py(y) + 4 << "\" text-anchor=\"end\">"
          << int(std::lround(y * 100)) << "%</text>\n";
    }
    for (int tick = 0; tick * 5 <= int(max_percent); ++tick) {
      const double x = 5.0 * tick;
      svg << "<text x=\"" << px(x) << "\" y=\"" << top + ph + 14 << "\" text-anchor=\"middle\">"
          << x << "%</text>\n";
    }
    svg << "<line x1=\"" << px(5) << "\" x2=\"" << px(5) << "\" y1=\"" << top << "\" y2=\""
        << top + ph << "\" stroke=\"#999\" stroke-dasharray=\"4 2\"/>\n"
        << "<text x=\"" << px(max_percent / 2) << "\" y=\"" << top + ph + 30
        << "\" text-anchor=\"middle\">clips of the session confirmed</text>\n";
    double legend = top + ph - 40;
    for (const auto& [policy, curve] : panels[i].curve) {
      svg << "<polyline fill=\"none\" stroke-width=\"1.8\" stroke=\"" << colour.at(policy)
          << "\" points=\"";
      for (size_t x = 0; x < curve.size(); ++x) svg << px(double(x)) << "," << py(curve[x]) << " ";
      svg << "\"/>\n<text x=\"" << px(max_percent) - 4 << "\" y=\"" << legend
          << "\" text-anchor=\"end\" fill=\"" << colour.at(policy) << "\">" << PolicyName(policy)
          << "</text>\n";
      legend += 13;
    }
  }
  svg << "<text x=\"" << left << "\" y=\"" << h + 20
      << "\">mean accuracy of the remaining proposals; dashed: 95% and 5% (the target)</text>\n"
      << "</svg>\n";
  return svg.str();
}

int Run(const Options& options) {
  std::printf("load %s\n", LoadAverage().c_str());
  if (!fs::is_directory(BandaiDir(options.samples))) {
    std::fprintf(stderr, "bench: no Bandai Namco corpus under '%s'\n", options.samples.c_str());
    return kExitSkip;
  }
  KnnFeatureOptions fo;
  fo.reference = DirectionReference::kCaptureZ;
  const auto load_start = std::chrono::steady_clock::now();
  auto sets = LoadSets(options, fo);
  if (!sets) {
    std::fprintf(stderr, "bench: %s\n", sets.error().message.c_str());
    return 1;
  }
  if (sets->front().truth.empty()) {
    std::fprintf(stderr, "bench: no Bandai Namco takes under '%s'\n", options.samples.c_str());
    return kExitSkip;
  }
  std::printf(
      "Bandai Namco dataset 1: %zu locomotion clips, %zu non-locomotion clips, features in "
      "%.1f s; k = %u, capture-z features, random = mean of %zu runs\n",
      sets->at(0).truth.size(), sets->at(1).truth.size(),
      std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count(),
      options.k, options.random_runs);
  LabelLoopOptions loop_options;
  loop_options.k = options.k;
  std::vector<Panel> panels;
  double worst_ms = 0.0;
  for (const ClipSet& set : *sets) {
    const bool gestures = &set != &sets->front();
    auto all = LabelLoop::Build(
        set.features, gestures && options.gesture_features ? GestureKnnFeatureOptions(fo) : fo,
        loop_options);
    if (!all) {
      std::fprintf(stderr, "bench: %s\n", all.error().message.c_str());
      return 1;
    }
    std::set<std::string> styles(set.style.begin(), set.style.end());
    std::vector<SessionResult> sessions;
    size_t held = 0;
    for (const std::string& style : styles) {
      if (options.styles && held++ >= options.styles) break;
      std::vector<size_t> session;
      for (size_t row = 0; row < set.style.size(); ++row) {
        if (set.style[row] == style) session.push_back(row);
      }
      double ms = 0.0;
      sessions.push_back(RunSession(*all, set, session, style, options, ms));
      worst_ms = std::max(worst_ms, ms);
    }
    PrintSessions(
        set.name + ", leave one style out (" + std::to_string(set.truth.size()) + " clips)",
        set.name + ", leave one style out", sessions, panels, options.max_percent);
    if (options.cold_start) {
      std::vector<size_t> session(set.truth.size());
      for (size_t row = 0; row < session.size(); ++row) session[row] = row;
      double ms = 0.0;
      std::vector<SessionResult> cold = {RunSession(*all, set, session, "cold start", options, ms)};
      PrintSessions(set.name + ", cold start: nothing confirmed (" +
                        std::to_string(cold.front().steps) + " steps at most)",
                    set.name + ", cold start", cold, panels, options.max_percent);
    }
  }
  std::printf("\nloop: %.3f ms per confirm (mean, tool policy, slowest session)\n", worst_ms);
  if (!options.svg.empty()) {
    if (Status written = WriteFileAtomically(options.svg, CurvesSvg(panels, options.max_percent));
        !written) {
      std::fprintf(stderr, "bench: %s\n", written.error().message.c_str());
      return 1;
    }
    std::printf("learning curves: %s\n", options.svg.c_str());
  }
  std::printf("load %s\n", LoadAverage().c_str());
  return 0;
}

int Main(int argc, char** argv) {
  Options options;
  options.samples = SampleCorpus(MOGRA_BENCH_SOURCE_DIR);
  CLI::App app{"mogra labelling effort: confirmations to 90%/95% right, Bandai Namco dataset 1"};
  app.add_option("--samples", options.samples, "corpus root with bandai1/ ($MOGRA_SAMPLES)");
  app.add_option("--k", options.k, "neighbours per vote")->check(CLI::Range(1, 100));
  app.add_option("--random-runs", options.random_runs, "shuffles averaged for the random person")
      ->check(CLI::Range(1, 1000));
  app.add_option("--seed", options.seed, "the random person's seed");
  app.add_option("--max-percent", options.max_percent,
                 "the curves' x range and the cold start's cap, % of the session's clips")
      ->check(CLI::Range(5.0, 100.0));
  app.add_option("--styles", options.styles, "hold out only the first N styles (0 = all)");
  app.add_flag("!--no-cold-start", options.cold_start, "skip the cold starts");
  app.add_flag("--shared-gestures", options.shared_gestures,
               "non-locomotion: only bow, bye, byebye and guide (the contents of all 15 styles)");
  app.add_flag("!--locomotion-features", options.gesture_features,
               "non-locomotion with the locomotion block weights (duration, pelvis velocity, "
               "heading, pose) instead of GestureKnnFeatureOptions (pose only)");
  app.add_option("--svg", options.svg, "write the learning curves to this SVG file");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return Run(options);
}

}  // namespace
}  // namespace mogra::bench

int main(int argc, char** argv) {
  return mogra::bench::GuardedMain("mogra_bench_effort", argc, argv, mogra::bench::Main);
}
