// mogra_bench_learning: the annotator's learning loop at scale (issue 15, point 3: "proposals in
// all takes update within 200 ms for 10,000 clips"), through the real server (AnnotateServer in
// process, an HTTP client), on a database of real takes.
//
// The database: every Bandai Namco dataset 1 take imported, then --clips proposed clips (24
// frames each, spread evenly over every take's frames in proportion to its length, so clips
// overlap as dense example proposals do), all proposed as "walk" at confidence 0.5 (what a rule
// might say), and --confirmed of them (a fixed random choice) confirmed with their take's content.
// Then, each timed as the page sees it (request sent → answer) and as the server measured its
// propagation:
//   first   the first proposal-queue request, which builds the loop (every clip's feature);
//   catch-up the first confirm, which also writes every proposal the catalog had stale (all of
//            them here);
//   confirm  --edits confirms of random proposed clips with the right symbol;
//   correct  --edits corrections: a proposed clip given its right symbol and confirmed (PATCH);
//   relabel  --edits corrections of a confirmed clip to another symbol (PATCH);
//   queue    the proposal queue of one take, ordered by expected gain.
// Afterwards CheckLibrary (what `mogra check` runs) must pass: the annotation log replays to the
// catalog. Exit codes: 0 measured, 1 error or check failed, 2 usage, 77 no corpus.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <httplib.h>
#pragma GCC diagnostic pop

#include "annotate/server/server.h"
#include "bench/bandai_corpus.h"
#include "bench/bench_support.h"
#include "db/check.h"
#include "db/clips.h"
#include "db/import.h"
#include "db/library.h"

namespace mogra::bench {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string samples;
  size_t clips = 10000;
  size_t confirmed = 500;
  size_t edits = 40;
  uint32_t seed = 1;
  std::string keep;  // keep the database here
};

double Ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

struct Timing {
  std::vector<double> request, server;
  std::vector<size_t> changed;
};

void Print(const char* name, Timing t) {
  if (t.request.empty()) return;
  std::sort(t.request.begin(), t.request.end());
  std::sort(t.server.begin(), t.server.end());
  size_t changed = 0, most = 0;
  for (size_t c : t.changed) {
    changed += c;
    most = std::max(most, c);
  }
  const auto q = [](const std::vector<double>& v, double p) {
    return v[std::min(v.size() - 1, static_cast<size_t>(std::ceil(p * double(v.size()))) - 1)];
  };
  std::printf(
      "%-9s %4zu   request ms: median %7.1f p90 %7.1f max %7.1f   propagation ms: median %7.1f "
      "max %7.1f   proposals changed: mean %.1f max %zu\n",
      name, t.request.size(), q(t.request, 0.5), q(t.request, 0.9), t.request.back(),
      q(t.server, 0.5), t.server.back(), double(changed) / double(t.request.size()), most);
}

struct Truth {
  int64_t id;
  std::string symbol;
};

int Run(const Options& options) {
  std::printf("load %s\n", LoadAverage().c_str());
  const fs::path corpus = BandaiDir(options.samples);
  const auto files = BandaiFiles(corpus, [](const std::string& c) { return !c.empty(); });
  if (files.empty()) {
    std::fprintf(stderr, "bench: no Bandai Namco corpus under '%s'\n", options.samples.c_str());
    return kExitSkip;
  }
  const fs::path dir =
      options.keep.empty()
          ? fs::temp_directory_path() / ("mogra-bench-learning-" + std::to_string(::getpid()))
          : fs::path(options.keep);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string db = (dir / "learning.mogra").string();
  std::vector<Truth> truth;
  {
    auto library = Library::Create(db);
    if (!library) return std::fprintf(stderr, "bench: %s\n", library.error().message.c_str()), 1;
    ImportOptions import;
    for (const fs::path& f : files) import.inputs.push_back(f.string());
    const auto start = Clock::now();
    auto imported = ImportFiles(*library, import);
    if (!imported) return std::fprintf(stderr, "bench: %s\n", imported.error().message.c_str()), 1;
    auto takes = library->ListTakes();
    if (!takes) return 1;
    uint64_t frames = 0;
    for (const TakeRecord& t : *takes) frames += t.frames;
    ClipStore store(*library, "bench");
    auto command = store.BeginCommand("bench: proposals");
    if (!command) return 1;
    for (const TakeRecord& t : *takes) {
      const std::string content = ContentAndStyle(t.name).first;
      const auto n = static_cast<size_t>(
          std::lround(double(options.clips) * double(t.frames) / double(frames)));
      constexpr uint32_t kLength = 24;
      if (t.frames <= kLength) continue;
      for (size_t i = 0; i < n; ++i) {
        NewClip clip;
        clip.take_id = t.id;
        clip.first = static_cast<uint32_t>(double(t.frames - kLength) * double(i) / double(n));
        clip.end = clip.first + kLength;
        clip.symbol = "walk";
        clip.confidence = 0.5;
        clip.origin = "bench";
        auto added = store.Add(clip);
        if (!added) return std::fprintf(stderr, "bench: %s\n", added.error().message.c_str()), 1;
        truth.push_back({added->id, content});
      }
    }
    if (!command->Commit()) return 1;
    std::mt19937 rng(options.seed);
    std::shuffle(truth.begin(), truth.end(), rng);
    for (size_t i = 0; i < std::min(options.confirmed, truth.size()); ++i) {
      if (!store.Label(truth[i].id, truth[i].symbol, true)) return 1;
    }
    std::printf("database: %zu takes, %llu frames, %zu clips, %zu confirmed; built in %.1f s\n",
                takes->size(), static_cast<unsigned long long>(frames), truth.size(),
                std::min(options.confirmed, truth.size()), Ms(start) / 1e3);
  }

  AnnotateOptions server_options;
  server_options.db_path = db;
  server_options.port = 0;
  auto server = AnnotateServer::Create(server_options);
  if (!server) return std::fprintf(stderr, "bench: %s\n", server.error().message.c_str()), 1;
  std::thread serving([&] { (*server)->Run(); });
  httplib::Client http("127.0.0.1", (*server)->port());
  http.set_read_timeout(600, 0);
  http.set_tcp_nodelay(true);
  int failures = 0;
  const auto call = [&](const char* method, const std::string& path, const json& body,
                        double& ms) -> json {
    const auto start = Clock::now();
    httplib::Result res = std::string(method) == "GET" ? http.Get(path)
                          : std::string(method) == "POST"
                              ? http.Post(path, body.dump(), "application/json")
                              : http.Patch(path, body.dump(), "application/json");
    ms = Ms(start);
    if (!res || res->status >= 300) {
      ++failures;
      std::fprintf(stderr, "bench: %s %s: %s\n", method, path.c_str(),
                   res ? res->body.c_str() : "no answer");
      return json::object();
    }
    return json::parse(res->body, nullptr, false);
  };
  const auto clip = [&](int64_t id) {
    double ms = 0;
    return call("GET", "/api/clips/" + std::to_string(id), {}, ms);
  };
  double ms = 0.0;
  const json queue = call("GET", "/api/proposals?take=1", {}, ms);
  std::printf("first     queue request (builds the loop: every clip's feature): %.0f ms\n", ms);
  Timing catch_up, confirms, corrections, relabels, queues;
  size_t next = options.confirmed;
  const auto confirm_next = [&](Timing& into) {
    const Truth& t = truth.at(next++);
    const json c = clip(t.id);
    const json out = call("POST", "/api/clips/" + std::to_string(t.id) + "/confirm",
                          {{"row_version", c.value("row_version", 1)}}, ms);
    into.request.push_back(ms);
    into.server.push_back(out["propagation"].value("ms", 0.0));
    into.changed.push_back(out["propagation"].value("changed", size_t{0}));
  };
  confirm_next(catch_up);
  for (size_t i = 0; i < options.edits; ++i) confirm_next(confirms);
  for (size_t i = 0; i < options.edits && next < truth.size(); ++next) {
    const Truth& t = truth[next];
    const json c = clip(t.id);
    if (c.value("symbol", "") == t.symbol) continue;  // a correction: the proposal is wrong
    const json out = call(
        "PATCH", "/api/clips/" + std::to_string(t.id),
        {{"row_version", c.value("row_version", 1)}, {"symbol", t.symbol}, {"confirm", true}}, ms);
    corrections.request.push_back(ms);
    corrections.server.push_back(out["propagation"].value("ms", 0.0));
    corrections.changed.push_back(out["propagation"].value("changed", size_t{0}));
    ++i;
  }
  for (size_t i = 0; i < options.edits && i < options.confirmed; ++i) {
    const Truth& t = truth[i];
    const json c = clip(t.id);
    const json out = call("PATCH", "/api/clips/" + std::to_string(t.id),
                          {{"row_version", c.value("row_version", 1)},
                           {"symbol", t.symbol == "dash" ? "run" : "dash"},
                           {"confirm", true}},
                          ms);
    relabels.request.push_back(ms);
    relabels.server.push_back(out["propagation"].value("ms", 0.0));
    relabels.changed.push_back(out["propagation"].value("changed", size_t{0}));
  }
  for (size_t i = 0; i < options.edits; ++i) {
    call("GET", "/api/proposals?take=" + std::to_string(1 + i % files.size()), {}, ms);
    queues.request.push_back(ms);
    queues.server.push_back(0.0);
    queues.changed.push_back(0);
  }
  (*server)->Stop();
  serving.join();
  Print("catch-up", catch_up);
  Print("confirm", confirms);
  Print("correct", corrections);
  Print("relabel", relabels);
  Print("queue", queues);
  auto library = Library::Open(db);
  if (!library) return 1;
  auto check = CheckLibrary(*library, false);
  const bool consistent = check && check->consistent();
  std::printf("check: %s\n",
              consistent ? "consistent (the annotation log replays)" : "INCONSISTENT");
  std::printf("load %s\n", LoadAverage().c_str());
  if (options.keep.empty()) fs::remove_all(dir);
  return consistent && failures == 0 ? 0 : 1;
}

int Main(int argc, char** argv) {
  Options options;
  options.samples = SampleCorpus(MOGRA_BENCH_SOURCE_DIR);
  CLI::App app{"mogra learning loop: confirm and correction latency on a 10,000-clip database"};
  app.add_option("--samples", options.samples, "corpus root with bandai1/ ($MOGRA_SAMPLES)");
  app.add_option("--clips", options.clips, "proposed clips in the database")
      ->check(CLI::Range(100, 1000000));
  app.add_option("--confirmed", options.confirmed, "of which confirmed before the edits");
  app.add_option("--edits", options.edits, "edits of each kind")->check(CLI::Range(1, 10000));
  app.add_option("--seed", options.seed, "which clips are confirmed");
  app.add_option("--keep", options.keep, "build the database in this directory and keep it");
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
  return mogra::bench::GuardedMain("mogra_bench_learning", argc, argv, mogra::bench::Main);
}
