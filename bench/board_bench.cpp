// mogra_bench_board: the tactics board's latency targets (issue 14, point 6 and point 8), through
// the real server (AnnotateServer in process, its /api/board/ routes, an HTTP client):
//
//   from scratch   per shipped diagram, a run on a fresh board (seed 1): submit → scene.glb
//                  ready on the server, and the sampler's own time;
//   edits          per diagram, --edits scripted edits, each moving one path end (a move, screen
//                  or feint element chosen at random) by a random distance of up to 1 m, submitted
//                  as the page does (restart from the previous state); the sampler's time, the
//                  server's (submit → scene.glb ready) and whether the scene is plausible;
//   other requests meanwhile, GET /api/info, /api/takes, /api/board/info and the board's
//                  snapshot, one every 10 ms from another thread: median, p99, max.
//
// The page's own edit → first frame is bench/board_latency.mjs (Chromium). Figures:
// docs/benchmarks.md. Without --db a curated database is built by scripts/build-library.sh with
// the mogra binary beside this one. Exit codes: 0 measured, 1 error, 2 usage, 77 no corpus.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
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
#include "bench/bench_support.h"
#include "core/file_io.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;
using bench::LoadAverage;

constexpr const char* kDiagrams[] = {"pass_and_shoot", "screen",         "backdoor",  "give_and_go",
                                     "double_team",    "passing_drills", "weave_pass"};

struct Stats {
  double median = NAN, p90 = NAN, p99 = NAN, max = NAN;
  size_t n = 0;
};
Stats Summarise(std::vector<double> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<size_t>(std::ceil(q * v.size())) - 1)];
  };
  s.median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  s.p90 = at(0.90);
  s.p99 = at(0.99);
  s.max = v.back();
  return s;
}

struct Client {
  explicit Client(int port) : http("127.0.0.1", port) {
    http.set_read_timeout(120, 0);
    http.set_tcp_nodelay(true);  // as browsers do
  }
  json Post(const std::string& path, const json& body) {
    auto res = http.Post(path.c_str(), body.dump(), "application/json");
    if (!res) return json{{"error", "no answer"}};
    return json::parse(res->body, nullptr, false);
  }
  json Get(const std::string& path) {
    auto res = http.Get(path.c_str());
    if (!res) return json{{"error", "no answer"}};
    return json::parse(res->body, nullptr, false);
  }
  // Submits and waits for the run to end; the board's snapshot then.
  json Run(const std::string& board, const json& diagram, bool from_previous) {
    json accepted = Post("/api/board/boards/" + board + "/runs",
                         {{"diagram", diagram}, {"seed", 1}, {"from_previous", from_previous}});
    if (!accepted.contains("run")) return json{{"error", accepted.dump()}};
    const uint64_t run = accepted["run"];
    for (;;) {
      json s = Get("/api/board/boards/" + board);
      const std::string state = s["run"].value("state", "");
      if (s["run"].value("run", uint64_t{0}) == run &&
          (state == "done" || state == "failed" || state == "cancelled"))
        return s;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  httplib::Client http;
};

// Moves the end of one randomly chosen path by a random vector of length in (0, max_m].
std::string MovePathEnd(json& diagram, std::mt19937_64& rng, double max_m) {
  std::vector<size_t> with_path;
  for (size_t i = 0; i < diagram["elements"].size(); ++i) {
    const json& e = diagram["elements"][i];
    if (e.contains("path") && !e["path"].empty()) with_path.push_back(i);
  }
  if (with_path.empty()) return "";
  const size_t i = with_path[rng() % with_path.size()];
  json& end = diagram["elements"][i]["path"].back();
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), length(0.1, max_m);
  const double a = angle(rng), l = length(rng);
  end[0] = std::round((end[0].get<double>() + l * std::cos(a)) * 100) / 100;
  end[1] = std::round((end[1].get<double>() + l * std::sin(a)) * 100) / 100;
  char text[96];
  std::snprintf(text, sizeof text, "element %zu end by %.2f m", i + 1, l);
  return text;
}

int Main(int argc, char** argv) {
  CLI::App app{"Tactics board latency: from scratch, path-end edits, other requests meanwhile"};
  std::string db, source = MOGRA_BENCH_SOURCE_DIR, json_out;
  int edits = 8;
  double max_move = 1.0;
  app.add_option("--db", db, "Curated database (default: built by scripts/build-library.sh)");
  app.add_option("--edits", edits, "Path-end edits per diagram (7 diagrams)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--max-move", max_move, "Largest path-end move, metres")
      ->check(CLI::Range(0.1, 5.0));
  app.add_option("--json", json_out, "Also write every measurement to this JSON file");
  CLI11_PARSE(app, argc, argv);

  fs::path temp;
  if (int code = bench::CuratedDatabase(source, "board", db, temp); code != 0) return code;

  AnnotateOptions options;
  options.db_path = db;
  options.grammar_path = source + "/grammars/basketball.mg";
  options.port = 0;
  auto server = AnnotateServer::Create(options);
  if (!server.ok()) {
    std::fprintf(stderr, "bench: %s\n", server.error().message.c_str());
    return 1;
  }
  std::thread serving([&] { (*server)->Run(); });
  const int port = (*server)->port();
  Client client(port);
  for (int i = 0; i < 600; ++i) {  // the clip library loads in the background
    if (client.Get("/api/board/info")["library"].value("state", "") != "loading") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const std::string library_state = client.Get("/api/board/info")["library"].value("state", "");
  if (library_state != "ready") {
    std::fprintf(stderr, "bench: the board's library is %s\n", library_state.c_str());
    (*server)->Stop();
    serving.join();
    return 1;
  }

  // Other requests, every 10 ms, for as long as the runs go on.
  std::atomic<bool> probing{true};
  std::mutex probe_mutex;
  std::vector<double> probe_ms;
  std::string probe_board;
  std::thread prober([&] {
    Client probe(port);
    const std::vector<std::string> paths = {"/api/info", "/api/takes", "/api/board/info"};
    size_t k = 0;
    while (probing.load()) {
      std::string path = paths[k % paths.size()];
      {
        std::lock_guard lock(probe_mutex);
        if (k % 4 == 3 && !probe_board.empty()) path = "/api/board/boards/" + probe_board;
      }
      ++k;
      const auto t0 = Clock::now();
      auto res = probe.http.Get(path.c_str());
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      if (res && res->status == 200) {
        std::lock_guard lock(probe_mutex);
        probe_ms.push_back(ms);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });

  std::printf(
      "mogra_bench_board: %d path-end edit(s) of up to %.2f m per diagram, 2 chains, "
      "until plausible (10 s limit), load %s\n\n",
      edits, max_move, LoadAverage().c_str());
  std::printf("%-15s | %9s %9s %5s | %5s %11s %11s %10s %10s\n", "diagram", "scratch s",
              "sampler s", "ok", "edits", "sampler med", "sampler p90", "server med", "plausible");
  std::vector<double> scratch_server, scratch_sampler, edit_sampler, edit_server;
  json measurements = json::array();
  std::mt19937_64 rng(14);
  size_t plausible_edits = 0, total_edits = 0;
  for (const char* name : kDiagrams) {
    auto text = ReadWholeFile(source + "/examples/diagrams/" + name + ".json");
    if (!text.ok()) {
      std::fprintf(stderr, "bench: %s\n", text.error().message.c_str());
      return 1;
    }
    json diagram = json::parse(text.value());
    const std::string board = client.Post("/api/board/boards", json::object())["board"];
    {
      std::lock_guard lock(probe_mutex);
      probe_board = board;
    }
    json first = client.Run(board, diagram, false);
    if (!first.contains("result") || first["result"].is_null()) {
      std::fprintf(stderr, "bench: %s: %s\n", name, first.dump().c_str());
      return 1;
    }
    const json& r0 = first["result"];
    scratch_server.push_back(r0["times_s"]["server"]);
    scratch_sampler.push_back(r0["times_s"]["sampler"]);
    measurements.push_back({{"diagram", name},
                            {"kind", "scratch"},
                            {"times_s", r0["times_s"]},
                            {"plausible", r0["plausible"]}});
    std::vector<double> sampler, server_s;
    size_t plausible = 0;
    for (int e = 0; e < edits; ++e) {
      const std::string what = MovePathEnd(diagram, rng, max_move);
      json s = client.Run(board, diagram, true);
      if (!s.contains("result") || s["result"].is_null()) continue;
      const json& r = s["result"];
      sampler.push_back(r["times_s"]["sampler"].get<double>() * 1000);
      server_s.push_back(r["times_s"]["server"].get<double>() * 1000);
      plausible += r["plausible"].get<bool>();
      size_t restored = 0;
      for (const json& p : r["players"]) restored += p["restored"].get<bool>();
      measurements.push_back({{"diagram", name},
                              {"kind", "path end"},
                              {"edit", what},
                              {"times_s", r["times_s"]},
                              {"plausible", r["plausible"]},
                              {"restored", restored},
                              {"players", r["players"].size()}});
    }
    edit_sampler.insert(edit_sampler.end(), sampler.begin(), sampler.end());
    edit_server.insert(edit_server.end(), server_s.begin(), server_s.end());
    plausible_edits += plausible;
    total_edits += sampler.size();
    const Stats a = Summarise(sampler), b = Summarise(server_s);
    std::printf("%-15s | %9.3f %9.3f %5s | %5zu %8.1f ms %8.1f ms %7.1f ms %6zu/%zu\n", name,
                r0["times_s"]["server"].get<double>(), r0["times_s"]["sampler"].get<double>(),
                r0["plausible"].get<bool>() ? "yes" : "no", sampler.size(), a.median, a.p90,
                b.median, plausible, sampler.size());
    client.http.Delete(("/api/board/boards/" + board).c_str());
  }
  probing = false;
  prober.join();
  (*server)->Stop();
  serving.join();

  const Stats ss = Summarise(scratch_server), sm = Summarise(edit_sampler),
              sv = Summarise(edit_server);
  const Stats pr = Summarise(probe_ms);
  std::printf(
      "\nfrom scratch, submit -> scene.glb ready (7 diagrams): median %.3f s, p90 %.3f s, max %.3f "
      "s (target < 2 s)\n",
      ss.median, ss.p90, ss.max);
  std::printf(
      "path-end edits (%zu): sampler median %.1f ms, p90 %.1f ms (target median < 100 ms); "
      "server (submit -> scene.glb) median %.1f ms, p90 %.1f ms; plausible %zu/%zu\n",
      sm.n, sm.median, sm.p90, sv.median, sv.p90, plausible_edits, total_edits);
  std::printf(
      "other API requests during the runs (%zu): median %.1f ms, p99 %.1f ms, max %.1f ms (target "
      "p99 < 50 ms)\n",
      pr.n, pr.median, pr.p99, pr.max);
  std::printf("load after: %s\n", LoadAverage().c_str());
  if (!json_out.empty()) {
    json summary = {{"load_after", LoadAverage()},
                    {"scratch_server_s", {{"median", ss.median}, {"p90", ss.p90}, {"max", ss.max}}},
                    {"edit_sampler_ms", {{"median", sm.median}, {"p90", sm.p90}, {"n", sm.n}}},
                    {"edit_server_ms", {{"median", sv.median}, {"p90", sv.p90}}},
                    {"other_requests_ms",
                     {{"median", pr.median}, {"p99", pr.p99}, {"max", pr.max}, {"n", pr.n}}},
                    {"measurements", measurements}};
    if (Status s = WriteFileAtomically(json_out, summary.dump(2) + "\n"); !s.ok()) {
      std::fprintf(stderr, "bench: %s\n", s.error().message.c_str());
      return 1;
    }
  }
  if (!temp.empty()) fs::remove_all(temp);
  return 0;
}

}  // namespace
}  // namespace mogra

int main(int argc, char** argv) {
  return mogra::bench::GuardedMain("mogra_bench_board", argc, argv, mogra::Main);
}
