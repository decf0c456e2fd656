// Crash consistency and concurrency, with real `mogra` processes.
//
// An import is killed (SIGKILL) at each named step of the commit protocol (by the test-only
// importer tests/db/crash_import.cpp) and at random moments;
// afterwards `mogra check` must find nothing but orphan files, `check --repair` must clean them,
// and a new import must complete. Two imports into one database at once must both succeed.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "tests/support/process.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;

using test::Outcome;

// Runs `args` with extra environment entries; sends it `signal` after `kill_after` when given.
Outcome RunProcess(const std::vector<std::string>& args, const std::vector<std::string>& env = {},
                   std::optional<std::chrono::microseconds> kill_after = std::nullopt,
                   int signal = SIGKILL) {
  return test::RunProcess(args, test::ProcessOptions{env, kill_after, std::nullopt, signal});
}

class CrashTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // The real corpus when present (realistic sizes and counts), else generated files.
    inputs_ = test::SamplesDir().string();
    if (!fs::is_directory(inputs_)) {
      fs::create_directories(dir_ / "gen");
      for (int i = 0; i < 40; ++i)
        test::WriteTextFile(dir_ / "gen" / (std::to_string(i) + ".bvh"), test::TinyBvh(200 + i));
      inputs_ = (dir_ / "gen").string();
    }
  }
  std::string NewDatabase(const std::string& name) {
    const std::string db = (dir_ / name).string();
    EXPECT_EQ(RunProcess({test::MograBinary(), "init", db}).exit_code, 0);
    return db;
  }
  Outcome Import(const std::string& db, const std::vector<std::string>& env = {},
                 std::optional<std::chrono::microseconds> kill_after = std::nullopt,
                 int signal = SIGKILL) {
    return RunProcess({test::MograBinary(), "--db", db, "import", inputs_, "--jobs", "2"}, env,
                      kill_after, signal);
  }
  // tests/db/crash_import.cpp, next to mogra in the build's bin/.
  static std::string CrashImporter() {
    return (fs::path(test::MograBinary()).parent_path() / "mogra_crash_import").string();
  }
  // After a crash: only orphan files may be wrong, repair removes them, the catalog stays usable.
  void ExpectConsistentAfterCrash(const std::string& db, const std::string& what) {
    const Outcome check = RunProcess({test::MograBinary(), "--db", db, "check", "--json"});
    ASSERT_TRUE(check.exit_code == 0 || check.exit_code == 1) << what << "\n" << check.out;
    const auto report = nlohmann::json::parse(check.out.substr(check.out.find('{')));
    for (const auto& issue : report["issues"]) {
      // A killed import's temp files are debris (its process is gone); a renamed file whose
      // transaction never committed is an orphan.
      EXPECT_TRUE(issue["kind"] == "orphan-file" || issue["kind"] == "import-debris")
          << what << ": " << issue.dump();
    }
    const Outcome repair = RunProcess({test::MograBinary(), "--db", db, "check", "--repair"});
    EXPECT_EQ(repair.exit_code, 0) << what << "\n" << repair.out;
    const Outcome clean = RunProcess({test::MograBinary(), "--db", db, "check"});
    EXPECT_EQ(clean.exit_code, 0) << what << "\n" << clean.out;
    EXPECT_NE(clean.out.find("consistent"), std::string::npos) << clean.out;
  }
  size_t TakeCount(const std::string& db) {
    const Outcome takes = RunProcess({test::MograBinary(), "--db", db, "takes", "--json"});
    return nlohmann::json::parse(takes.out).size();
  }

  test::TempDir dir_;
  std::string inputs_;
};

TEST_F(CrashTest, KillAtEveryStepOfTheCommitProtocol) {
  size_t expected_takes = 0;
  {
    const std::string db = NewDatabase("reference.mogra");
    ASSERT_EQ(Import(db).exit_code, 0);
    expected_takes = TakeCount(db);
    ASSERT_GT(expected_takes, 0u);
  }
  for (const char* point : {"exr-written", "renamed", "before-commit", "after-commit"}) {
    const std::string db = NewDatabase(std::string("at-") + point + ".mogra");
    const Outcome crashed = RunProcess({CrashImporter(), db, inputs_, point});
    ASSERT_TRUE(crashed.killed) << point << ": the crash point was not reached\n" << crashed.out;
    ExpectConsistentAfterCrash(db, point);
    // The interrupted import resumes: what committed stays, the rest is imported now.
    const Outcome resumed = Import(db);
    EXPECT_EQ(resumed.exit_code, 0) << point << "\n" << resumed.out;
    EXPECT_EQ(TakeCount(db), expected_takes) << point;
    ExpectConsistentAfterCrash(db, std::string(point) + " then resumed");
  }
}

TEST_F(CrashTest, KillAtRandomMoments) {
  // How long a whole import takes here, to spread the kills over it.
  const std::string timing_db = NewDatabase("timing.mogra");
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(Import(timing_db).exit_code, 0);
  const auto full = std::chrono::duration_cast<std::chrono::microseconds>(
      std::chrono::steady_clock::now() - start);
  const size_t expected_takes = TakeCount(timing_db);

  // Kill times spread over the import. A run that finishes before its kill does not count;
  // keep going until 20 runs were killed mid-import (timing varies with machine load).
  std::mt19937 random(20261213);
  std::uniform_int_distribution<int64_t> delay(0, full.count() * 9 / 10);
  int killed = 0;
  for (int run = 0; run < 60 && killed < 20; ++run) {
    const std::string db = NewDatabase("random-" + std::to_string(run) + ".mogra");
    const auto kill_after = std::chrono::microseconds(delay(random));
    const Outcome outcome = Import(db, {}, kill_after);
    killed += outcome.killed;
    ExpectConsistentAfterCrash(db, "run " + std::to_string(run) + " killed after " +
                                       std::to_string(kill_after.count()) + " us");
    EXPECT_EQ(Import(db).exit_code, 0);
    EXPECT_EQ(TakeCount(db), expected_takes);
    fs::remove_all(db);
  }
  EXPECT_EQ(killed, 20) << "20 imports must be killed mid-way for the test to mean anything";
}

size_t TempFiles(const std::string& db) {
  size_t count = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(db) / "takes")) {
    count += entry.path().filename().string().rfind(".import-", 0) == 0;
  }
  return count;
}

// Issue 22 item 3: Ctrl-C during an import of the corpus stops at a batch boundary, removes the
// process's own temp files, says how many takes were committed and exits 130; `check` is then
// clean and the same import finishes the job.
TEST_F(CrashTest, CtrlCStopsAtABatchBoundaryAndLeavesNoTempFiles) {
  const std::string timing_db = NewDatabase("ctrl-c-timing.mogra");
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(Import(timing_db).exit_code, 0);
  const auto full = std::chrono::duration_cast<std::chrono::microseconds>(
      std::chrono::steady_clock::now() - start);
  const size_t expected_takes = TakeCount(timing_db);
  int interrupted = 0;
  for (int run = 0; run < 12 && interrupted < 3; ++run) {
    const std::string db = NewDatabase("ctrl-c-" + std::to_string(run) + ".mogra");
    const auto after = std::chrono::microseconds(full.count() * (2 + run % 6) / 10);
    const Outcome outcome = Import(db, {}, after, SIGINT);
    const std::string what =
        "run " + std::to_string(run) + ", SIGINT after " + std::to_string(after.count()) + " us";
    if (outcome.exit_code == 0) continue;  // finished before the signal: does not count
    // Before main() has installed its handler (a loaded machine, a small corpus) SIGINT ends the
    // process at once; that is not mid-import and does not count, but only with nothing committed.
    if (outcome.signal == SIGINT && TakeCount(db) == 0 && outcome.out.empty()) continue;
    ++interrupted;
    EXPECT_EQ(outcome.exit_code, 130) << what << "\n" << outcome.out;
    EXPECT_NE(outcome.out.find("stopping after the current batch"), std::string::npos)
        << what << "\n"
        << outcome.out;
    const size_t committed = TakeCount(db);
    EXPECT_NE(outcome.out.find("interrupted: " + std::to_string(committed) + " take(s)"),
              std::string::npos)
        << what << "\n"
        << outcome.out;
    EXPECT_EQ(TempFiles(db), 0u) << what;
    const Outcome check = RunProcess({test::MograBinary(), "--db", db, "check"});
    EXPECT_EQ(check.exit_code, 0) << what << "\n" << check.out;
    EXPECT_EQ(check.out.find("orphan"), std::string::npos) << what << "\n" << check.out;
    EXPECT_EQ(Import(db).exit_code, 0) << what;
    EXPECT_EQ(TakeCount(db), expected_takes) << what;
    fs::remove_all(db);
  }
  EXPECT_GE(interrupted, 3)
      << "3 imports must be interrupted mid-way for the test to mean anything";
}

// Issue 22 item 3: what a dead import left (its pid is gone, nothing holds its lock) is debris:
// `check` passes with a note (a few named, the rest counted), and the next import removes it
// quietly, with a note.
TEST_F(CrashTest, ADeadImportsTempFilesAreDebrisNotDamage) {
  const std::string db = NewDatabase("debris.mogra");
  // The pid of a process that has exited: a child of this test, reaped.
  pid_t dead = 0;
  {
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ::waitpid(child, nullptr, 0);
    dead = child;
  }
  for (int i = 0; i < 5; ++i) {
    test::WriteTextFile(
        fs::path(db) / "takes" /
            (".import-" + std::to_string(dead) + "-debris" + std::to_string(i) + ".exr"),
        "partial");
  }
  const Outcome check = RunProcess({test::MograBinary(), "--db", db, "check"});
  EXPECT_EQ(check.exit_code, 0) << check.out;
  EXPECT_NE(check.out.find("import-debris"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("consistent"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("import-debris: … and 2 more like these"), std::string::npos)
      << check.out;
  EXPECT_EQ(TempFiles(db), 5u);  // check changes nothing without --repair
  const Outcome import = Import(db);
  EXPECT_EQ(import.exit_code, 0) << import.out;
  EXPECT_NE(import.out.find("removed 5 temp file(s) left in takes/ by an import that stopped"),
            std::string::npos)
      << import.out;
  EXPECT_EQ(TempFiles(db), 0u);
}

TEST_F(CrashTest, TwoProcessesImportIntoOneDatabaseAtOnce) {
  const std::string db = NewDatabase("shared.mogra");
  Outcome first, second;
  std::thread a([&] { first = Import(db); });
  std::thread b([&] { second = Import(db); });
  a.join();
  b.join();
  EXPECT_EQ(first.exit_code, 0) << first.out;
  EXPECT_EQ(second.exit_code, 0) << second.out;
  const std::string reference = NewDatabase("single.mogra");
  ASSERT_EQ(Import(reference).exit_code, 0);
  EXPECT_EQ(TakeCount(db), TakeCount(reference));  // each file once, whoever got there first
  const Outcome check = RunProcess({test::MograBinary(), "--db", db, "check"});
  EXPECT_EQ(check.exit_code, 0) << check.out;
}

}  // namespace
}  // namespace mogra
