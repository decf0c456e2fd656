// mogra_bench_synth: the synthesis benchmark of issue 6 (paper §9, Table 2).
//
//   mogra_bench_synth [--db lib.mogra] [--diagrams DIR] [--seeds 5] [--time-limit 10]
//                     [--chains 2] [--quick] [--svg out.svg] [--json]
//
// For each diagram and seed, RunSynthesis (synth/synthesis.h) with the plausibility stop on
// (every positional constraint within 0.3 m, every synch within 2 frames, bodies overlapping by
// at most 2 cm, every player the grammar lets go on acting to the end, no missing role symbol): the
// sampler stops at the first plausible scene, so the time to plausible is measured and the −log P
// and constraint errors reported are those of that (stopped) run, on the sampler's scene before
// post-processing. One table gives the median over seeds beside the paper's Table 2. Then Pass and
// Shoot runs for the whole time limit (no plausibility stop) on 1, 2 and 4 chains, and the best
// −log P against seconds is written as an SVG line plot.
//
// Without --db a curated database is built in a temporary directory by scripts/build-library.sh
// with the mogra binary beside this one. Exit codes: 0 measured, 1 error, 2 bad usage, 77 corpus
// or database missing (CTest: skipped).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_support.h"
#include "bench/synth_library_scale.h"
#include "core/file_io.h"
#include "core/xml_text.h"
#include "db/library.h"
#include "grammars/mg_reader.h"
#include "synth/contact_sheet.h"
#include "synth/diagram.h"
#include "synth/synthesis.h"
#include "synth/weights_json.h"
#include "tests/support/allocation_counter.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;
using bench::LoadAverage;
using bench::SelfDirectory;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPlausiblePositionM = 0.3, kPlausibleSynchFrames = 2.0;

// Paper §9, Table 2 (Intel i7-4820K, 8 cores).
struct PaperRow {
  const char* name;
  int characters, instances, frames, outer_s, inner_s;
};
constexpr PaperRow kPaper[] = {
    {"Pass and Shoot", 4, 33, 179, 25, 217}, {"Screen", 5, 18, 132, 28, 215},
    {"Backdoor", 4, 20, 136, 17, 160},       {"Give and Go", 6, 36, 158, 45, 309},
    {"Double Team", 4, 22, 170, 25, 244},    {"Passing Drills", 3, 34, 235, 103, 485},
    {"Weave Pass", 3, 26, 245, 86, 436},
};
constexpr size_t kPaperRows = sizeof(kPaper) / sizeof(kPaper[0]);

size_t PaperIndex(const std::string& name) {
  for (size_t i = 0; i < kPaperRows; ++i) {
    if (name == kPaper[i].name) return i;
  }
  return kPaperRows;
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  if (n % 2 == 1) return v[n / 2];
  if (std::isinf(v[n / 2])) return kInf;
  return 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Run {
  uint64_t seed = 0;
  double energy = 0, position_m = 0, synch_frames = 0, plausible_s = -1, total_s = 0;
  double library_s = 0;
  uint32_t collisions = 0, missing = 0, frames = 0, instances = 0, iterations = 0;
  uint32_t restarts = 0;
  // Issue 13's measures of the final scene (scene_measures.h).
  double frozen_max = 0, frozen_all = 0;  // largest of any player; share of all player-frames
  double coverage = -1, coverage_all = -1, hand_ball_m = 0, penetration_m = 0, ball_body_m = 0,
         foot_mps = 0;
  double added_mps = 0;
  // Allocations and outer iterations counted after the first outer iteration, all threads.
  uint64_t allocations = 0;
  uint32_t counted_iterations = 0;
  double AllocationsPerIteration() const {
    return counted_iterations > 0 ? static_cast<double>(allocations) / counted_iterations : -1;
  }
};

// Allocations between the end of the first outer iteration (bootstrap and warm-up done) and the
// end of the last: the steps of every chain, plus the coordinator's curve and best-scene copies.
struct AllocationProbe {
  uint64_t at_first = 0, at_last = 0;
  uint32_t first_iteration = 0, last_iteration = 0;
};

struct DiagramEntry {
  std::string path, name;
  size_t paper = kPaperRows;
  SynthesisProblem problem;
  std::vector<Run> runs;
};

SynthesisRunOptions MakeOptions(uint64_t seed, uint32_t chains, double time_limit,
                                bool plausible_stop, const SynthesisWeights& weights,
                                uint32_t restart_after) {
  SynthesisRunOptions options;
  options.sampler.restart_after = restart_after;
  options.weights = weights;
  options.sampler.seed = seed;
  options.sampler.chains = chains;
  options.sampler.time_limit_s = time_limit;
  options.sampler.outer_iterations = 1000000000u;  // the time limit rules
  if (plausible_stop) {
    options.sampler.plausible_position_m = kPlausiblePositionM;
    options.sampler.plausible_synch_frames = kPlausibleSynchFrames;
  }
  options.library.character_take = "06_14";  // as `mogra synth`
  return options;
}

void AttachProbe(SynthesisRunOptions& options, AllocationProbe& probe) {
  options.sampler.progress = [&probe](const SamplerProgress& progress) {
    const uint32_t iteration = progress.iteration;
    probe.last_iteration = iteration;
    probe.at_last = test::AllocationCount();
    if (probe.first_iteration == 0) {
      probe.first_iteration = iteration;
      probe.at_first = probe.at_last;
    }
  };
}

Run Summarise(const SynthesisOutcome& outcome, uint64_t seed) {
  Run run;
  run.seed = seed;
  const SamplerResult& r = outcome.result;
  const ConstraintErrors& e = outcome.errors_before_post;
  run.energy = r.final_terms.total();
  for (double d : e.position_m) run.position_m = std::max(run.position_m, d);
  for (double d : e.synch_frames) run.synch_frames = std::max(run.synch_frames, d);
  run.collisions = e.collision_frames;
  run.missing = e.missing_role_symbols;
  run.plausible_s = r.plausible_seconds;
  run.total_s = r.total_seconds;
  run.library_s = outcome.seconds_library + outcome.seconds_index;
  run.iterations = r.iterations;
  run.restarts = r.restarts;
  for (const CharacterState& c : r.best.characters)
    run.instances += static_cast<uint32_t>(c.actions.size());
  run.frames = outcome.scene_frames;
  const SceneMeasures& m = outcome.measures;
  run.frozen_max = m.max_frozen_fraction;
  for (const PlayerMeasures& p : m.players) run.frozen_all += p.frozen_fraction / m.players.size();
  run.coverage = m.min_coverage;
  run.coverage_all = m.min_coverage_all;
  run.hand_ball_m = m.max_hand_ball_m;
  run.penetration_m = m.max_penetration_m;
  run.ball_body_m = m.max_ball_penetration_m;
  run.foot_mps = m.foot_contact_speed_mps;
  run.added_mps = m.max_added_root_speed_mps;
  return run;
}

double Max(const std::vector<double>& v) {
  double out = -kInf;
  for (double x : v) out = std::max(out, x);
  return out;
}

double Min(const std::vector<double>& v) {
  double out = kInf;
  for (double x : v) out = std::min(out, x);
  return out;
}

// Issue 13's baseline: the share of frozen player-frames per diagram before it (a player held
// its last pose while the others went on), measured on seed 1 with 2 chains.
struct FrozenBaseline {
  const char* name;
  double frozen;
};
constexpr FrozenBaseline kFrozenBaseline[] = {
    {"Pass and Shoot", 0.08}, {"Screen", 0.28},         {"Backdoor", 0.44},   {"Give and Go", 0.55},
    {"Double Team", 0.11},    {"Passing Drills", 0.26}, {"Weave Pass", 0.03},
};

double BaselineFrozen(const std::string& name) {
  for (const FrozenBaseline& b : kFrozenBaseline) {
    if (name == b.name) return b.frozen;
  }
  return std::nan("");
}

std::string FileStem(const std::string& path) {
  return fs::path(path).stem().string();
}

// Best energy at or before `t` on a (seconds, best) curve.
double CurveAt(const std::vector<std::pair<double, double>>& curve, double t) {
  double value = curve.empty() ? std::nan("") : curve.front().second;
  for (const auto& [s, e] : curve) {
    if (s > t) break;
    value = e;
  }
  return value;
}

struct Series {
  uint32_t chains = 1;
  std::vector<std::pair<double, double>> curve;
};

std::string Fmt(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, v);
  return buffer;
}

// Log-scale line plot of best −log P against seconds, one step polyline per chain count.
std::string ConvergenceSvg(const std::vector<Series>& series, const std::string& title,
                           double time_limit) {
  const double width = 760, height = 460, left = 80, right = 170, top = 50, bottom = 60;
  const double plot_w = width - left - right, plot_h = height - top - bottom;
  double lo = kInf, hi = 0, t_max = time_limit;
  for (const Series& s : series) {
    for (const auto& [t, e] : s.curve) {
      const double v = std::max(e, 1e-3);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      t_max = std::max(t_max, t);
    }
  }
  if (!(lo < kInf)) lo = 1, hi = 10;
  const double y0 = std::floor(std::log10(lo)), y1 = std::max(y0 + 1, std::ceil(std::log10(hi)));
  auto x_of = [&](double t) { return left + plot_w * t / t_max; };
  auto y_of = [&](double e) {
    return top + plot_h * (1.0 - (std::log10(std::max(e, 1e-3)) - y0) / (y1 - y0));
  };
  std::string svg =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
      "width=\"" +
      Fmt("%.0f", width) + "\" height=\"" + Fmt("%.0f", height) + "\" viewBox=\"0 0 " +
      Fmt("%.0f", width) + " " + Fmt("%.0f", height) +
      "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" "
      "fill=\"white\"/>\n";
  svg += "<text x=\"" + Fmt("%.1f", left + plot_w / 2) +
         "\" y=\"28\" text-anchor=\"middle\" font-size=\"15\">" + XmlEscaped(title) + "</text>\n";
  // Axes, ticks, grid.
  svg += "<g stroke=\"black\" fill=\"none\"><rect x=\"" + Fmt("%.1f", left) + "\" y=\"" +
         Fmt("%.1f", top) + "\" width=\"" + Fmt("%.1f", plot_w) + "\" height=\"" +
         Fmt("%.1f", plot_h) + "\"/></g>\n";
  const double step = t_max <= 3 ? 0.5 : t_max <= 12 ? 1 : t_max <= 30 ? 5 : 10;
  // Integer counters: step is 0.5, 1, 5 or 10 and y0 an integer, so i * step and y0 + k are exact.
  for (int i = 0; i * step <= t_max + 1e-9; ++i) {
    const double t = i * step;
    const double x = x_of(t);
    svg += "<line x1=\"" + Fmt("%.1f", x) + "\" y1=\"" + Fmt("%.1f", top + plot_h) + "\" x2=\"" +
           Fmt("%.1f", x) + "\" y2=\"" + Fmt("%.1f", top + plot_h + 5) +
           "\" stroke=\"black\"/>\n<text x=\"" + Fmt("%.1f", x) + "\" y=\"" +
           Fmt("%.1f", top + plot_h + 19) + "\" text-anchor=\"middle\">" +
           Fmt(step < 1 ? "%.1f" : "%.0f", t) + "</text>\n";
  }
  for (int k = 0; y0 + k <= y1 + 1e-9; ++k) {
    const double d = y0 + k;
    for (int m = 1; m <= 9; ++m) {
      const double e = m * std::pow(10.0, d);
      if (std::log10(e) > y1 + 1e-9) break;
      const double y = y_of(e);
      const bool major = m == 1;
      svg += "<line x1=\"" + Fmt("%.1f", left - (major ? 6 : 3)) + "\" y1=\"" + Fmt("%.1f", y) +
             "\" x2=\"" + Fmt("%.1f", major ? left + plot_w : left) + "\" y2=\"" + Fmt("%.1f", y) +
             "\" stroke=\"" + (major ? "#ccc" : "black") + "\"/>\n";
      if (major || m == 2 || m == 5) {
        svg += "<text x=\"" + Fmt("%.1f", left - 9) + "\" y=\"" + Fmt("%.1f", y + 4) +
               "\" text-anchor=\"end\">" + Fmt(d < 0 ? "%.3g" : "%.0f", e) + "</text>\n";
      }
    }
  }
  svg += "<text x=\"" + Fmt("%.1f", left + plot_w / 2) + "\" y=\"" + Fmt("%.1f", height - 15) +
         "\" text-anchor=\"middle\">seconds (wall clock, incl. bootstrap)</text>\n";
  svg += "<text transform=\"translate(22," + Fmt("%.1f", top + plot_h / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">best \xe2\x88\x92log P (log scale)</text>\n";
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};
  for (size_t i = 0; i < series.size(); ++i) {
    const Series& s = series[i];
    const char* colour = colours[i % 5];
    std::string points;
    double previous = kInf;
    for (const auto& [t, e] : s.curve) {
      if (previous < kInf && e == previous) continue;
      if (previous < kInf) points += Fmt("%.1f", x_of(t)) + "," + Fmt("%.1f", y_of(previous)) + " ";
      points += Fmt("%.1f", x_of(t)) + "," + Fmt("%.1f", y_of(e)) + " ";
      previous = e;
    }
    if (!s.curve.empty()) {
      points +=
          Fmt("%.1f", x_of(s.curve.back().first)) + "," + Fmt("%.1f", y_of(s.curve.back().second));
    }
    svg += "<polyline fill=\"none\" stroke=\"" + std::string(colour) +
           "\" stroke-width=\"2\" points=\"" + points + "\"/>\n";
    const double ly = top + 20 + 22 * static_cast<double>(i);
    svg += "<line x1=\"" + Fmt("%.1f", left + plot_w + 15) + "\" y1=\"" + Fmt("%.1f", ly) +
           "\" x2=\"" + Fmt("%.1f", left + plot_w + 45) + "\" y2=\"" + Fmt("%.1f", ly) +
           "\" stroke=\"" + colour + "\" stroke-width=\"2\"/>\n<text x=\"" +
           Fmt("%.1f", left + plot_w + 52) + "\" y=\"" + Fmt("%.1f", ly + 4) + "\">" +
           std::to_string(s.chains) + (s.chains == 1 ? " chain" : " chains") + "</text>\n";
  }
  return svg + "</svg>\n";
}

std::string Cell(double v, const char* format) {
  return std::isinf(v) || std::isnan(v) ? std::string("\xe2\x80\x94") : Fmt(format, v);
}

// Issue 21, point 5: the sampler's inner-loop time (Q_I steps: the index queries and the
// candidate lists) per outer iteration, with the curated library and with copies of it
// (synth_library_scale.h). A fixed number of outer iterations, no time limit and no plausibility
// stop, so that every scale runs the same steps' count; seconds are the sampler's own split.
int LibraryScale(Library& library, const Grammar& grammar,
                 const std::vector<DiagramEntry>& diagrams, const std::vector<uint32_t>& scales,
                 uint32_t seeds, uint32_t chains, uint32_t iterations,
                 const SynthesisWeights& weights, uint32_t restart_after, bool json) {
  SynthesisRunOptions base_options = MakeOptions(1, chains, 0, false, weights, restart_after);
  auto base = LoadSynthesisResources(library, grammar, base_options.library);
  if (!base) {
    std::fprintf(stderr, "bench: %s\n", base.error().message.c_str());
    return 1;
  }
  std::printf(
      "library scale: %zu diagram(s) x %u seed(s), %u chain(s), %u outer iterations each (%u Q_I "
      "steps per chain per iteration), load %s\n",
      diagrams.size(), seeds, chains, iterations, SamplerOptions{}.inner_iterations,
      LoadAverage().c_str());
  std::printf("%6s %8s %8s %9s | %12s %12s %12s | %s\n", "copies", "clips", "indexed", "build s",
              "inner ms/it", "outer ms/it", "total s", "per diagram: inner ms/it");
  nlohmann::json report;
  for (uint32_t copies : scales) {
    const auto start = std::chrono::steady_clock::now();
    auto scaled = bench::ScaleResources(*base, copies, 17);
    if (!scaled) {
      std::fprintf(stderr, "bench: %s\n", scaled.error().message.c_str());
      return 1;
    }
    const double build =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    double inner = 0, outer = 0, total = 0;
    uint64_t done = 0;
    std::string per;
    nlohmann::json row;
    for (const DiagramEntry& d : diagrams) {
      double d_inner = 0;
      uint64_t d_done = 0;
      for (uint32_t s = 1; s <= seeds; ++s) {
        SynthesisRunOptions options = MakeOptions(s, chains, 0, false, weights, restart_after);
        options.sampler.outer_iterations = iterations;
        options.sampler.time_limit_s = 0;
        auto outcome = RunSynthesis(*scaled, grammar, d.problem, options);
        if (!outcome) {
          std::fprintf(stderr, "bench: %s seed %u: %s\n", d.name.c_str(), s,
                       outcome.error().message.c_str());
          return 1;
        }
        const SamplerResult& r = outcome->result;
        d_inner += r.inner_seconds;
        d_done += r.iterations;
        outer += r.outer_seconds;
        total += r.total_seconds;
      }
      inner += d_inner;
      done += d_done;
      const double ms = d_done ? 1e3 * d_inner / double(d_done) : 0.0;
      per += " " + d.name + " " + Fmt("%.2f", ms);
      row["diagrams"][d.name] = ms;
    }
    const double inner_ms = done ? 1e3 * inner / double(done) : 0.0;
    const double outer_ms = done ? 1e3 * outer / double(done) : 0.0;
    std::printf("%6u %8zu %8zu %9.2f | %12.2f %12.2f %12.1f |%s | %s\n", copies,
                scaled->library.clips.size(), scaled->index.size(), build, inner_ms, outer_ms,
                total, per.c_str(), LoadAverage().c_str());
    row["copies"] = copies;
    row["clips"] = scaled->library.clips.size();
    row["indexed"] = scaled->index.size();
    row["inner_ms_per_iteration"] = inner_ms;
    row["outer_ms_per_iteration"] = outer_ms;
    report["library_scale"].push_back(row);
  }
  if (json) std::printf("%s\n", report.dump(2).c_str());
  return 0;
}

int Main(int argc, char** argv) {
  CLI::App app{"Synthesis benchmark (issue 6): time to a plausible scene beside Table 2"};
  std::string db, diagrams_dir = std::string(MOGRA_BENCH_SOURCE_DIR) + "/examples/diagrams";
  std::string svg_path =
      (fs::path(SelfDirectory()).parent_path() / "synth_convergence.svg").string();
  std::string sheets_dir = fs::path(SelfDirectory()).parent_path().string();
  uint32_t seeds = 5, chains = 2, restart_after = SamplerOptions{}.restart_after;
  double time_limit = 10.0;
  std::string weights_path;
  bool quick = false, json = false, skip_convergence = false;
  app.add_option("--db", db, "An existing curated database (default: build one in a temp dir)");
  app.add_option("--diagrams", diagrams_dir, "Directory of diagram files (*.json)");
  app.add_option("--seeds", seeds, "Seeds per diagram")->check(CLI::Range(1u, 1000u));
  auto* limit_option =
      app.add_option("--time-limit", time_limit, "Seconds per run")->check(CLI::Range(0.1, 3600.0));
  app.add_option("--chains", chains, "Chains per run")->check(CLI::Range(1u, 64u));
  app.add_flag("--quick", quick, "One diagram, one seed, a short time limit (smoke test)");
  app.add_option("--svg", svg_path,
                 "Convergence plot (default: synth_convergence.svg in the build dir)");
  app.add_flag("--json", json, "Also print the results as JSON");
  app.add_option("--sheets", sheets_dir,
                 "Directory for one contact sheet per diagram, seed 1 (default: the build dir; "
                 "'' for none)");
  app.add_option("--weights", weights_path,
                 "JSON file overriding plausibility weights (as mogra synth)");
  app.add_option("--restart-after", restart_after,
                 "Outer iterations without progress before a restart (0: never; as mogra synth)");
  app.add_flag("--skip-convergence", skip_convergence,
               "Leave out the 1/2/4-chain convergence runs");
  std::vector<uint32_t> library_scales;
  uint32_t scale_iterations = 60;
  app.add_option("--library-scale", library_scales,
                 "Only the sampler's inner-loop time with the library copied N times (e.g. 1 "
                 "100; copies jittered as mogra_bench_transitions'), a fixed iteration count")
      ->check(CLI::Range(1u, 1000u));
  app.add_option("--scale-iterations", scale_iterations,
                 "Outer iterations per run in --library-scale (default 60)")
      ->check(CLI::Range(1u, 100000u));
  CLI11_PARSE(app, argc, argv);
  SynthesisWeights weights;
  if (!weights_path.empty()) {
    if (Status s = ReadSynthesisWeights(weights_path, weights); !s) {
      std::fprintf(stderr, "bench: %s\n", s.error().message.c_str());
      return 2;
    }
  }
  if (quick) {
    seeds = 1;
    if (limit_option->count() == 0) time_limit = 2.0;
  }

  const std::string source = MOGRA_BENCH_SOURCE_DIR;
  auto grammar = LoadGrammar(source + "/grammars/basketball.mg");
  if (!grammar.ok()) {
    std::fprintf(stderr, "bench: %s\n", grammar.error().message.c_str());
    return 1;
  }
  std::vector<DiagramEntry> diagrams;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(diagrams_dir, ec)) {
    if (entry.path().extension() != ".json") continue;
    auto diagram = ReadDiagram(entry.path().string());
    if (!diagram.ok()) {
      std::fprintf(stderr, "bench: %s\n", diagram.error().message.c_str());
      return 1;
    }
    auto problem = CompileDiagram(diagram.value(), grammar.value());
    if (!problem.ok()) {
      std::fprintf(stderr, "bench: %s: infeasible: %s\n", entry.path().c_str(),
                   problem.error().message.c_str());
      return 1;
    }
    DiagramEntry d;
    d.path = entry.path().string();
    d.name = diagram->name;
    d.paper = PaperIndex(d.name);
    d.problem = std::move(problem.value());
    diagrams.push_back(std::move(d));
  }
  if (ec || diagrams.empty()) {
    std::fprintf(stderr, "bench: no diagrams in '%s'\n", diagrams_dir.c_str());
    return 1;
  }
  std::sort(diagrams.begin(), diagrams.end(), [](const DiagramEntry& a, const DiagramEntry& b) {
    return a.paper != b.paper ? a.paper < b.paper : a.name < b.name;
  });
  if (quick) diagrams.resize(1);  // Pass and Shoot (the paper's first row) when present

  fs::path temp;
  if (int code = bench::CuratedDatabase(source, "synth", db, temp); code != 0) return code;
  auto library = Library::Open(db);
  if (!library) {
    std::fprintf(stderr, "bench: %s\n", library.error().message.c_str());
    return 1;
  }
  ClipLibraryOptions library_options;
  library_options.character_take = "06_14";
  auto clip_library = LoadClipLibrary(*library, grammar.value(), library_options);
  if (!clip_library) {
    std::fprintf(stderr, "bench: %s\n", clip_library.error().message.c_str());
    return 1;
  }

  if (!library_scales.empty()) {
    return LibraryScale(*library, grammar.value(), diagrams, library_scales, seeds, chains,
                        scale_iterations, weights, restart_after, json);
  }
  std::printf(
      "synthesis benchmark: %zu diagram(s) x %u seed(s), %u chain(s), time limit %.1f s, restart "
      "after %u, %u hardware thread(s), load %s\n",
      diagrams.size(), seeds, chains, time_limit, restart_after,
      std::thread::hardware_concurrency(), LoadAverage().c_str());
  std::printf(
      "each run stops at the first plausible scene (positions <= %.1f m, synchs <= %.0f frames, "
      "bodies overlapping <= 2 cm, every player acting to the end, no missing role symbol); "
      "-log P and errors are those of that run's scene "
      "(sampler output, before post-processing)\n",
      kPlausiblePositionM, kPlausibleSynchFrames);
  nlohmann::json report;
  report["time_limit_s"] = time_limit;
  report["chains"] = chains;
  report["seeds"] = seeds;
  if (!sheets_dir.empty()) {
    std::error_code error;
    fs::create_directories(sheets_dir, error);
    if (error) {
      std::fprintf(stderr, "bench: cannot create '%s' for the contact sheets: %s\n",
                   sheets_dir.c_str(), error.message().c_str());
      return 1;
    }
  }
  for (DiagramEntry& d : diagrams) {
    for (uint32_t s = 1; s <= seeds; ++s) {
      SynthesisRunOptions options =
          MakeOptions(s, chains, time_limit, true, weights, restart_after);
      AllocationProbe probe;
      AttachProbe(options, probe);
      auto outcome = RunSynthesis(*library, grammar.value(), d.problem, options);
      if (!outcome.ok()) {
        std::fprintf(stderr, "bench: %s seed %u: %s\n", d.name.c_str(), s,
                     outcome.error().message.c_str());
        return 1;
      }
      Run run = Summarise(outcome.value(), s);
      run.allocations = probe.at_last - probe.at_first;
      run.counted_iterations = probe.last_iteration - probe.first_iteration;
      d.runs.push_back(run);
      if (s == 1 && !sheets_dir.empty()) {
        const std::string sheet = sheets_dir + "/synth_" + FileStem(d.path) + ".png";
        ContactSheetOptions options_sheet;
        options_sheet.subtitle = "mogra_bench_synth, seed 1, " + std::to_string(chains) + " chains";
        if (Status st = WriteContactSheet(sheet, outcome.value(), options_sheet); !st.ok()) {
          std::fprintf(stderr, "bench: %s\n", st.error().message.c_str());
          return 1;
        }
        std::fprintf(stderr, "  wrote %s\n", sheet.c_str());
      }
      std::fprintf(
          stderr,
          "  %-15s seed %u: -log P %8.3f  pos %.2f m  synch %s fr  missing %u  plausible %s  "
          "(%u iterations, %u restart(s), %.1f allocations/iteration, %.2f s; library+index "
          "load %.2f s); frozen %.0f%%, coverage %s, hand-ball %.0f cm, penetration %.1f cm, "
          "ball in a body %.1f cm, feet %.2f m/s, added %.2f m/s\n",
          d.name.c_str(), s, run.energy, run.position_m,
          // A synch on a missing role symbol is reported as 1e9 frames by Errors().
          run.synch_frames >= 1e8 ? "unmatched" : Fmt("%.1f", run.synch_frames).c_str(),
          run.missing, run.plausible_s >= 0 ? Fmt("%.2f s", run.plausible_s).c_str() : "no",
          run.iterations, run.restarts, run.AllocationsPerIteration(), run.total_s, run.library_s,
          100.0 * run.frozen_max,
          run.coverage >= 0 ? Fmt("%.0f%%", 100.0 * run.coverage).c_str() : "-",
          100.0 * run.hand_ball_m, 100.0 * run.penetration_m, 100.0 * run.ball_body_m, run.foot_mps,
          run.added_mps);
    }
  }

  std::printf("\n%-15s %7s | %-30s | %s\n", "", "", "paper Table 2 (8-core i7-4820K)",
              ("ours: median over seeds (" + std::to_string(chains) + " chains, limit " +
               Fmt("%.0f", time_limit) + " s)")
                  .c_str());
  std::printf("%-15s %7s | %5s %5s %6s %5s %5s | %5s %6s %8s %6s %6s %9s %9s %9s %7s\n", "diagram",
              "players", "chars", "inst", "frames", "out s", "in s", "inst", "frames", "-log P",
              "pos m", "synch", "plausible", "t plaus s", "t max s", "iter");
  int plausible_diagrams = 0;
  for (const DiagramEntry& d : diagrams) {
    std::vector<double> inst, frames, energy, pos, synch, t_plaus, iterations;
    int plausible = 0;
    for (const Run& r : d.runs) {
      inst.push_back(r.instances);
      frames.push_back(r.frames);
      energy.push_back(r.energy);
      pos.push_back(r.position_m);
      synch.push_back(r.synch_frames);
      t_plaus.push_back(r.plausible_s >= 0 ? r.plausible_s : kInf);
      iterations.push_back(r.iterations);
      plausible += r.plausible_s >= 0;
    }
    plausible_diagrams += plausible == static_cast<int>(d.runs.size());
    std::string paper = "    -     -      -     -     -";
    if (d.paper < kPaperRows) {
      const PaperRow& p = kPaper[d.paper];
      char buffer[64];
      std::snprintf(buffer, sizeof(buffer), "%5d %5d %6d %5d %5d", p.characters, p.instances,
                    p.frames, p.outer_s, p.inner_s);
      paper = buffer;
    }
    const std::string k = std::to_string(plausible) + "/" + std::to_string(d.runs.size());
    std::printf("%-15s %7zu | %s | %5.0f %6.0f %8.2f %6.2f %6.1f %9s %9s %9s %7.0f\n",
                d.name.c_str(), d.problem.characters.size(), paper.c_str(), Median(inst),
                Median(frames), Median(energy), Median(pos), Median(synch), k.c_str(),
                Cell(Median(t_plaus), "%.2f").c_str(), Cell(Max(t_plaus), "%.2f").c_str(),
                Median(iterations));
  }
  std::printf(
      "%d of %zu diagram(s) plausible on every seed within %.1f s (t plaus: median, t max: the "
      "slowest seed; a seed that never got there counts as infinite, '\xe2\x80\x94')\n",
      plausible_diagrams, diagrams.size(), time_limit);

  // Issue 13: what a person watching sees, on the final (post-processed) scenes, worst over
  // the seeds; the frozen share of player-frames beside the baseline before it.
  std::printf("\n%-15s | %-8s %-8s %-8s | %-9s %-9s | %-9s %-9s %-9s | %-9s %-9s | %-9s\n", "",
              "frozen", "frozen", "largest", "coverage", "coverage", "hand-ball", "penetr.",
              "ball in", "feet m/s", "captures", "added");
  std::printf("%-15s | %-8s %-8s %-8s | %-9s %-9s | %-9s %-9s %-9s | %-9s %-9s | %-9s\n", "diagram",
              "before", "now", "player", "free min", "all min", "max cm", "max cm", "body cm",
              "median", "m/s", "max m/s");
  const double source_feet = SourceFootContactSpeed(*clip_library);
  for (const DiagramEntry& d : diagrams) {
    std::vector<double> frozen_all, frozen_max, coverage, coverage_all, hand, penetration, ball,
        feet, added;
    for (const Run& r : d.runs) {
      frozen_all.push_back(r.frozen_all);
      frozen_max.push_back(r.frozen_max);
      if (r.coverage >= 0) coverage.push_back(r.coverage);
      if (r.coverage_all >= 0) coverage_all.push_back(r.coverage_all);
      hand.push_back(r.hand_ball_m);
      penetration.push_back(r.penetration_m);
      ball.push_back(r.ball_body_m);
      feet.push_back(r.foot_mps);
      added.push_back(r.added_mps);
    }
    std::printf(
        "%-15s | %7.0f%% %7.1f%% %7.1f%% | %9s %9s | %9.1f %9.1f %9.1f | %9.3f %9.3f | %9.2f\n",
        d.name.c_str(), 100.0 * BaselineFrozen(d.name), 100.0 * Max(frozen_all),
        100.0 * Max(frozen_max),
        coverage.empty() ? "-" : Fmt("%.0f%%", 100.0 * Min(coverage)).c_str(),
        coverage_all.empty() ? "-" : Fmt("%.0f%%", 100.0 * Min(coverage_all)).c_str(),
        100.0 * Max(hand), 100.0 * Max(penetration), 100.0 * Max(ball), Median(feet), source_feet,
        Max(added));
    nlohmann::json& j = report["diagrams"][d.name];
    j["players"] = d.problem.characters.size();
    if (d.paper < kPaperRows) {
      const PaperRow& p = kPaper[d.paper];
      j["paper"] = {{"characters", p.characters},
                    {"instances", p.instances},
                    {"frames", p.frames},
                    {"outer_s", p.outer_s},
                    {"inner_s", p.inner_s}};
    }
    j["frozen_before"] = BaselineFrozen(d.name);
    for (const Run& r : d.runs) {
      j["runs"].push_back(
          {{"seed", r.seed},
           {"neg_log_p", r.energy},
           {"worst_position_m", r.position_m},
           {"worst_synch_frames", r.synch_frames},
           {"collision_frames", r.collisions},
           {"missing_role_symbols", r.missing},
           {"plausible_s",
            r.plausible_s >= 0 ? nlohmann::json(r.plausible_s) : nlohmann::json(nullptr)},
           {"frames", r.frames},
           {"instances", r.instances},
           {"iterations", r.iterations},
           {"restarts", r.restarts},
           {"allocations_per_iteration", r.AllocationsPerIteration()},
           {"seconds", r.total_s},
           {"frozen_player_frames", r.frozen_all},
           {"largest_frozen_fraction", r.frozen_max},
           {"min_coverage", r.coverage >= 0 ? nlohmann::json(r.coverage) : nlohmann::json(nullptr)},
           {"min_coverage_all_frames",
            r.coverage_all >= 0 ? nlohmann::json(r.coverage_all) : nlohmann::json(nullptr)},
           {"max_hand_ball_m", r.hand_ball_m},
           {"max_penetration_m", r.penetration_m},
           {"max_ball_in_body_m", r.ball_body_m},
           {"foot_contact_speed_mps", r.foot_mps},
           {"max_added_root_speed_mps", r.added_mps}});
    }
  }
  report["source_foot_contact_speed_mps"] = source_feet;
  std::printf(
      "frozen: player-frames whose body did not move 1 mm (before: issue 13's baseline); "
      "coverage: frames a marking defender is within %.1f m of its mark facing it within %.0f "
      "degrees, over the frames before its first diagram instruction (free) and over all; "
      "penetration: deepest overlap of two players' capsules; feet: ankle speed during "
      "foot contacts (captures: the same on the library's source clips); added: root speed "
      "post-processing adds\n",
      kCoverageMetres, kCoverageDegrees);
  // Short runs are dominated by their first iterations' buffer growth and best-scene copies,
  // so the figure is the total over every run divided by the total iterations.
  uint64_t allocations = 0, iterations = 0;
  for (const DiagramEntry& d : diagrams) {
    for (const Run& r : d.runs) {
      allocations += r.allocations;
      iterations += r.counted_iterations;
    }
  }
  const double per_iteration =
      iterations > 0 ? static_cast<double>(allocations) / static_cast<double>(iterations) : 0.0;
  std::printf(
      "allocations per outer iteration (every chain's Q_S, Q_P and %u Q_I steps, restarts and the "
      "coordinator; all runs, after each run's first iteration): %.2f\n",
      SamplerOptions{}.inner_iterations, per_iteration);
  report["allocations_per_iteration"] = per_iteration;
  report["restart_after"] = restart_after;

  if (!skip_convergence) {
    // Convergence: the first diagram (Pass and Shoot) for the whole limit, 1, 2 and 4 chains.
    const DiagramEntry& d = diagrams.front();
    std::vector<Series> series;
    std::printf("\nconvergence: %s, seed 1, %.1f s, no plausibility stop; best -log P at\n",
                d.name.c_str(), time_limit);
    std::vector<double> marks;
    for (double f : {0.05, 0.1, 0.2, 0.5, 1.0}) marks.push_back(f * time_limit);
    std::printf("%-8s", "chains");
    for (double t : marks) std::printf(" %8s", Fmt("%.1f s", t).c_str());
    std::printf(" %10s %8s %6s %6s %5s\n", "iterations", "final", "pos m", "synch", "coll");
    for (uint32_t n : {1u, 2u, 4u}) {
      auto outcome = RunSynthesis(*library, grammar.value(), d.problem,
                                  MakeOptions(1, n, time_limit, false, weights, restart_after));
      if (!outcome.ok()) {
        std::fprintf(stderr, "bench: convergence %u chains: %s\n", n,
                     outcome.error().message.c_str());
        return 1;
      }
      const Run run = Summarise(outcome.value(), 1);
      series.push_back({n, outcome->result.curve});
      std::printf("%-8u", n);
      for (double t : marks) std::printf(" %8.2f", CurveAt(series.back().curve, t));
      std::printf(" %10u %8.2f %6.2f %6.1f %5u\n", run.iterations, run.energy, run.position_m,
                  run.synch_frames, run.collisions);
      nlohmann::json& j = report["convergence"][std::to_string(n)];
      j["iterations"] = run.iterations;
      j["final_neg_log_p"] = run.energy;
      for (double t : marks) j["at"].push_back({t, CurveAt(series.back().curve, t)});
    }
    const std::string svg = ConvergenceSvg(
        series, "Convergence: " + d.name + " (best \xe2\x88\x92log P, seed 1)", time_limit);
    if (Status s = WriteFileAtomically(svg_path, svg); !s.ok()) {
      std::fprintf(stderr, "bench: %s\n", s.error().message.c_str());
      return 1;
    }
    std::printf("wrote %s\n", svg_path.c_str());
  }
  if (json) std::printf("%s\n", report.dump(2).c_str());
  if (!temp.empty()) fs::remove_all(temp, ec);
  return 0;
}

}  // namespace
}  // namespace mogra

int main(int argc, char** argv) {
  return mogra::bench::GuardedMain("mogra_bench_synth", argc, argv, mogra::Main);
}
