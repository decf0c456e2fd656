// Transition index benchmark (issue 5): recall@10 of FLANN against exact search over every clip
// boundary of the sample corpus, query latency and the speed-up over brute force, per-symbol
// indexes against one global index with post-filtering, the consecutive-clip sanity check, and
// a SYNTHETIC scale test (the corpus' boundaries duplicated 10× and 100× with jitter).
//
//   mogra_bench_transitions [--db lib.mogra] [--samples DIR] [--quick] [--json]
//
// Without --db it builds a database in a temporary directory with the mogra binary beside it
// (init, import the corpus, segment --all --method contacts), as scripts/demo.sh does. Exit 77
// when the corpus is missing (CTest: skipped).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "bench/bench_support.h"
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

std::string SelfDirectory() {
  std::error_code ec;
  return fs::read_symlink("/proc/self/exe", ec).parent_path().string();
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

std::vector<std::vector<int64_t>> Exact(const TransitionIndex& index,
                                        const std::vector<uint32_t>& rows, Scope scope,
                                        double* micros) {
  std::vector<std::vector<int64_t>> truth(rows.size());
  std::vector<Transition> out(kK);
  TransitionScratch scratch;
  QueryOptions query;
  query.mode = SearchMode::kBruteForce;
  const auto start = Clock::now();
  for (size_t i = 0; i < rows.size(); ++i) {
    const int32_t symbol =
        scope == Scope::kOwnSymbol ? int32_t(index.clip(rows[i]).symbol) : kAnySymbol;
    auto n = index.NextOfRow(rows[i], symbol, out, scratch, query);
    for (size_t j = 0; j < *n; ++j) truth[i].push_back(out[j].clip_id);
  }
  if (micros) *micros = Since(start) * 1e6 / double(rows.size());
  return truth;
}

QueryStats Measure(const TransitionIndex& index, const std::vector<uint32_t>& rows, Scope scope,
                   SymbolFilter filter, const std::vector<std::vector<int64_t>>& truth) {
  std::vector<Transition> out(kK);
  TransitionScratch scratch;
  QueryOptions query;
  query.mode = SearchMode::kIndex;
  query.filter = filter;
  std::vector<std::vector<int64_t>> got(rows.size());
  const auto start = Clock::now();
  for (size_t i = 0; i < rows.size(); ++i) {
    const int32_t symbol =
        scope == Scope::kOwnSymbol ? int32_t(index.clip(rows[i]).symbol) : kAnySymbol;
    auto n = index.NextOfRow(rows[i], symbol, out, scratch, query);
    for (size_t j = 0; j < *n; ++j) got[i].push_back(out[j].clip_id);
  }
  QueryStats stats;
  stats.micros = Since(start) * 1e6 / double(rows.size());
  stats.queries = rows.size();
  size_t hit = 0, total = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::set<int64_t> want(truth[i].begin(), truth[i].end());
    for (int64_t id : got[i]) hit += want.count(id);
    total += want.size();
  }
  stats.recall = total ? double(hit) / double(total) : 1.0;
  return stats;
}

// The corpus' boundaries `copies` times, each copy jittered by 5% of each dimension's spread.
BoundarySet Jittered(const BoundarySet& base, uint32_t copies, uint32_t seed) {
  BoundarySet out;
  out.feature_options = base.feature_options;
  out.symbols = base.symbols;
  const size_t n = base.clips.size();
  std::vector<double> sd(kBoundaryDimension, 0.0);
  for (const std::vector<float>* m : {&base.starts, &base.ends}) {
    for (uint32_t d = 0; d < kBoundaryDimension; ++d) {
      double s = 0, s2 = 0;
      for (size_t r = 0; r < n; ++r) s += (*m)[r * kBoundaryDimension + d];
      for (size_t r = 0; r < n; ++r) {
        const double x = (*m)[r * kBoundaryDimension + d] - s / double(n);
        s2 += x * x;
      }
      sd[d] = std::max(sd[d], std::sqrt(s2 / double(n)));
    }
  }
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  int64_t next_id = 1;
  for (uint32_t c = 0; c < copies; ++c) {
    for (size_t r = 0; r < n; ++r) {
      BoundaryClip clip = base.clips[r];
      clip.clip_id = next_id++;
      out.clips.push_back(clip);
      for (uint32_t d = 0; d < kBoundaryDimension; ++d) {
        const float j = c == 0 ? 0.0f : 0.05f * float(sd[d]);
        out.starts.push_back(base.starts[r * kBoundaryDimension + d] + j * noise(rng));
        out.ends.push_back(base.ends[r * kBoundaryDimension + d] + j * noise(rng));
      }
    }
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
  bool quick = false, json = false;
  app.add_option("--db", db, "An existing database with labelled clips");
  app.add_option("--samples", samples, "Sample corpus (default $MOGRA_SAMPLES or ../shared/mocap)");
  app.add_flag("--quick", quick, "One FLANN setting, 10x scale only, fewer queries (smoke test)");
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
    const std::string mogra = SelfDirectory() + "/mogra";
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

  // 1. Recall@10 and latency on every clip boundary, sweeping FLANN's parameters.
  TransitionIndexOptions defaults;
  std::vector<std::pair<int, int>> sweep = {{1, 64},  {4, 64},  {4, 128}, {4, 256},
                                            {8, 256}, {4, 512}, {16, 512}};
  if (quick) sweep = {{defaults.trees, defaults.checks}};
  {
    auto exact_index = TransitionIndex::Build(base, defaults);
    const std::vector<uint32_t> rows = SampleRows(exact_index->size(), SIZE_MAX, 1);
    double brute_own = 0, brute_any = 0;
    const auto truth_own = Exact(*exact_index, rows, Scope::kOwnSymbol, &brute_own);
    const auto truth_any = Exact(*exact_index, rows, Scope::kAnySymbol, &brute_any);
    std::printf(
        "\n1. every clip end as a query (%zu), k = %u; brute force: %.1f us (own symbol), "
        "%.1f us (any symbol)\n",
        rows.size(), kK, brute_own, brute_any);
    std::printf("%6s %6s | %-28s | %-28s | %-20s\n", "trees", "checks", "per-symbol: recall  us  x",
                "global+filter: recall  us  x", "any symbol: recall us");
    report["brute_us"] = {{"own_symbol", brute_own}, {"any_symbol", brute_any}};
    for (const auto& [trees, checks] : sweep) {
      TransitionIndexOptions o;
      o.trees = trees;
      o.checks = checks;
      auto index = TransitionIndex::Build(base, o);
      const QueryStats per =
          Measure(*index, rows, Scope::kOwnSymbol, SymbolFilter::kPerSymbolIndex, truth_own);
      const QueryStats global =
          Measure(*index, rows, Scope::kOwnSymbol, SymbolFilter::kGlobalPostFilter, truth_own);
      const QueryStats any =
          Measure(*index, rows, Scope::kAnySymbol, SymbolFilter::kPerSymbolIndex, truth_any);
      std::printf("%6d %6d | %8.4f %8.1f %6.1fx | %8.4f %8.1f %6.1fx | %8.4f %8.1f\n", trees,
                  checks, per.recall, per.micros, brute_own / per.micros, global.recall,
                  global.micros, brute_own / global.micros, any.recall, any.micros);
      report["sweep"].push_back(
          {{"trees", trees},
           {"checks", checks},
           {"per_symbol", {{"recall", per.recall}, {"us", per.micros}}},
           {"global_post_filter", {{"recall", global.recall}, {"us", global.micros}}},
           {"any_symbol", {{"recall", any.recall}, {"us", any.micros}}}});
    }
  }

  // 2. Sanity: consecutive clips of one take, A = [a, b) then B = [b, c).
  {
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

  // 3. SYNTHETIC scale test: jittered copies of the corpus' boundaries. For each size, the
  // default FLANN setting and then the fewest checks (doubling) that reach recall@10 >= 0.95.
  std::printf(
      "\n3. SYNTHETIC scale test: the corpus' boundaries duplicated with 5%% jitter, "
      "%s queries (own symbol), k = %u, trees %d\n",
      quick ? "100 sampled" : "1000 sampled", kK, defaults.trees);
  std::printf("%6s %8s %8s %10s | %7s %-28s | %-26s\n", "copies", "clips", "build s", "brute us",
              "checks", "per-symbol: recall  us  x", "global+filter: recall  us");
  std::vector<uint32_t> scales =
      quick ? std::vector<uint32_t>{10} : std::vector<uint32_t>{1, 10, 100};
  for (uint32_t copies : scales) {
    TransitionIndexOptions o = defaults;
    for (;;) {
      start = Clock::now();
      auto index = TransitionIndex::Build(Jittered(base, copies, 7 + copies), o);
      const double build = Since(start);
      const std::vector<uint32_t> rows = SampleRows(index->size(), quick ? 100 : 1000, 3);
      double brute = 0;
      const auto truth = Exact(*index, rows, Scope::kOwnSymbol, &brute);
      const QueryStats per =
          Measure(*index, rows, Scope::kOwnSymbol, SymbolFilter::kPerSymbolIndex, truth);
      const QueryStats global =
          Measure(*index, rows, Scope::kOwnSymbol, SymbolFilter::kGlobalPostFilter, truth);
      std::printf("%6u %8zu %8.3f %10.1f | %7d %8.4f %8.1f %7.1fx | %8.4f %8.1f\n", copies,
                  index->size(), build, brute, o.checks, per.recall, per.micros, brute / per.micros,
                  global.recall, global.micros);
      report["scale"].push_back(
          {{"copies", copies},
           {"clips", index->size()},
           {"checks", o.checks},
           {"build_seconds", build},
           {"brute_us", brute},
           {"per_symbol", {{"recall", per.recall}, {"us", per.micros}}},
           {"global_post_filter", {{"recall", global.recall}, {"us", global.micros}}}});
      if (per.recall >= 0.95 || o.checks >= 16384 || quick) break;
      o.checks *= 2;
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
