// The annotator under load, killed under load, and on a full or read-only disk (issue 16), with a
// real `mogra annotate` process on loopback and real HTTP clients.
//
// Each client loops: create a clip (on its own take), label it, trim it, confirm it; half the
// clients work on their own clips, the other half on the same eight clips of a shared take, so
// their edits collide. Every answer is recorded: a 2xx acknowledges a clip state (its
// row_version), a refusal must be a 409 carrying the clip's current state, anything else fails.
// At the end every acknowledged state must be in the database (the highest acknowledged
// row_version of each clip is its row now), `mogra check` must pass (it replays the annotation
// log against the rows) and the server's resident memory must not grow with the run.
//
//   AnnotatorLoad.ConcurrentClientsLoseNoAcknowledgedWrite
//       MOGRA_LOAD_CLIENTS (16) for MOGRA_LOAD_SECONDS (5 in make test; make soak: 60)
//   AnnotatorLoad.KilledUnderLoadLosesNoAcknowledgedEdit
//       MOGRA_LOAD_KILLS (20) runs, each killed with SIGKILL at a random moment under load
//   AnnotatorLoad.FullDiskAndReadOnlyDatabase
//       writes on a filled tmpfs, and a start on the tmpfs remounted read-only (needs root)
// Throughput and latency are printed (the figures of docs/benchmarks.md), never asserted.
#include <gtest/gtest.h>
#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <thread>
#include <vector>

#include "db/clips.h"
#include "db/library.h"
#include "tests/support/process.h"
#include "tests/support/test_support.h"
#include "tests/support/tmpfs.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr int kTakeFrames = 1000;
constexpr int kSharedClips = 8;

// mogra --db DB ARGS…: its exit code (output on failure).
int Mogra(const std::string& db, std::vector<std::string> args) {
  args.insert(args.begin(), {test::MograBinary(), "--db", db});
  const test::Outcome outcome = test::RunProcess(args);
  EXPECT_EQ(outcome.exit_code, 0) << outcome.out;
  return outcome.exit_code;
}

int EnvInt(const char* name, int fallback) {
  const char* value = std::getenv(name);
  return value && *value ? std::atoi(value) : fallback;
}

// `mogra annotate` on `db`, port chosen by the kernel and read from its start-up line.
class AnnotatorProcess {
 public:
  AnnotatorProcess(const std::string& db, const fs::path& log)
      : log_(log.string()),
        process_({test::MograBinary(), "--db", db, "annotate", "--port", "0", "--grammar", ""},
                 log_, {"MOGRA_USER=load"}) {
    const std::regex url(R"(http://127\.0\.0\.1:(\d+)/)");
    for (int i = 0; i < 1000 && port_ == 0 && process_.running(); ++i) {
      std::smatch m;
      const std::string out = test::ReadTextFile(log_);
      if (std::regex_search(out, m, url))
        port_ = std::stoi(m[1]);
      else
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  int port() const { return port_; }
  long ResidentKilobytes() const { return process_.ResidentKilobytes(); }
  test::Outcome Kill() { return process_.Kill(); }
  // SIGTERM: the server finishes its in-flight requests and exits 0.
  int Stop() {
    ::kill(process_.pid(), SIGTERM);
    for (int i = 0; i < 1000 && process_.running(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return process_.running() ? -1 : 0;
  }
  std::string Output() const { return test::ReadTextFile(log_); }

 private:
  std::string log_;
  test::BackgroundProcess process_;
  int port_ = 0;
};

// What the server acknowledged of one clip: the highest row_version and the state at it.
struct Acknowledged {
  int64_t row_version = 0;
  json state;
};

struct Ledger {
  std::mutex mutex;
  std::map<int64_t, Acknowledged> clips;
  std::vector<double> latencies_ms;
  size_t writes = 0, conflicts = 0, transport_failures = 0;
  std::vector<std::string> failures;          // wrong answers (kept short)
  std::vector<std::string> transport_errors;  // requests with no answer, and why (kept short)

  void Ack(const json& clip) {
    std::lock_guard lock(mutex);
    Acknowledged& a = clips[clip["id"].get<int64_t>()];
    if (clip["row_version"].get<int64_t>() >= a.row_version)
      a = {clip["row_version"].get<int64_t>(), clip};
  }
  void Fail(std::string what) {
    std::lock_guard lock(mutex);
    if (failures.size() < 20) failures.push_back(std::move(what));
  }
};

struct Known {
  int64_t id = 0, row_version = 1;
};

// One client's loop until `deadline` or until the server is gone (`killed`).
void RunClient(int index, int port, int64_t shared_take, int64_t own_take,
               std::vector<Known> shared, Clock::time_point deadline,
               const std::atomic<bool>& killed, Ledger& ledger) {
  httplib::Client client("127.0.0.1", port);
  client.set_keep_alive(true);
  client.set_tcp_nodelay(true);  // as browsers do: else Nagle holds the body for a delayed ACK
  client.set_read_timeout(30, 0);
  const httplib::Headers who = {{"X-Mogra-User", "client" + std::to_string(index)}};
  std::mt19937 rng(1000 + index);
  const bool on_shared = index % 2 == 1;
  std::vector<Known> own;
  std::vector<Known>& mine = on_shared ? shared : own;
  const char* symbols[] = {"walk", "run", "jog", "stand", "turn"};
  int created = 0;
  (void)shared_take;
  std::vector<double> latencies;
  size_t writes = 0, conflicts = 0;
  while (Clock::now() < deadline && !killed) {
    const int step = static_cast<int>(rng() % 4);
    std::string path, body, method = "PATCH";
    Known* target = nullptr;
    if (!on_shared && (own.size() < 2 || (step == 0 && own.size() < 60))) {
      // Create: a fresh range of this client's own take (never a duplicate of an earlier one).
      const int first = (created * 13) % (kTakeFrames - 120);
      const int end = first + 20 + created % 90;
      ++created;
      method = "POST";
      path = "/api/clips";
      body = json{{"take", own_take}, {"first", first}, {"end", end}, {"symbol", "walk"}}.dump();
    } else {
      target = &mine[rng() % mine.size()];
      const std::string clip_path = "/api/clips/" + std::to_string(target->id);
      if (step == 3) {
        method = "POST";
        path = clip_path + "/confirm";
        body = json{{"row_version", target->row_version}}.dump();
      } else if (step == 2) {
        const int first = static_cast<int>(rng() % (kTakeFrames - 120));
        path = clip_path;
        body = json{{"row_version", target->row_version},
                    {"first", first},
                    {"end", first + 10 + static_cast<int>(rng() % 100)}}
                   .dump();
      } else {
        path = clip_path;
        body = json{{"row_version", target->row_version}, {"symbol", symbols[rng() % 5]}}.dump();
      }
    }
    const auto start = Clock::now();
    httplib::Result res = method == "POST"
                              ? client.Post(path.c_str(), who, body, "application/json")
                              : client.Patch(path.c_str(), who, body, "application/json");
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    if (!res) {
      if (killed) break;  // the server died under this request: not acknowledged
      std::lock_guard lock(ledger.mutex);
      ++ledger.transport_failures;
      if (ledger.transport_errors.size() < 8) {
        ledger.transport_errors.push_back(method + " " + path + " after " + std::to_string(ms) +
                                          " ms: " + httplib::to_string(res.error()));
      }
      continue;
    }
    latencies.push_back(ms);
    ++writes;
    const json answer = json::parse(res->body, nullptr, false);
    if (res->status == 200 || res->status == 201) {
      if (!answer.is_object() || !answer.contains("row_version")) {
        ledger.Fail(method + " " + path + ": a " + std::to_string(res->status) +
                    " without the clip: " + res->body);
        continue;
      }
      ledger.Ack(answer);
      if (target)
        target->row_version = answer["row_version"].get<int64_t>();
      else
        own.push_back({answer["id"].get<int64_t>(), answer["row_version"].get<int64_t>()});
    } else if (res->status == 409) {
      ++conflicts;
      const json& current = answer.is_object() ? answer["current"] : json();
      if (!target || !current.is_object() || current["id"] != target->id ||
          current["row_version"].get<int64_t>() == target->row_version) {
        ledger.Fail(method + " " + path + " " + body +
                    ": a 409 without the current state: " + res->body);
        continue;
      }
      target->row_version = current["row_version"].get<int64_t>();
    } else {
      ledger.Fail(method + " " + path + " " + body + ": " + std::to_string(res->status) + " " +
                  res->body);
    }
  }
  std::lock_guard lock(ledger.mutex);
  ledger.latencies_ms.insert(ledger.latencies_ms.end(), latencies.begin(), latencies.end());
  ledger.writes += writes;
  ledger.conflicts += conflicts;
}

class AnnotatorLoad : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = (dir_.path() / "load.mogra").string();
    ASSERT_EQ(Mogra(db_, {"init"}), 0);
    std::vector<std::string> args = {"import"};
    for (int t = 0; t < 1 + kMaxClients; ++t) {
      const fs::path file = dir_.path() / ("take" + std::to_string(t) + ".bvh");
      // Frame counts differ so that no two files are the same take (import skips repeats).
      test::WriteTextFile(file, test::TinyBvh(kTakeFrames + t));
      args.push_back(file.string());
    }
    args.push_back("--jobs");
    args.push_back("2");
    ASSERT_EQ(Mogra(db_, args), 0);
  }

  static constexpr int kMaxClients = 32;

  // The shared take's clips, created once.
  std::vector<Known> SharedClips(int port) {
    httplib::Client client("127.0.0.1", port);
    std::vector<Known> clips;
    for (int i = 0; i < kSharedClips; ++i) {
      auto res = client.Post(
          "/api/clips",
          json{{"take", 1}, {"first", i * 100}, {"end", i * 100 + 50}, {"symbol", "walk"}}.dump(),
          "application/json");
      EXPECT_TRUE(res && res->status == 201) << (res ? res->body : "no answer");
      if (!res || res->status != 201) continue;
      const json clip = json::parse(res->body);
      ledger_.Ack(clip);
      clips.push_back({clip["id"].get<int64_t>(), clip["row_version"].get<int64_t>()});
    }
    return clips;
  }

  // Every acknowledged clip state is in the database: the highest acknowledged row_version is the
  // row's (exactly, or at least when an unacknowledged write may have committed before a kill).
  void ExpectAcknowledgedStatesKept(bool exact) {
    auto library = Library::Open(db_);
    ASSERT_TRUE(library.ok()) << library.error().message;
    ClipStore store(*library, "load");
    size_t checked = 0;
    for (const auto& [id, ack] : ledger_.clips) {
      auto clip = store.Get(id);
      ASSERT_TRUE(clip.ok()) << "clip " << id << " acknowledged at row_version " << ack.row_version
                             << " is gone: " << clip.error().message;
      if (exact || clip->row_version == ack.row_version) {
        ASSERT_EQ(clip->row_version, ack.row_version) << "clip " << id;
        EXPECT_EQ(clip->symbol, ack.state["symbol"]) << "clip " << id;
        EXPECT_EQ(clip->first, ack.state["first"]) << "clip " << id;
        EXPECT_EQ(clip->end, ack.state["end"]) << "clip " << id;
        EXPECT_EQ(clip->status, ack.state["status"]) << "clip " << id;
      } else {
        EXPECT_GT(clip->row_version, ack.row_version)
            << "clip " << id << " lost an acknowledged edit";
      }
      ++checked;
    }
    EXPECT_GT(checked, 0u);
  }

  void ExpectCheckPasses(const std::string& when) {
    const test::Outcome check = test::RunProcess({test::MograBinary(), "--db", db_, "check"});
    EXPECT_EQ(check.exit_code, 0) << when << ":\n" << check.out;
  }

  void ExpectNoWrongAnswers() {
    for (const std::string& f : ledger_.failures) ADD_FAILURE() << f;
    EXPECT_EQ(ledger_.transport_failures, 0u);
    for (const std::string& e : ledger_.transport_errors) ADD_FAILURE() << "no answer: " << e;
  }

  test::TempDir dir_;
  std::string db_;
  Ledger ledger_;
};

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1,
                         static_cast<size_t>(p * static_cast<double>(values.size())))];
}

TEST_F(AnnotatorLoad, ConcurrentClientsLoseNoAcknowledgedWrite) {
  const int clients = std::clamp(EnvInt("MOGRA_LOAD_CLIENTS", 16), 2, kMaxClients);
  const int seconds = std::max(1, EnvInt("MOGRA_LOAD_SECONDS", 5));
  AnnotatorProcess server(db_, dir_.path() / "server.log");
  ASSERT_GT(server.port(), 0) << server.Output();
  const std::vector<Known> shared = SharedClips(server.port());
  ASSERT_EQ(shared.size(), static_cast<size_t>(kSharedClips));

  std::atomic<bool> done{false};
  const auto start = Clock::now();
  const auto deadline = start + std::chrono::seconds(seconds);
  std::vector<std::pair<double, long>> rss;  // (seconds, kB)
  std::thread monitor([&] {
    while (!done) {
      rss.emplace_back(std::chrono::duration<double>(Clock::now() - start).count(),
                       server.ResidentKilobytes());
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
  });
  std::vector<std::thread> threads;
  const std::atomic<bool> never{false};
  for (int i = 0; i < clients; ++i)
    threads.emplace_back(RunClient, i, server.port(), 1, 2 + i, shared, deadline, std::cref(never),
                         std::ref(ledger_));
  for (std::thread& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  done = true;
  monitor.join();
  ASSERT_EQ(server.Stop(), 0) << server.Output();

  ExpectNoWrongAnswers();
  ExpectAcknowledgedStatesKept(/*exact=*/true);
  ExpectCheckPasses("after the load");

  // Memory: the resident size once warmed up (a quarter of the run) against the end of it.
  ASSERT_GE(rss.size(), 2u);
  const long warm = rss[rss.size() / 4].second, end = rss.back().second;
  long peak = 0;
  for (const auto& sample : rss) peak = std::max(peak, sample.second);
  EXPECT_LT(end - warm, 32 * 1024) << "server RSS grew from " << warm << " kB to " << end << " kB";
  std::printf(
      "load: %d clients, %.1f s: %zu writes (%.0f/s), %zu refused with 409, p50 %.2f ms, p99 %.2f "
      "ms, "
      "max %.2f ms; %zu clips; server RSS %ld kB at 1/4, %ld kB at the end, peak %ld kB\n",
      clients, elapsed, ledger_.writes, static_cast<double>(ledger_.writes) / elapsed,
      ledger_.conflicts, Percentile(ledger_.latencies_ms, 0.50),
      Percentile(ledger_.latencies_ms, 0.99), Percentile(ledger_.latencies_ms, 1.0),
      ledger_.clips.size(), warm, end, peak);
  EXPECT_GT(ledger_.conflicts, 0u)
      << "the shared clients never collided: the test tests less than it says";
}

TEST_F(AnnotatorLoad, KilledUnderLoadLosesNoAcknowledgedEdit) {
  const int kills = std::max(1, EnvInt("MOGRA_LOAD_KILLS", 20));
  std::mt19937 rng(16);
  std::vector<Known> shared;
  int killed_runs = 0;
  for (int run = 0; run < kills; ++run) {
    AnnotatorProcess server(db_, dir_.path() / ("server" + std::to_string(run) + ".log"));
    ASSERT_GT(server.port(), 0) << server.Output();
    if (shared.empty()) shared = SharedClips(server.port());
    // Start from the versions the database has now (an unacknowledged write may have landed).
    {
      httplib::Client client("127.0.0.1", server.port());
      for (Known& k : shared) {
        auto res = client.Get(("/api/clips/" + std::to_string(k.id)).c_str());
        ASSERT_TRUE(res && res->status == 200);
        k.row_version = json::parse(res->body)["row_version"].get<int64_t>();
      }
    }
    std::atomic<bool> killed{false};
    const auto deadline = Clock::now() + std::chrono::seconds(30);
    std::vector<std::thread> threads;
    for (int i = 0; i < 16; ++i)
      threads.emplace_back(RunClient, i, server.port(), 1, 2 + i, shared, deadline,
                           std::cref(killed), std::ref(ledger_));
    std::this_thread::sleep_for(std::chrono::milliseconds(150 + rng() % 1200));
    killed = true;
    const test::Outcome outcome = server.Kill();
    for (std::thread& t : threads) t.join();
    killed_runs += outcome.killed ? 1 : 0;
    ExpectNoWrongAnswers();
    ExpectAcknowledgedStatesKept(/*exact=*/false);
    ExpectCheckPasses("after kill " + std::to_string(run + 1));
    if (HasFailure()) break;
  }
  EXPECT_EQ(killed_runs, kills);
  std::printf(
      "load: %d SIGKILLs of the annotator under 16 clients; %zu writes, %zu acknowledged clips "
      "kept\n",
      killed_runs, ledger_.writes, ledger_.clips.size());
}

TEST_F(AnnotatorLoad, FullDiskAndReadOnlyDatabase) {
  test::Tmpfs disk(32u << 20);
  if (!disk.ok()) GTEST_SKIP() << disk.why();
  const std::string db = (disk.path() / "full.mogra").string();
  const std::string copied_from = db_;
  ASSERT_EQ(test::RunProcess({"/bin/cp", "-a", copied_from, db}).exit_code, 0);
  db_ = db;
  AnnotatorProcess server(db_, dir_.path() / "server.log");
  ASSERT_GT(server.port(), 0) << server.Output();
  httplib::Client client("127.0.0.1", server.port());
  const auto create = [&](int first) {
    return client.Post(
        "/api/clips",
        json{{"take", 1}, {"first", first}, {"end", first + 30}, {"symbol", "walk"}}.dump(),
        "application/json");
  };
  auto before = create(0);
  ASSERT_TRUE(before && before->status == 201) << (before ? before->body : "no answer");
  ledger_.Ack(json::parse(before->body));

  const auto expect_refused = [&](const httplib::Result& res, const std::string& what) {
    ASSERT_TRUE(res) << what;
    EXPECT_GE(res->status, 500) << what << ": " << res->body;
    const json answer = json::parse(res->body, nullptr, false);
    ASSERT_TRUE(answer.is_object()) << what << ": " << res->body;
    // The error names the catalog file.
    EXPECT_NE(answer.value("error", "").find(db_), std::string::npos) << what << ": " << res->body;
  };
  // Full: each write is refused with the path and leaves nothing; the server keeps serving.
  disk.Fill(0);
  int refused = 0;
  for (int i = 1; i <= 40; ++i) {
    auto res = create(i * 20);
    if (res && res->status == 201) {
      ledger_.Ack(json::parse(res->body));  // SQLite's WAL may still have room for a page or two
      continue;
    }
    expect_refused(res, "create on a full disk");
    ++refused;
  }
  EXPECT_GT(refused, 0) << "the disk never filled";
  auto listed = client.Get("/api/clips?take=1");
  ASSERT_TRUE(listed && listed->status == 200);
  EXPECT_EQ(json::parse(listed->body).size(), ledger_.clips.size())
      << "a refused write is in the database";
  disk.Unfill();
  auto after = create(900);
  ASSERT_TRUE(after && after->status == 201)
      << "writes work again once there is space: " << after->body;
  ledger_.Ack(json::parse(after->body));

  ASSERT_EQ(server.Stop(), 0) << server.Output();

  // Read-only (a file system cannot be remounted read-only under a writer, so the server starts
  // on it): refused at start with the path, nothing changed.
  ASSERT_TRUE(disk.SetReadOnly(true));
  AnnotatorProcess frozen(db_, dir_.path() / "frozen.log");
  EXPECT_EQ(frozen.port(), 0) << frozen.Output();
  const test::Outcome refused_start = frozen.Kill();
  EXPECT_FALSE(refused_start.killed)
      << "the annotator served a read-only database: " << frozen.Output();
  EXPECT_NE(refused_start.exit_code, 0);
  EXPECT_NE(frozen.Output().find(db_), std::string::npos) << frozen.Output();
  EXPECT_NE(frozen.Output().find("read-only"), std::string::npos) << frozen.Output();
  ASSERT_TRUE(disk.SetReadOnly(false));
  ExpectAcknowledgedStatesKept(/*exact=*/true);
  ExpectCheckPasses("after the full disk and the read-only remount");
}

}  // namespace
}  // namespace mogra
