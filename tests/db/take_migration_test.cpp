// mogra migrate: a database of layout 1 take files (as mogra wrote them before layout 2) is
// rewritten in layout 2 with the same channels; killed at every step of its protocol, it leaves
// every take readable and a second run finishes the job.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>

#include "db/check.h"
#include "db/import.h"
#include "db/library.h"
#include "db/sha256.h"
#include "db/take_migration.h"
#include "db/take_store.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;

constexpr int kTakes = 5;

// A database whose take files are all layout 1, and the data hashes of its takes.
std::vector<std::string> OldDatabase(const test::TempDir& dir, const std::string& db) {
  for (int i = 0; i < kTakes; ++i) {
    test::WriteTextFile(dir / ("take" + std::to_string(i) + ".bvh"), test::TinyBvh(300 + 97 * i));
  }
  auto library = Library::Create(db);
  EXPECT_TRUE(library.ok());
  ImportOptions options;
  for (int i = 0; i < kTakes; ++i) {
    options.inputs.push_back((dir / ("take" + std::to_string(i) + ".bvh")).string());
  }
  options.layout = TakeLayout::kFrameScanlines;
  options.zip_level = 1;
  options.jobs = 1;
  auto report = ImportFiles(*library, options);
  EXPECT_TRUE(report.ok());
  EXPECT_EQ(report->imported, static_cast<size_t>(kTakes));
  std::vector<std::string> hashes;
  auto takes = library->ListTakes();
  EXPECT_TRUE(takes.ok());
  if (!takes) return hashes;
  for (const TakeRecord& take : *takes) {
    EXPECT_EQ(take.layout, 1);
    hashes.push_back(take.data_sha256);
  }
  return hashes;
}

// Every take reads back with its recorded hash, and check agrees with the catalog.
void ExpectIntact(const std::string& db, const std::vector<std::string>& hashes,
                  bool all_migrated) {
  auto library = Library::Open(db);
  ASSERT_TRUE(library.ok());
  auto takes = library->ListTakes();
  ASSERT_TRUE(takes.ok());
  ASSERT_EQ(takes->size(), hashes.size());
  for (size_t i = 0; i < takes->size(); ++i) {
    auto take = library->LoadTake((*takes)[i].id);
    ASSERT_TRUE(take.ok()) << take.error().message;
    EXPECT_EQ(Sha256Hex(take->motion.values()), hashes[i]) << "take " << i;
    auto info = ReadTakeExrInfo(library->TakeFilePath((*takes)[i].id));
    ASSERT_TRUE(info.ok());
    if (all_migrated) {
      EXPECT_EQ((*takes)[i].layout, 2);
      EXPECT_EQ(info->layout, TakeLayout::kChannelChunks);
      EXPECT_EQ(static_cast<uintmax_t>((*takes)[i].exr_bytes),
                fs::file_size(library->TakeFilePath((*takes)[i].id)));
    }
  }
  if (all_migrated) {
    auto check = CheckLibrary(*library, false);
    ASSERT_TRUE(check.ok());
    for (const CheckIssue& issue : check->issues) {
      // A kill can leave a temp file: harmless debris, which check reports as such.
      EXPECT_EQ(issue.kind, CheckIssue::Kind::kDebris) << issue.subject << ": " << issue.message;
    }
    EXPECT_TRUE(check->consistent());
    EXPECT_EQ(check->takes_by_layout.count(1), 0u);
  }
}

TEST(TakeMigration, RewritesOldTakesBitForBit) {
  test::TempDir dir;
  const std::string db = (dir / "lib.mogra").string();
  const std::vector<std::string> hashes = OldDatabase(dir, db);
  {
    auto library = Library::Open(db);
    ASSERT_TRUE(library.ok());
    auto check = CheckLibrary(*library, false);
    ASSERT_TRUE(check.ok());
    EXPECT_TRUE(check->consistent());  // old files are consistent, only older
    EXPECT_EQ(check->takes_by_layout[1], static_cast<size_t>(kTakes));
    MigrateOptions dry;
    dry.dry_run = true;
    auto counted = MigrateTakes(*library, dry);
    ASSERT_TRUE(counted.ok());
    EXPECT_EQ(counted->pending, static_cast<size_t>(kTakes));
    EXPECT_EQ(counted->rewritten, 0u);
    auto report = MigrateTakes(*library);
    ASSERT_TRUE(report.ok());
    EXPECT_EQ(report->rewritten, static_cast<size_t>(kTakes));
    EXPECT_TRUE(report->failures.empty());
    EXPECT_LT(report->bytes_after, report->bytes_before);
    auto again = MigrateTakes(*library);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(again->pending, 0u);
  }
  ExpectIntact(db, hashes, true);
  // No temp file is left after a complete run.
  for (const auto& entry : fs::directory_iterator(dir / "lib.mogra" / "takes")) {
    EXPECT_NE(entry.path().filename().string()[0], '.') << entry.path();
  }
}

// A file whose channels no longer match the catalog is never rewritten: it is reported.
TEST(TakeMigration, LeavesCorruptTakesAlone) {
  test::TempDir dir;
  const std::string db = (dir / "lib.mogra").string();
  OldDatabase(dir, db);
  auto library = Library::Open(db);
  ASSERT_TRUE(library.ok());
  ASSERT_TRUE(library->connection().Exec("UPDATE takes SET data_sha256 = 'bad' WHERE id = 2").ok());
  const std::string before = test::ReadTextFile(library->TakeFilePath(2));
  auto report = MigrateTakes(*library);
  ASSERT_TRUE(report.ok());
  EXPECT_EQ(report->rewritten, static_cast<size_t>(kTakes - 1));
  ASSERT_EQ(report->failures.size(), 1u);
  EXPECT_NE(report->failures[0].find("take:2: "), std::string::npos) << report->failures[0];
  EXPECT_NE(report->failures[0].find("does not match its recorded hash"), std::string::npos);
  EXPECT_EQ(test::ReadTextFile(library->TakeFilePath(2)), before);
}

// The migration in a child process that kills itself (SIGKILL) the `occurrence`-th time it
// reaches `step`; true if it died that way.
bool MigrateAndDie(const std::string& db, const std::string& step, int occurrence) {
  const pid_t child = ::fork();
  if (child == 0) {
    auto library = Library::Open(db);
    if (!library) ::_exit(3);
    int seen = 0;
    MigrateOptions options;
    options.on_protocol_step = [&](const char* reached) {
      if (step == reached && ++seen == occurrence) std::raise(SIGKILL);
    };
    auto report = MigrateTakes(*library, options);
    ::_exit(report.ok() ? 0 : 4);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

class KilledMigration : public ::testing::TestWithParam<const char*> {};

TEST_P(KilledMigration, ResumesAndLosesNothing) {
  test::TempDir dir;
  const std::string db = (dir / "lib.mogra").string();
  const std::vector<std::string> hashes = OldDatabase(dir, db);
  // Killed during the third take: two are done, the third is wherever the step left it.
  ASSERT_TRUE(MigrateAndDie(db, GetParam(), 3)) << GetParam();
  ExpectIntact(db, hashes, false);  // every take still reads, in whichever layout it is
  {
    auto library = Library::Open(db);
    ASSERT_TRUE(library.ok());
    auto resumed = MigrateTakes(*library);
    ASSERT_TRUE(resumed.ok());
    EXPECT_TRUE(resumed->failures.empty());
    // Two takes were committed before the kill; after "renamed" the third only needs its row.
    EXPECT_EQ(resumed->pending, static_cast<size_t>(kTakes - 2) -
                                    (std::string(GetParam()) == "after-commit" ? 1 : 0));
    const bool renamed_uncommitted =
        std::string(GetParam()) == "renamed" || std::string(GetParam()) == "before-commit";
    EXPECT_EQ(resumed->resumed, renamed_uncommitted ? 1u : 0u);
  }
  ExpectIntact(db, hashes, true);
}

INSTANTIATE_TEST_SUITE_P(EveryStep, KilledMigration,
                         ::testing::Values("written", "renamed", "before-commit", "after-commit"),
                         [](const auto& step) {
                           std::string name = step.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace mogra
