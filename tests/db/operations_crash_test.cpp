// kill -9 at random moments during the commands that write beyond import: segment --all,
// label --propagate, index, relate and synth (issue 16). The kills come from outside (SIGKILL
// after a random delay, or a random delay after the staging directory appears); no crash hook
// is read on a production path.
//
// After every kill: `mogra check` passes (it replays the annotation log against the catalog),
// what a command commits per take (segment) or as a whole (propagate, relate) is there entirely
// or not at all, a rerun reaches the same state as an uninterrupted run, the transition index
// loads or rebuilds (never "corrupt"), and synth's output directory is complete or absent (or
// the previous complete one). Each command is killed at least 20 times mid-way.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <thread>
#include <tuple>

#include "tests/db/sample_databases.h"
#include "tests/support/process.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;
using std::chrono::microseconds;

constexpr int kKills = 20;    // killed runs per command
constexpr int kMaxRuns = 80;  // give up after this many attempts (a run that finishes is no kill)
const std::string kSource = MOGRA_SOURCE_DIR;

using test::CopyDatabase;
using test::Mogra;

// The take id of a clip of `mogra query --json` ("take": "take:N", docs/json.md).
int64_t TakeOf(const json& clip) {
  const std::string ref = clip["take"].get<std::string>();
  EXPECT_EQ(ref.rfind("take:", 0), 0u) << ref;
  return std::stoll(ref.substr(5));
}

// (take, first, end, symbol, status) of every clip, by take.
using ClipKey = std::tuple<int64_t, uint32_t, uint32_t, std::string, std::string>;
std::map<int64_t, std::set<ClipKey>> Clips(const std::string& db, const std::string& status) {
  const test::Outcome query = Mogra(db, {"query", "--json"});
  EXPECT_EQ(query.exit_code, 0) << query.out;
  std::map<int64_t, std::set<ClipKey>> clips;
  const json list = json::parse(query.out.substr(std::min(query.out.find('['), query.out.size())),
                                nullptr, false);
  if (!list.is_array()) {
    ADD_FAILURE() << "query --json: " << query.out.substr(0, 400);
    return clips;
  }
  for (const json& c : list) {
    if (c["status"] != status) continue;
    clips[TakeOf(c)].insert({TakeOf(c), c["first"].get<uint32_t>(), c["end"].get<uint32_t>(),
                             c["symbol"].get<std::string>(), c["status"].get<std::string>()});
  }
  return clips;
}

void ExpectCheckPasses(const std::string& db, const std::string& what) {
  const test::Outcome check = Mogra(db, {"check"});
  EXPECT_EQ(check.exit_code, 0) << what << "\n" << check.out;
}

class OperationsCrash : public ::testing::Test {
 protected:
  void SetUp() override {
    const test::SampleDatabases* databases = test::GetSampleDatabases();
    if (!databases) GTEST_SKIP() << "needs the sample corpus";
    ASSERT_FALSE(databases->small.empty()) << databases->error;
    small_ = databases->small;
    library_ = databases->library;
    library_error_ = databases->error;
  }

  std::string Fresh(const std::string& from, const std::string& name) {
    const fs::path to = work_.path() / name;
    fs::remove_all(to);
    CopyDatabase(from, to);
    return to.string();
  }
  // How long a whole run takes here, to spread kills over it.
  static microseconds Time(const std::function<void()>& run) {
    const auto start = Clock::now();
    run();
    return std::chrono::duration_cast<microseconds>(Clock::now() - start);
  }

  std::string small_, library_, library_error_;
  test::TempDir work_;
  std::mt19937 random_{20261220};
};

// segment --all replaces the proposals of every take in one transaction (one command, one batch):
// after a kill, all takes have their old proposals or all their new ones, confirmed clips are
// untouched, and a rerun finishes the job.
TEST_F(OperationsCrash, SegmentAll) {
  const std::vector<std::string> command{"segment", "--all", "--method", "contacts"};
  const auto before = Clips(small_, "proposed");
  const auto confirmed = Clips(small_, "confirmed");
  const std::string reference = Fresh(small_, "reference.mogra");
  const microseconds full = Time([&] { ASSERT_EQ(Mogra(reference, command).exit_code, 0); });
  const auto after = Clips(reference, "proposed");
  ASSERT_NE(before, after) << "the contacts segmenter must change the speed segmenter's clips";
  std::uniform_int_distribution<int64_t> delay(0, full.count());
  int killed = 0, committed = 0;
  for (int run = 0; run < kMaxRuns && killed < kKills; ++run) {
    const std::string db = Fresh(small_, "segment.mogra");
    const microseconds at(delay(random_));
    const test::Outcome outcome = Mogra(db, command, at);
    if (!outcome.killed) continue;
    ++killed;
    const std::string what = "segment killed after " + std::to_string(at.count()) + " us";
    ExpectCheckPasses(db, what);
    EXPECT_EQ(Clips(db, "confirmed"), confirmed) << what;
    // One command is one transaction (issue 22): every take keeps its old proposals, or every
    // take has its new ones.
    const auto now = Clips(db, "proposed");
    EXPECT_TRUE(now == before || now == after) << what << ": half segmented";
    committed += now == after;
    ASSERT_EQ(Mogra(db, command).exit_code, 0) << what;  // the rerun completes the work
    EXPECT_EQ(Clips(db, "proposed"), after) << what;
    ExpectCheckPasses(db, what + ", then rerun");
  }
  EXPECT_EQ(killed, kKills) << "runs must be killed mid-way for the test to mean anything";
  std::printf("segment --all: %d kills (%d after the commit), full run %.2f s\n", killed, committed,
              full.count() / 1e6);
}

// label --propagate relabels every proposal in one transaction: all or nothing.
TEST_F(OperationsCrash, LabelPropagate) {
  const std::vector<std::string> command{"label", "--propagate", "--k", "3"};
  const auto before = Clips(small_, "proposed");
  const std::string reference = Fresh(small_, "reference.mogra");
  const microseconds full = Time([&] { ASSERT_EQ(Mogra(reference, command).exit_code, 0); });
  const auto after = Clips(reference, "proposed");
  ASSERT_NE(before, after) << "propagation must relabel something";
  std::uniform_int_distribution<int64_t> delay(0, full.count());
  int killed = 0;
  for (int run = 0; run < kMaxRuns && killed < kKills; ++run) {
    const std::string db = Fresh(small_, "propagate.mogra");
    const microseconds at(delay(random_));
    if (!Mogra(db, command, at).killed) continue;
    ++killed;
    const std::string what = "propagate killed after " + std::to_string(at.count()) + " us";
    ExpectCheckPasses(db, what);
    const auto now = Clips(db, "proposed");
    EXPECT_TRUE(now == before || now == after) << what << ": half propagated";
  }
  EXPECT_EQ(killed, kKills);
  std::printf("label --propagate: %d kills, full run %.2f s\n", killed, full.count() / 1e6);
}

// The transition index directory: after a kill it loads, or is rebuilt as missing or stale;
// never corrupt, and never a file of one build with the manifest of another.
TEST_F(OperationsCrash, Index) {
  const std::string reference = Fresh(small_, "reference.mogra");
  const microseconds full = Time([&] {
    ASSERT_EQ(Mogra(reference, {"index", "--rebuild"}).exit_code, 0);
  });
  std::uniform_int_distribution<int64_t> delay(0, full.count());
  int killed = 0;
  for (int run = 0; run < kMaxRuns && killed < kKills; ++run) {
    // Half the runs replace an existing index (from the reference), half build the first one.
    const std::string db = Fresh(run % 2 ? reference : small_, "index.mogra");
    const microseconds at(delay(random_));
    if (!Mogra(db, {"index", "--rebuild"}, at).killed) continue;
    ++killed;
    const std::string what = "index killed after " + std::to_string(at.count()) + " us";
    ExpectCheckPasses(db, what);
    const test::Outcome status = Mogra(db, {"index", "--json"});
    ASSERT_EQ(status.exit_code, 0) << what << "\n" << status.out;
    const json report = json::parse(status.out, nullptr, false);
    ASSERT_TRUE(report.is_object()) << what << "\n" << status.out;
    EXPECT_NE(report["previous"], "corrupt") << what << "\n" << status.out;
    EXPECT_NE(report["previous"], "stale") << what << ": nothing changed the clips";
  }
  EXPECT_EQ(killed, kKills);
  std::printf("index: %d kills, full run %.2f s\n", killed, full.count() / 1e6);
}

// relate adds one relation (with its log entry) or nothing.
TEST_F(OperationsCrash, Relate) {
  const auto clips = Clips(small_, "confirmed");
  ASSERT_GE(clips.size(), 2u);
  const std::string db0 = Fresh(small_, "ids.mogra");
  const json all = json::parse(Mogra(db0, {"query", "--json"}).out);
  // Two confirmed clips of one take: clips of different takes relate only within a session
  // (the relate rule), and the sample databases import their takes without one.
  int64_t a = 0, b = 0;
  std::map<int64_t, int64_t> first_of_take;
  for (const json& c : all) {
    if (c["status"] != "confirmed") continue;
    const auto [it, inserted] = first_of_take.emplace(TakeOf(c), c["id"].get<int64_t>());
    if (!inserted) {
      a = it->second;
      b = c["id"].get<int64_t>();
      break;
    }
  }
  ASSERT_TRUE(a && b && a != b);
  const std::vector<std::string> command{"relate", "clip:" + std::to_string(a),
                                         "clip:" + std::to_string(b), "pass->catch"};
  test::Outcome first;
  const microseconds full = Time([&] { first = Mogra(db0, command); });
  ASSERT_EQ(first.exit_code, 0) << first.out;
  const auto relations = [&](const std::string& db) {
    const json shown = json::parse(
        Mogra(db, {"clip", "show", "clip:" + std::to_string(a), "--json"}).out, nullptr, false);
    return shown.is_object() ? shown["relations"].size() : size_t{99};
  };
  std::uniform_int_distribution<int64_t> delay(0, full.count());
  int killed = 0, added = 0;
  for (int run = 0; run < kMaxRuns && killed < kKills; ++run) {
    const std::string db = Fresh(small_, "relate.mogra");
    const microseconds at(delay(random_));
    if (!Mogra(db, command, at).killed) continue;
    ++killed;
    const std::string what = "relate killed after " + std::to_string(at.count()) + " us";
    ExpectCheckPasses(db, what);
    const size_t n = relations(db);
    EXPECT_TRUE(n == 0 || n == 1) << what << ": " << n << " relations";
    added += n == 1;
  }
  EXPECT_EQ(killed, kKills);
  std::printf("relate: %d kills (%d after the commit), full run %.2f s\n", killed, added,
              full.count() / 1e6);
}

// synth's output directory: complete or absent, or the previous complete one when it replaces
// it. The kills land while it writes: a random delay after its staging directory appears.
TEST_F(OperationsCrash, SynthOutputs) {
  ASSERT_FALSE(library_.empty()) << library_error_;
  const auto synth = [&](const std::string& out, int seed) {
    return std::vector<std::string>{test::MograBinary(),
                                    "--db",
                                    library_,
                                    "synth",
                                    kSource + "/examples/diagrams/screen.json",
                                    "-o",
                                    out,
                                    "--seed",
                                    std::to_string(seed),
                                    "--chains",
                                    "1",
                                    "--iterations",
                                    "40",
                                    "--time-limit",
                                    "0"};
  };
  const fs::path old_run = work_.path() / "old";
  ASSERT_EQ(test::RunProcess(synth(old_run.string(), 1)).exit_code, 0);
  const std::string old_state = test::ReadTextFile(old_run / "state.json");
  // Complete: every file there, the JSON files whole.
  const auto complete = [](const fs::path& out, std::string& why) {
    for (const char* name : {"scene.glb", "report.json", "court.svg", "state.json", "A1.bvh",
                             "A2.bvh", "A3.bvh", "D1.bvh", "D2.bvh"}) {
      if (!fs::is_regular_file(out / name) || fs::file_size(out / name) == 0) {
        why = std::string("missing or empty ") + name;
        return false;
      }
    }
    for (const char* name : {"report.json", "state.json"}) {
      if (json::parse(test::ReadTextFile(out / name), nullptr, false).is_discarded()) {
        why = std::string(name) + " is not whole";
        return false;
      }
    }
    return true;
  };
  std::string why;
  ASSERT_TRUE(complete(old_run, why)) << why;

  // Waits for the staging directory under `parent` (while `process` runs); true when it appeared.
  const auto wait_for_staging = [](test::BackgroundProcess& process, const fs::path& parent) {
    while (process.running()) {
      for (const auto& entry : fs::directory_iterator(parent))
        if (entry.path().filename().string().rfind(".out.partial-", 0) == 0) return true;
      std::this_thread::sleep_for(microseconds(200));
    }
    return false;
  };
  // How long the writing takes: from the staging directory's appearance to the exit.
  microseconds writing(0);
  {
    const fs::path parent = work_.path() / "timing";
    fs::create_directories(parent);
    test::BackgroundProcess process(synth((parent / "out").string(), 2), parent.string() + ".log");
    ASSERT_TRUE(wait_for_staging(process, parent));
    const auto seen = Clock::now();
    while (process.running()) std::this_thread::sleep_for(microseconds(200));
    writing = std::chrono::duration_cast<microseconds>(Clock::now() - seen);
    ASSERT_TRUE(complete(parent / "out", why)) << why;
  }
  // Kills spread over the writing and a little past it (those find the new output complete).
  std::uniform_int_distribution<int64_t> delay(0, writing.count() * 3 / 2);
  int killed = 0, absent = 0, kept_old = 0, new_one = 0;
  for (int run = 0; run < kMaxRuns && killed < kKills; ++run) {
    const bool replace = run % 2 == 1;
    const fs::path parent = work_.path() / ("run" + std::to_string(run));
    const fs::path out = parent / "out";
    fs::create_directories(parent);
    if (replace) fs::copy(old_run, out, fs::copy_options::recursive);
    test::BackgroundProcess process(synth(out.string(), 2), (parent.string() + ".log"));
    // Wait for the staging directory, then kill at a random moment of the writing.
    if (wait_for_staging(process, parent))
      std::this_thread::sleep_for(microseconds(delay(random_)));
    const test::Outcome outcome = process.Kill();
    if (!outcome.killed) continue;
    ++killed;
    const std::string what = "synth killed " + std::string(replace ? "replacing" : "creating") +
                             " (run " + std::to_string(run) + ")";
    for (const auto& entry : fs::directory_iterator(parent)) {
      const std::string name = entry.path().filename().string();
      EXPECT_TRUE(name == "out" || name[0] == '.') << what << ": " << name << " beside the output";
    }
    if (!fs::exists(out)) {
      EXPECT_FALSE(replace) << what << ": the previous output is gone";
      ++absent;
    } else {
      EXPECT_TRUE(complete(out, why)) << what << ": " << why;
      const bool is_old = test::ReadTextFile(out / "state.json") == old_state;
      (is_old ? kept_old : new_one) += 1;
      EXPECT_TRUE(replace || !is_old) << what;
    }
    // The next run into the same place cleans the staging debris and completes.
    const test::Outcome again = test::RunProcess(synth(out.string(), 2));
    EXPECT_EQ(again.exit_code, 0) << what << "\n" << again.out;
    EXPECT_TRUE(complete(out, why)) << what << ", then rerun: " << why;
    for (const auto& entry : fs::directory_iterator(parent))
      EXPECT_EQ(entry.path().filename(), "out") << what << ", then rerun: debris left";
  }
  EXPECT_EQ(killed, kKills);
  std::printf(
      "synth: %d kills while writing (%.0f ms; output absent %d, previous kept %d, new complete "
      "%d)\n",
      killed, writing.count() / 1e3, absent, kept_old, new_one);
}

}  // namespace
}  // namespace mogra
