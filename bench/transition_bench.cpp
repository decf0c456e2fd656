// Transition search benchmark (issues 5 and 21): recall@10 and latency of the chosen search
// (the exact box-tree search below the threshold, FLANN k-means tree above; the threshold has no
// limit by default) against brute force (the naive row-major loop, and the flat scan of every
// leaf), on the sample corpus, on SYNTHETIC jittered copies of it and on re-cut real clips (10×,
// 100×, 1000× with --huge), per-symbol and global+filter; every FLANN structure, the autotuned
// index included, compared at 10× and 100×; the exhaustive threshold measured; the
// consecutive-clip sanity check.
//
//   mogra_bench_transitions [--db lib.mogra] [--samples DIR] [--quick] [--huge] [--json]
//
// Without --db it builds a database in a temporary directory with the mogra binary beside it
// (init, import the corpus, segment --all --method contacts), as scripts/demo.sh does. Exit 77
// when the corpus is missing (CTest: skipped). Every figure row carries the load average.
#include <time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "bench/bench_support.h"
#include "bench/jittered_boundaries.h"
#include "body/body_joints.h"
#include "db/library.h"
#include "synth/transition_index.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr uint32_t kK = 10;

double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

int Run(const std::string& command) {
  std::fprintf(stderr, "bench: %s\n", command.c_str());
  return std::system((command + " > /dev/null").c_str());
}

struct QueryStats {
  double recall = 0.0;
  double micros = 0.0;  // mean per query
  size_t queries = 0;
};

// Queries: every row's end (next) under `symbol_of_row` (own symbol) or any symbol.
enum class Scope { kOwnSymbol, kAnySymbol };

using Answers = std::vector<std::vector<int64_t>>;

// Per-query times are the bench thread's CPU time (CLOCK_THREAD_CPUTIME_ID), not wall time: the
// team's 2-core machine runs builds beside the bench (load 2-8), and wall time then measures the
// scheduler's share, not the search. The load average is printed beside every row all the same.
double ThreadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + double(t.tv_nsec) * 1e-9;
}

// Every query row's k best (own symbol or any symbol) with `mode` and `filter`; `micros` gets
// the mean CPU time per query. The answers go to storage sized before the timed loop, so the
// loop times the queries and a copy of k ids, nothing else.
Answers Answer(const TransitionIndex& index, const std::vector<uint32_t>& rows, Scope scope,
               SearchMode mode, SymbolFilter filter, double* micros, int checks = 0) {
  std::vector<int64_t> ids(rows.size() * kK, 0);
  std::vector<uint32_t> counts(rows.size(), 0);
  std::vector<Transition> out(kK);
  TransitionScratch scratch;
  QueryOptions query;
  query.mode = mode;
  query.filter = filter;
  query.checks = checks;
  const double start = ThreadSeconds();
  for (size_t i = 0; i < rows.size(); ++i) {
    const int32_t symbol =
        scope == Scope::kOwnSymbol ? int32_t(index.clip(rows[i]).symbol) : kAnySymbol;
    auto n = index.NextOfRow(rows[i], symbol, out, scratch, query);
    counts[i] = uint32_t(*n);
    for (size_t j = 0; j < *n; ++j) ids[i * kK + j] = out[j].clip_id;
  }
  if (micros) *micros = (ThreadSeconds() - start) * 1e6 / double(rows.size());
  Answers answers(rows.size());
  for (size_t i = 0; i < rows.size(); ++i)
    answers[i].assign(ids.begin() + long(i * kK), ids.begin() + long(i * kK + counts[i]));
  return answers;
}

// The brute force the scan replaces: a row-major loop over the candidates, TransitionCost and a
// sorted top-k; its answers equal the scan's (checked in the unit tests), only its time counts.
double NaiveMicros(const TransitionIndex& index, const std::vector<uint32_t>& rows) {
  std::vector<Transition> out(kK);
  const double start = ThreadSeconds();
  size_t sink = 0;
  for (uint32_t row : rows) {
    const auto [first, last] = index.SymbolRows(index.clip(row).symbol);
    const float* q = index.end(row).data();
    size_t n = 0;
    for (uint32_t r = first; r < last; ++r) {
      OfferTransition(out, n, {r, index.clip(r).clip_id, TransitionCost(q, index.start(r).data())});
    }
    sink += n;
  }
  const double micros = (ThreadSeconds() - start) * 1e6 / double(rows.size());
  return sink > 0 ? micros : 0.0;
}

double Recall(const Answers& got, const Answers& truth) {
  size_t hit = 0, total = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    const std::set<int64_t> want(truth[i].begin(), truth[i].end());
    for (int64_t id : got[i]) hit += want.count(id);
    total += want.size();
  }
  return total ? double(hit) / double(total) : 1.0;
}

QueryStats Measure(const TransitionIndex& index, const std::vector<uint32_t>& rows, Scope scope,
                   SearchMode mode, SymbolFilter filter, const Answers& truth, int checks = 0) {
  QueryStats stats;
  const Answers got = Answer(index, rows, scope, mode, filter, &stats.micros, checks);
  stats.queries = rows.size();
  stats.recall = Recall(got, truth);
  return stats;
}

double Megabytes(size_t bytes) {
  return double(bytes) / (1024.0 * 1024.0);
}

// The corpus' boundaries `copies` times, each copy jittered (jittered_boundaries.h); ids 1, 2, ….
BoundarySet Jittered(const BoundarySet& base, uint32_t copies, uint32_t seed) {
  int64_t next_id = 1;
  return bench::JitteredBoundaries(base, copies, seed,
                                   [&](uint32_t, const BoundaryClip&) { return next_id++; });
}

// REAL motion, re-cut: every labelled clip of the corpus `copies` times, its start and its end
// each moved by a uniform draw of up to a quarter of its length (at least 2 frames remain, inside
// the take), and the boundary features computed from the take's own frames at the new cuts. This
// is how the synthesiser splices: it cuts clips from takes at frames near their labels, and its
// trimmed variants share a start and end earlier. Copy 0 is the clip itself. Unlike jittered
// copies, neighbours are real poses of the same take a few frames apart, and a take of F frames
// has at most F distinct starts: at 1000 copies most starts repeat (ties, broken by clip id).
Result<BoundarySet> Respliced(Library& library, const BoundarySet& base, uint32_t copies,
                              uint32_t seed) {
  BoundarySet out;
  out.feature_options = base.feature_options;
  out.symbols = base.symbols;
  std::map<int64_t, std::vector<const BoundaryClip*>> per_take;
  for (const BoundaryClip& clip : base.clips) per_take[clip.take_id].push_back(&clip);
  std::mt19937 rng(seed);
  int64_t next_id = 1;
  std::vector<ClipRange> ranges;
  for (const auto& [take_id, clips] : per_take) {
    auto take = library.LoadTake(take_id);
    if (!take) return take.error();
    auto joints = FindBodyJoints(take->skeleton);
    if (!joints) return joints.error();
    const auto frames = static_cast<int64_t>(take->motion.frame_count());
    ranges.clear();
    for (const BoundaryClip* clip : clips) {
      const int64_t length = int64_t{clip->end} - clip->first;
      std::uniform_int_distribution<int64_t> shift(-length / 4, length / 4);
      for (uint32_t c = 0; c < copies; ++c) {
        int64_t first = clip->first, end = clip->end;
        if (c > 0) {
          first = std::clamp<int64_t>(first + shift(rng), 0, frames - 2);
          end = std::clamp<int64_t>(end + shift(rng), first + 2, frames);
        }
        ranges.push_back({uint32_t(first), uint32_t(end)});
        BoundaryClip copy = *clip;
        copy.clip_id = next_id++;
        copy.first = uint32_t(first);
        copy.end = uint32_t(end);
        out.clips.push_back(copy);
      }
    }
    const size_t at = out.starts.size();
    out.starts.resize(at + ranges.size() * kBoundaryDimension);
    out.ends.resize(at + ranges.size() * kBoundaryDimension);
    MOGRA_TRY(ComputeBoundaryFeatures(*take, *joints, ranges, base.feature_options,
                                      std::span(out.starts).subspan(at),
                                      std::span(out.ends).subspan(at)));
  }
  return out;
}

std::vector<uint32_t> SampleRows(size_t n, size_t count, uint32_t seed) {
  std::vector<uint32_t> rows(n);
  for (size_t i = 0; i < n; ++i) rows[i] = uint32_t(i);
  if (count >= n) return rows;
  std::mt19937 rng(seed);
  std::shuffle(rows.begin(), rows.end(), rng);
  rows.resize(count);
  return rows;
}

int Main(int argc, char** argv) {
  CLI::App app{"Transition index benchmark: recall@10, latency, speed-up, scaling"};
  std::string db, samples;
  bool quick = false, json = false, huge = false, structures = true;
  app.add_option("--db", db, "An existing database with labelled clips");
  app.add_option("--samples", samples, "Sample corpus (default $MOGRA_SAMPLES or ../shared/mocap)");
  app.add_flag("--quick", quick, "10x scale only, fewer queries, no structure sweep (smoke test)");
  app.add_flag("--huge", huge, "Also the 1000x scale (1.1 million clips; minutes, ~2 GB)");
  app.add_flag("!--no-structures", structures, "Skip the FLANN structure comparison");
  std::vector<uint32_t> only_copies;
  app.add_option("--copies", only_copies, "Only these scales in the scaling table (e.g. 100)");
  bool scaling_only = false;
  app.add_flag("--scaling-only", scaling_only,
               "Only the scaling table (section 5: jittered copies and re-cut clips)");
  app.add_flag("--json", json, "Also print the figures as JSON");
  CLI11_PARSE(app, argc, argv);

  fs::path temp;
  if (db.empty()) {
    if (samples.empty()) samples = bench::SampleCorpus(MOGRA_BENCH_SOURCE_DIR);
    if (!fs::is_directory(samples)) {
      std::fprintf(stderr, "bench: no sample corpus at '%s'\n", samples.c_str());
      return 77;
    }
    temp = fs::temp_directory_path() / ("mogra-bench-transitions-" + std::to_string(::getpid()));
    fs::remove_all(temp);
    fs::create_directories(temp);
    db = (temp / "bench.mogra").string();
    const std::string mogra = bench::SelfDirectory() + "/mogra";
    if (Run(mogra + " init " + db) != 0 || Run(mogra + " --db " + db + " import " + samples) != 0 ||
        Run(mogra + " --db " + db + " segment --all --method contacts") != 0) {
      // segment exits 1 when some takes have no legs (the MocapBank sample has none): fine.
    }
  }
  auto library = Library::Open(db);
  if (!library) {
    std::fprintf(stderr, "bench: %s\n", library.error().message.c_str());
    return 1;
  }
  auto start = Clock::now();
  auto set = CollectBoundaries(*library);
  if (!set) {
    std::fprintf(stderr, "bench: %s\n", set.error().message.c_str());
    return 1;
  }
  const double collect_seconds = Since(start);
  const BoundarySet base = *set;
  nlohmann::json report;
  std::printf(
      "transition index benchmark (%s build), %zu labelled clips of %zu symbols, "
      "boundary features in %.2f s (incl. loading the takes)\n",
      MOGRA_BENCH_BUILD_TYPE, base.clips.size(), base.symbols.size(), collect_seconds);
  report["clips"] = base.clips.size();
  report["collect_seconds"] = collect_seconds;

  const TransitionIndexOptions defaults;
  const size_t queries = quick ? 100 : 1000;

  // 1. The corpus: every clip end as a query.
  if (!scaling_only) {
    auto index = TransitionIndex::Build(base, defaults);
    const std::vector<uint32_t> rows = SampleRows(index->size(), SIZE_MAX, 1);
    double brute_own = 0, brute_any = 0;
    const Answers truth_own = Answer(*index, rows, Scope::kOwnSymbol, SearchMode::kBruteForce,
                                     SymbolFilter::kPerSymbolIndex, &brute_own);
    const Answers truth_any = Answer(*index, rows, Scope::kAnySymbol, SearchMode::kBruteForce,
                                     SymbolFilter::kPerSymbolIndex, &brute_any);
    const double naive = NaiveMicros(*index, rows);
    const QueryStats chosen = Measure(*index, rows, Scope::kOwnSymbol, SearchMode::kAuto,
                                      SymbolFilter::kPerSymbolIndex, truth_own);
    std::printf(
        "\n1. every clip end as a query (%zu), k = %u, own symbol: row-major brute force %.2f us, "
        "flat scan %.2f us, chosen search %.2f us (recall %.4f); any symbol: flat scan %.2f us "
        "[load %s]\n",
        rows.size(), kK, naive, brute_own, chosen.micros, chosen.recall, brute_any,
        bench::LoadAverage().c_str());
    report["corpus"] = {{"naive_us", naive},          {"scan_us", brute_own},
                        {"chosen_us", chosen.micros}, {"chosen_recall", chosen.recall},
                        {"any_scan_us", brute_any},   {"load", bench::LoadAverage()}};
  }

  // 2. Sanity: consecutive clips of one take, A = [a, b) then B = [b, c).
  if (!scaling_only) {
    auto index = TransitionIndex::Build(base, defaults);
    size_t pairs = 0, top1 = 0, first = 0;
    double worst = 0.0;
    for (uint32_t a = 0; a < index->size(); ++a) {
      for (uint32_t b = 0; b < index->size(); ++b) {
        const BoundaryClip &ca = index->clip(a), &cb = index->clip(b);
        if (ca.take_id != cb.take_id || ca.end != cb.first) continue;
        const float cost = index->Cost(a, b);
        size_t better = 0;
        for (uint32_t o = 0; o < index->size(); ++o) better += index->Cost(a, o) < cost;
        const double rank = double(better + 1) / double(index->size());
        ++pairs;
        top1 += rank <= 0.01;
        first += better == 0;
        worst = std::max(worst, rank);
      }
    }
    std::printf(
        "\n2. consecutive clips A->B of one take: %zu pairs; cost(A->B) ranks first for %zu, "
        "in the top 1%% for %zu (%.1f%%); worst rank %.2f%% of %zu candidates\n",
        pairs, first, top1, pairs ? 100.0 * top1 / pairs : 0.0, 100.0 * worst, index->size());
    report["consecutive"] = {
        {"pairs", pairs}, {"first", first}, {"top1pct", top1}, {"worst_rank", worst}};
  }

  // 3. FLANN structures at 10x and 100x (every range on FLANN: threshold 0): for each, the
  // fewest checks (doubling from 32) that reach per-symbol recall@10 >= 0.95.
  if (structures && !quick && !scaling_only) {
    struct Candidate {
      const char* name;
      FlannAlgorithm algorithm;
      int trees, branching;
    };
    const std::vector<Candidate> candidates = {
        {"kd forest, 4 trees", FlannAlgorithm::kKdForest, 4, 0},
        {"kd forest, 8 trees", FlannAlgorithm::kKdForest, 8, 0},
        {"kd forest, 16 trees", FlannAlgorithm::kKdForest, 16, 0},
        {"k-means, branching 16", FlannAlgorithm::kKMeansTree, 0, 16},
        {"k-means, branching 32", FlannAlgorithm::kKMeansTree, 0, 32},
        {"k-means, branching 64", FlannAlgorithm::kKMeansTree, 0, 64},
        {"autotuned, precision 0.95", FlannAlgorithm::kAutotuned, 0, 0}};
    std::printf(
        "\n3. FLANN structures on SYNTHETIC jittered copies, %zu sampled queries (own symbol), "
        "k = %u: fewest checks reaching recall@10 >= 0.95\n",
        queries, kK);
    std::printf("%6s %8s | %-24s %8s %7s %8s %8s %9s | %s\n", "copies", "clips", "structure",
                "build s", "checks", "recall", "us", "exact us", "load");
    for (uint32_t copies : {10u, 100u}) {
      const BoundarySet jittered = Jittered(base, copies, 7 + copies);
      TransitionIndexOptions scan_options;
      auto scan_index = TransitionIndex::Build(jittered, scan_options);
      const std::vector<uint32_t> rows = SampleRows(scan_index->size(), queries, 3);
      double brute = 0;
      const Answers truth = Answer(*scan_index, rows, Scope::kOwnSymbol, SearchMode::kAuto,
                                   SymbolFilter::kPerSymbolIndex, &brute);
      for (const Candidate& c : candidates) {
        TransitionIndexOptions o;
        o.algorithm = c.algorithm;
        o.trees = c.trees;
        o.branching = c.branching;
        o.exhaustive_threshold = 0;
        start = Clock::now();
        auto index = TransitionIndex::Build(jittered, o);
        const double build = Since(start);
        QueryStats per;
        int checks = 32;
        if (c.algorithm == FlannAlgorithm::kAutotuned) {  // its own tuned checks
          per = Measure(*index, rows, Scope::kOwnSymbol, SearchMode::kIndex,
                        SymbolFilter::kPerSymbolIndex, truth);
          checks = -2;  // FLANN_CHECKS_AUTOTUNED
        }
        for (; c.algorithm != FlannAlgorithm::kAutotuned && checks <= 8192; checks *= 2) {
          per = Measure(*index, rows, Scope::kOwnSymbol, SearchMode::kIndex,
                        SymbolFilter::kPerSymbolIndex, truth, checks);
          if (per.recall >= 0.95) break;
        }
        std::printf("%6u %8zu | %-24s %8.2f %7d %8.4f %8.1f %9.1f | %s\n", copies, index->size(),
                    c.name, build, checks, per.recall, per.micros, brute,
                    bench::LoadAverage().c_str());
        report["structures"].push_back({{"copies", copies},
                                        {"structure", c.name},
                                        {"build_seconds", build},
                                        {"checks", checks},
                                        {"recall", per.recall},
                                        {"us", per.micros},
                                        {"brute_us", brute}});
      }
    }
  }

  // 4. The exhaustive threshold: one symbol of n rows (jittered copies), the exact search against
  // the FLANN k-means tree with its per-size budget. The threshold is the largest size at which
  // the exact search is still faster (or FLANN misses recall 0.95), and "no limit" when it wins at
  // every size; TransitionIndexOptions' default (kMeasuredExhaustiveThreshold) is set from it.
  if (!scaling_only) {
    std::printf(
        "\n4. exhaustive threshold: one symbol of n rows, %zu sampled queries, k = %u; the exact "
        "search (and every row's cost) against FLANN %s (per-size checks)\n",
        queries, kK, FlannAlgorithmName(defaults.algorithm));
    std::printf("%8s %7s %9s %9s %9s %8s | %s\n", "rows", "checks", "exact us", "scan us",
                "flann us", "recall", "load");
    uint32_t threshold = 0;
    bool exact_always = true;
    const std::vector<uint32_t> sizes =
        quick ? std::vector<uint32_t>{1024, 8192}
              : std::vector<uint32_t>{512,   1024,  2048,  4096,   8192,
                                      16384, 32768, 65536, 131072, 262144};
    for (uint32_t n : sizes) {
      BoundarySet one =
          Jittered(base, uint32_t((n + base.clips.size() - 1) / base.clips.size()), 11 + n);
      one.symbols = {"all"};
      one.clips.resize(n);
      one.starts.resize(size_t{n} * kBoundaryDimension);
      one.ends.resize(size_t{n} * kBoundaryDimension);
      for (BoundaryClip& c : one.clips) c.symbol = 0;
      TransitionIndexOptions o = defaults;
      o.exhaustive_threshold = 0;
      auto index = TransitionIndex::Build(one, o);
      const std::vector<uint32_t> rows = SampleRows(index->size(), queries, 5);
      double scan = 0, exact = 0;
      const Answers truth = Answer(*index, rows, Scope::kOwnSymbol, SearchMode::kBruteForce,
                                   SymbolFilter::kPerSymbolIndex, &scan);
      // kAuto with threshold 0 would ask FLANN: the exact search is what an index of threshold
      // "no limit" answers with, over the same rows.
      TransitionIndexOptions exact_options = defaults;
      exact_options.exhaustive_threshold = std::numeric_limits<uint32_t>::max();
      auto exact_index = TransitionIndex::Build(one, exact_options);
      Answer(*exact_index, rows, Scope::kOwnSymbol, SearchMode::kAuto,
             SymbolFilter::kPerSymbolIndex, &exact);
      const QueryStats flann = Measure(*index, rows, Scope::kOwnSymbol, SearchMode::kIndex,
                                       SymbolFilter::kPerSymbolIndex, truth);
      const bool exact_wins = exact <= flann.micros || flann.recall < 0.95;
      if (exact_wins && exact_always) threshold = n;
      exact_always = exact_always && exact_wins;
      std::printf("%8u %7d %9.1f %9.1f %9.1f %8.4f | %s\n", n, o.ChecksFor(n), exact, scan,
                  flann.micros, flann.recall, bench::LoadAverage().c_str());
      report["threshold_sizes"].push_back({{"rows", n},
                                           {"exact_us", exact},
                                           {"scan_us", scan},
                                           {"flann_us", flann.micros},
                                           {"flann_recall", flann.recall}});
    }
    if (exact_always) {
      std::printf(
          "measured exhaustive threshold: no limit (the exact search is faster than FLANN at "
          "every size measured, up to %u rows); compiled default %u\n",
          sizes.back(), kMeasuredExhaustiveThreshold);
    } else {
      std::printf(
          "measured exhaustive threshold: %u rows (the largest size up to which the exact search "
          "is faster, or FLANN misses recall 0.95); compiled default %u\n",
          threshold, kMeasuredExhaustiveThreshold);
    }
    report["measured_threshold"] = exact_always ? std::numeric_limits<uint32_t>::max() : threshold;
  }

  // 5. The scaling table with the default options (the chosen search), on jittered copies and
  // on re-cut real motion (Respliced).
  std::printf(
      "\n5. scaling, %zu sampled queries (own symbol), k = %u, default options (threshold %u, "
      "FLANN %s). SYNTHETIC jitter: the corpus' boundaries copied with 5%% jitter; RECUT: every "
      "labelled clip cut again at moved frames of its take\n",
      queries, kK, defaults.exhaustive_threshold, FlannAlgorithmName(defaults.algorithm));
  std::printf("%-7s %6s %8s %8s %8s | %8s %8s | %-34s | %-25s | %s\n", "set", "copies", "clips",
              "build s", "MB", "naive us", "scan us", "per-symbol: us  x scan  x naive  recall",
              "global+filter: us x recall", "load");
  std::vector<uint32_t> scales =
      quick ? std::vector<uint32_t>{10} : std::vector<uint32_t>{1, 10, 100};
  if (huge) scales.push_back(1000);
  if (!only_copies.empty()) scales = only_copies;
  for (const bool recut : {false, true}) {
    if (recut && quick) break;
    for (uint32_t copies : scales) {
      Result<BoundarySet> made = recut ? Respliced(*library, base, copies, 13 + copies)
                                       : Result<BoundarySet>(Jittered(base, copies, 7 + copies));
      if (!made) {
        std::fprintf(stderr, "bench: %s\n", made.error().message.c_str());
        return 1;
      }
      start = Clock::now();
      auto index = TransitionIndex::Build(std::move(*made), defaults);
      const double build = Since(start);
      const std::vector<uint32_t> rows = SampleRows(index->size(), queries, 3);
      double brute = 0;
      const Answers truth = Answer(*index, rows, Scope::kOwnSymbol, SearchMode::kBruteForce,
                                   SymbolFilter::kPerSymbolIndex, &brute);
      const double naive = NaiveMicros(*index, rows);
      const QueryStats per = Measure(*index, rows, Scope::kOwnSymbol, SearchMode::kAuto,
                                     SymbolFilter::kPerSymbolIndex, truth);
      const QueryStats global = Measure(*index, rows, Scope::kOwnSymbol, SearchMode::kAuto,
                                        SymbolFilter::kGlobalPostFilter, truth);
      const char* set_name = recut ? "recut" : "jitter";
      std::printf(
          "%-7s %6u %8zu %8.2f %8.1f | %8.1f %8.1f | %7.1f %6.1fx %7.1fx %8.4f | %7.1f %6.1fx "
          "%8.4f | %s\n",
          set_name, copies, index->size(), build, Megabytes(index->MemoryBytes()), naive, brute,
          per.micros, brute / per.micros, naive / per.micros, per.recall, global.micros,
          brute / global.micros, global.recall, bench::LoadAverage().c_str());
      report["scale"].push_back(
          {{"set", set_name},
           {"copies", copies},
           {"clips", index->size()},
           {"build_seconds", build},
           {"memory_bytes", index->MemoryBytes()},
           {"naive_us", naive},
           {"scan_us", brute},
           {"per_symbol", {{"recall", per.recall}, {"us", per.micros}}},
           {"global_post_filter", {{"recall", global.recall}, {"us", global.micros}}},
           {"load", bench::LoadAverage()}});
    }
  }
  if (json) std::printf("%s\n", report.dump(2).c_str());
  if (!temp.empty()) fs::remove_all(temp);
  return 0;
}

}  // namespace
}  // namespace mogra

int main(int argc, char** argv) {
  return mogra::bench::GuardedMain("mogra_bench_transitions", argc, argv, mogra::Main);
}
