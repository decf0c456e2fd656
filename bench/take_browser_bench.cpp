// Takes at scale (issue 15): builds a database of many small synthetic takes, sessions and
// performers set by `takes meta`'s CSV path, a quarter each unlabelled, with proposals, confirmed
// and valid by the basketball grammar, confirmed and invalid; then times the take listing
// (db/take_listing.h) as the take browser asks for it. The HTTP sizes and the page load:
// bench/take_browser.mjs (which builds its database with --make-db).
//
//   mogra_bench_takes --make-db DIR [--takes 10000]   build the database, print what it took
//   mogra_bench_takes --db DIR [--reps 20]              time the listing queries
//   mogra_bench_takes [--takes N]                       both, in a temporary directory
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bench/bench_support.h"
#include "db/clips.h"
#include "db/import.h"
#include "db/library.h"
#include "db/take_listing.h"
#include "db/take_metadata.h"
#include "grammars/mg_reader.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace mogra::bench {
namespace {

constexpr int kTakesPerSession = 400;
constexpr int kPerformersPerSession = 4;
constexpr uint32_t kFrames = 30;

// CPU seconds of this process: what a query costs whatever else the machine runs.
double CpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// A two-joint stick figure (centimetres); every file differs (its own take).
std::string SyntheticBvh(int n) {
  std::string text =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n  JOINT Spine\n  {\n    OFFSET 0 45 0\n    CHANNELS 3 "
      "Zrotation Xrotation Yrotation\n    End Site\n    {\n      OFFSET 0 30 0\n    }\n  }\n}\n"
      "MOTION\nFrames: " +
      std::to_string(kFrames) + "\nFrame Time: 0.033333\n";
  for (uint32_t f = 0; f < kFrames; ++f) {
    // A figure about 1.7 m tall leaning through the take; n / 1000 degrees makes each file its own.
    text += "0 95 " + std::to_string(f) + " 0 0 0 " + std::to_string(n / 1000.0) + " " +
            std::to_string(f % 7) + " 0\n";
  }
  return text;
}

int MakeDatabase(const std::string& db, int takes) {
  const auto start = Clock::now();
  const fs::path files = fs::path(db).parent_path() / (fs::path(db).filename().string() + ".bvh");
  fs::remove_all(files);
  std::vector<std::string> inputs;
  for (int n = 0; n < takes; ++n) {
    const int session = n / kTakesPerSession;
    char name[64];
    std::snprintf(name, sizeof name, "s%02d/take_%05d.bvh", session + 1, n + 1);
    const fs::path path = files / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << SyntheticBvh(n);
    inputs.push_back(path.string());
  }
  const double write_s = Seconds(start);
  auto library = Library::Create(db);
  if (!library) return std::fprintf(stderr, "%s\n", library.error().message.c_str()), 1;
  ImportOptions import;
  import.inputs = inputs;
  import.jobs = 2;
  auto imported = ImportFiles(*library, import);
  if (!imported) return std::fprintf(stderr, "%s\n", imported.error().message.c_str()), 1;
  if (imported->failed) return std::fprintf(stderr, "%zu imports failed\n", imported->failed), 1;
  const double import_s = Seconds(start) - write_s;

  // Sessions, performers and dates, through the CSV reader `mogra takes meta` uses.
  std::string csv = "file,session,performer,date\n";
  for (int n = 0; n < takes; ++n) {
    const int session = n / kTakesPerSession;
    const int performer = (n % kTakesPerSession) * kPerformersPerSession / kTakesPerSession;
    char row[160];
    std::snprintf(row, sizeof row, "s%02d/take_%05d.bvh,session-%02d,performer-%c,2026-%02d-%02d\n",
                  session + 1, n + 1, session + 1, 'A' + performer, 1 + session % 12,
                  1 + session % 28);
    csv += row;
  }
  auto edits = ReadTakeMetadataCsv(*library, csv, "sessions.csv");
  if (!edits) return std::fprintf(stderr, "%s\n", edits.error().message.c_str()), 1;
  auto applied = ApplyTakeMetadata(*library, *edits, false, "bench", "takes meta sessions.csv");
  if (!applied) return std::fprintf(stderr, "%s\n", applied.error().message.c_str()), 1;
  const double meta_s = Seconds(start) - write_s - import_s;

  // Labels: take n is unlabelled (n % 4 == 0), proposed (1), confirmed and a sentence of the
  // basketball grammar (2), confirmed and not one (3).
  ClipStore store(*library, "bench");
  auto command = store.BeginCommand("bench: labels");
  if (!command) return std::fprintf(stderr, "%s\n", command.error().message.c_str()), 1;
  const std::vector<std::string> valid = {"catch", "dribble", "shoot"};
  const std::vector<std::string> invalid = {"shoot", "catch", "dribble"};
  for (int n = 0; n < takes; ++n) {
    if (n % 4 == 0) continue;
    const int64_t id = imported->files[static_cast<size_t>(n)].take_ids.at(0);
    const std::vector<std::string>& symbols = n % 4 == 3 ? invalid : valid;
    for (uint32_t k = 0; k < 3; ++k) {
      NewClip clip;
      clip.take_id = id;
      clip.first = k * 10;
      clip.end = k * 10 + 10;
      clip.symbol = symbols[k];
      clip.status = n % 4 == 1 && k > 0 ? kProposed : kConfirmed;  // proposed: 1 of 3 confirmed
      clip.origin = "bench";
      auto added = store.Add(clip);
      if (!added) return std::fprintf(stderr, "%s\n", added.error().message.c_str()), 1;
    }
  }
  if (Status done = command->Commit(); !done) {
    return std::fprintf(stderr, "%s\n", done.error().message.c_str()), 1;
  }
  const double clips_s = Seconds(start) - write_s - import_s - meta_s;
  fs::remove_all(files);
  std::printf(
      "made %s: %d takes (%d sessions x %d performers), %d clips; write BVH %.1f s, import %.1f "
      "s, takes meta %.2f s (%zu fields), clips %.1f s; load %s\n",
      db.c_str(), takes, (takes + kTakesPerSession - 1) / kTakesPerSession, kPerformersPerSession,
      takes / 4 * 9, write_s, import_s, meta_s, applied->changes.size(), clips_s,
      LoadAverage().c_str());
  return 0;
}

int Measure(const std::string& db, int reps) {
  auto library = Library::Open(db);
  if (!library) return std::fprintf(stderr, "%s\n", library.error().message.c_str()), 1;
  auto grammar = LoadGrammar(std::string(MOGRA_BENCH_SOURCE_DIR) + "/grammars/basketball.mg");
  if (!grammar) return std::fprintf(stderr, "%s\n", grammar.error().message.c_str()), 1;
  EarleyParser parser(*grammar);
  struct Case {
    const char* what;
    TakeListQuery query;
  };
  std::vector<Case> cases;
  auto add = [&cases](const char* what, auto edit) {
    Case c{what, {}};
    c.query.limit = 100;
    c.query.order.key = TakeSort::kSession;
    edit(c.query);
    cases.push_back(std::move(c));
  };
  add("first page, by session", [](TakeListQuery&) {});
  add("page in the middle (offset 5000)", [](TakeListQuery& q) { q.offset = 5000; });
  add("search 'take_0123'", [](TakeListQuery& q) { q.search = "take_0123"; });
  add("status unlabelled", [](TakeListQuery& q) { q.status.unlabelled = true; });
  add("status invalid", [](TakeListQuery& q) { q.status.invalid = true; });
  add("one group (session, performer)", [](TakeListQuery& q) {
    q.session = "session-07";
    q.performer = "performer-B";
  });
  std::printf("take listing on %s (%d reps, median; load %s)\n", db.c_str(), reps,
              LoadAverage().c_str());
  std::printf("  %-36s %10s %10s %10s %8s\n", "query", "grammar ms", "(cpu ms)", "no gr. ms",
              "rows");
  for (const Case& c : cases) {
    double ms[2], cpu_ms = 0;
    size_t rows = 0;
    for (int with_grammar = 1; with_grammar >= 0; --with_grammar) {
      if (!with_grammar && c.query.status.invalid) {
        ms[0] = 0;
        continue;
      }
      std::vector<double> times, cpu;
      for (int r = 0; r < reps; ++r) {
        const auto start = Clock::now();
        const double cpu_start = CpuSeconds();
        auto page = ListTakePage(*library, c.query, with_grammar ? &parser : nullptr);
        times.push_back(Seconds(start) * 1000);
        cpu.push_back((CpuSeconds() - cpu_start) * 1000);
        if (!page) return std::fprintf(stderr, "%s\n", page.error().message.c_str()), 1;
        rows = page->total;
      }
      std::sort(times.begin(), times.end());
      std::sort(cpu.begin(), cpu.end());
      ms[with_grammar] = times[times.size() / 2];
      if (with_grammar) cpu_ms = cpu[cpu.size() / 2];
    }
    std::printf("  %-36s %10.1f %10.1f %10.1f %8zu\n", c.what, ms[1], cpu_ms, ms[0], rows);
  }
  TakeListQuery list;
  list.order.key = TakeSort::kSession;
  std::vector<double> times;
  for (int r = 0; r < reps; ++r) {
    const auto start = Clock::now();
    auto next = FindNextTake(*library, list, {true, true, false, false}, 5000, 1, &parser);
    if (!next) return std::fprintf(stderr, "%s\n", next.error().message.c_str()), 1;
    auto at = TakeListPosition(*library, list, next->value().take.id, &parser);
    if (!at) return std::fprintf(stderr, "%s\n", at.error().message.c_str()), 1;
    times.push_back(Seconds(start) * 1000);
  }
  std::sort(times.begin(), times.end());
  std::printf("  %-36s %10.1f\n", "next take to label + its position", times[times.size() / 2]);
  return 0;
}

int Main(int argc, char** argv) {
  CLI::App app("Take browser at scale: a synthetic database and the listing's speed");
  std::string make_db, db;
  int takes = 10000, reps = 20;
  app.add_option("--make-db", make_db, "Build a database here (must not exist) and stop");
  app.add_option("--db", db, "Time the listing on this database");
  app.add_option("--takes", takes, "Takes to generate")->check(CLI::Range(4, 200000));
  app.add_option("--reps", reps, "Repetitions per query")->check(CLI::Range(1, 1000));
  CLI11_PARSE(app, argc, argv);
  if (!make_db.empty()) return MakeDatabase(make_db, takes);
  if (!db.empty()) return Measure(db, reps);
  const fs::path temp =
      fs::temp_directory_path() / ("mogra-bench-takes-" + std::to_string(getpid()));
  fs::create_directories(temp);
  const std::string made = (temp / "takes.mogra").string();
  int code = MakeDatabase(made, takes);
  if (code == 0) code = Measure(made, reps);
  fs::remove_all(temp);
  return code;
}

}  // namespace
}  // namespace mogra::bench

int main(int argc, char** argv) {
  return mogra::bench::GuardedMain("mogra_bench_takes", argc, argv, mogra::bench::Main);
}
