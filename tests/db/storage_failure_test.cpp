// Full disk and read-only database (issue 16): import, segment and synth outputs on a full file
// system (a small tmpfs filled up, or RLIMIT_FSIZE) and on a read-only database directory (the
// tmpfs remounted read-only: chmod does not stop root). Each must fail with a clear error that
// names the path, leave nothing half written, and leave the database consistent (`mogra check`
// passes once the space is back). Mounting needs root (CI is root); the tests skip cleanly when
// it is not permitted. The annotator's writes are covered in tests/annotate_server.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "tests/db/sample_databases.h"
#include "tests/support/process.h"
#include "tests/support/test_support.h"
#include "tests/support/tmpfs.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::Mogra;
using test::Tmpfs;
const std::string kSource = MOGRA_SOURCE_DIR;

size_t TakeCount(const std::string& db) {
  const json takes = json::parse(Mogra(db, {"takes", "--json"}).out, nullptr, false);
  return takes.is_array() ? takes.size() : 0;
}

// Every clip as text, for before/after comparisons.
std::multiset<std::string> ClipRows(const std::string& db) {
  std::multiset<std::string> rows;
  const json clips = json::parse(Mogra(db, {"query", "--json"}).out, nullptr, false);
  for (const json& c : clips.is_array() ? clips : json::array()) {
    rows.insert(c["take"].dump() + " " + c["first"].dump() + " " + c["end"].dump() + " " +
                c["symbol"].get<std::string>() + " " + c["status"].get<std::string>());
  }
  return rows;
}

// Files of takes/ that are not take files with a catalog row: what a failed write left.
std::vector<std::string> Leftovers(const std::string& db) {
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(fs::path(db) / "takes")) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] == '.' || entry.path().extension() != ".exr") left.push_back(name);
  }
  return left;
}

void ExpectCheckPasses(const std::string& db, const std::string& what) {
  const test::Outcome check = Mogra(db, {"check"});
  EXPECT_EQ(check.exit_code, 0) << what << "\n" << check.out;
}

std::vector<std::string> SomeSampleFiles(size_t count) {
  const auto files = test::SampleBvhFiles();
  std::vector<std::string> chosen;
  for (size_t i = 0; i < files.size() && chosen.size() < count;
       i += std::max<size_t>(1, files.size() / count))
    chosen.push_back(files[i].string());
  return chosen;
}

class StorageFailure : public ::testing::Test {
 protected:
  void SetUp() override {
    if (test::SampleBvhFiles().size() < 16) GTEST_SKIP() << "needs the sample corpus";
  }
};

TEST_F(StorageFailure, ImportOnAFullDisk) {
  Tmpfs disk(64u << 20);
  if (!disk.ok()) GTEST_SKIP() << disk.why();
  const std::string db = (disk.path() / "lib.mogra").string();
  ASSERT_EQ(test::RunProcess({test::MograBinary(), "init", db}).exit_code, 0);
  disk.Fill(256u << 10);  // room for the catalog's journal, not for the take files
  std::vector<std::string> import{"import", "--jobs", "2"};
  for (const std::string& file : SomeSampleFiles(8)) import.push_back(file);
  const test::Outcome full = Mogra(db, import);
  EXPECT_EQ(full.exit_code, 1) << full.out;
  EXPECT_NE(full.out.find("No space left on device"), std::string::npos) << full.out;
  EXPECT_NE(full.out.find(db + "/takes/"), std::string::npos) << "the message names the path\n"
                                                              << full.out;
  EXPECT_TRUE(Leftovers(db).empty()) << "a temp file was left: " << Leftovers(db)[0];
  const size_t imported = TakeCount(db);
  disk.Unfill();
  ExpectCheckPasses(db, "after the full disk");  // no repair needed: nothing half written
  const test::Outcome again = Mogra(db, import);
  EXPECT_EQ(again.exit_code, 0) << again.out;
  EXPECT_GT(TakeCount(db), imported);
  ExpectCheckPasses(db, "after the import with space");
}

// Without root: RLIMIT_FSIZE makes every write past the limit fail (EFBIG), like a full disk
// for files that grow past it.
TEST_F(StorageFailure, ImportPastTheFileSizeLimit) {
  // The limit must pass the catalog's files (about 150 kB of SQLite pages and WAL) and stop a take
  // file. Layout 2 stores a short take in less than that, so the test imports the corpus's three
  // largest files without deflate (--zip-level 0), and sets the limit halfway between the two
  // kinds of file as measured by the same import without a limit.
  std::vector<std::string> files;
  for (const fs::path& file : test::SampleBvhFiles()) files.push_back(file.string());
  std::sort(files.begin(), files.end(), [](const std::string& a, const std::string& b) {
    return fs::file_size(a) > fs::file_size(b);
  });
  files.resize(std::min<size_t>(files.size(), 3));
  const std::vector<std::string> import_options{"import", "--jobs", "2", "--zip-level", "0"};
  uintmax_t largest_take = 0;
  uintmax_t largest_other = 0;
  {
    test::TempDir probe;
    const std::string probe_db = (probe.path() / "lib.mogra").string();
    ASSERT_EQ(test::RunProcess({test::MograBinary(), "init", probe_db}).exit_code, 0);
    std::vector<std::string> probe_import = import_options;
    probe_import.insert(probe_import.end(), files.begin(), files.end());
    ASSERT_EQ(Mogra(probe_db, probe_import).exit_code, 0);
    for (const auto& entry : fs::recursive_directory_iterator(probe_db)) {
      if (!entry.is_regular_file()) continue;
      const bool take = entry.path().parent_path().filename() == "takes";
      uintmax_t& largest = take ? largest_take : largest_other;
      largest = std::max(largest, entry.file_size());
    }
  }
  ASSERT_GT(largest_take, largest_other * 3 / 2)
      << "the catalog (" << largest_other << " bytes) is too large beside the largest take ("
      << largest_take << " bytes) to test this";
  const uintmax_t limit = largest_other + (largest_take - largest_other) / 2;

  test::TempDir dir;
  const std::string db = (dir.path() / "lib.mogra").string();
  ASSERT_EQ(test::RunProcess({test::MograBinary(), "init", db}).exit_code, 0);
  std::vector<std::string> args{test::MograBinary(), "--db", db};
  args.insert(args.end(), import_options.begin(), import_options.end());
  args.insert(args.end(), files.begin(), files.end());
  test::ProcessOptions limited;
  limited.file_size_limit = static_cast<long>(limit);
  const test::Outcome outcome = test::RunProcess(args, limited);
  EXPECT_EQ(outcome.exit_code, 1) << outcome.out;
  EXPECT_NE(outcome.out.find("File too large"), std::string::npos) << outcome.out;
  EXPECT_NE(outcome.out.find(db + "/takes/"), std::string::npos) << outcome.out;
  EXPECT_TRUE(Leftovers(db).empty());
  ExpectCheckPasses(db, "after the file size limit");
}

TEST_F(StorageFailure, SegmentOnAFullDisk) {
  const test::SampleDatabases* databases = test::GetSampleDatabases();
  ASSERT_TRUE(databases && !databases->small.empty()) << (databases ? databases->error : "");
  Tmpfs disk(256u << 20);
  if (!disk.ok()) GTEST_SKIP() << disk.why();
  const std::string db = (disk.path() / "small.mogra").string();
  test::CopyDatabase(databases->small, db, /*link=*/false);
  const auto before = ClipRows(db);
  disk.Fill(48u << 10);
  const test::Outcome full = Mogra(db, {"segment", "--all", "--method", "contacts"});
  ASSERT_NE(full.exit_code, 0) << "the segmentation fitted in 48 kB: make the disk fuller\n"
                               << full.out;
  EXPECT_TRUE(full.out.find("disk is full") != std::string::npos ||
              full.out.find("No space left on device") != std::string::npos)
      << full.out;
  EXPECT_NE(full.out.find(db), std::string::npos) << "the message names the catalog\n" << full.out;
  disk.Unfill();
  ExpectCheckPasses(db, "after segment on a full disk");
  // Takes are segmented one transaction each: the ones before the failure are done, the rest
  // untouched; a rerun with space finishes.
  const test::Outcome again = Mogra(db, {"segment", "--all", "--method", "contacts"});
  EXPECT_EQ(again.exit_code, 0) << again.out;
  EXPECT_NE(ClipRows(db), before);
  ExpectCheckPasses(db, "after the rerun");
}

TEST_F(StorageFailure, SynthOutputsOnAFullDisk) {
  const test::SampleDatabases* databases = test::GetSampleDatabases();
  ASSERT_TRUE(databases && !databases->library.empty()) << (databases ? databases->error : "");
  Tmpfs disk(8u << 20);
  if (!disk.ok()) GTEST_SKIP() << disk.why();
  const fs::path out = disk.path() / "screen";
  const std::vector<std::string> synth{"synth",        kSource + "/examples/diagrams/screen.json",
                                       "-o",           out.string(),
                                       "--chains",     "1",
                                       "--iterations", "40",
                                       "--time-limit", "0"};
  disk.Fill(64u << 10);
  const test::Outcome full = Mogra(databases->library, synth);
  EXPECT_EQ(full.exit_code, 1) << full.out;
  EXPECT_NE(full.out.find("No space left on device"), std::string::npos) << full.out;
  EXPECT_NE(full.out.find(out.string()), std::string::npos) << "the message names the output\n"
                                                            << full.out;
  EXPECT_FALSE(fs::exists(out)) << "half an output directory";
  for (const auto& entry : fs::directory_iterator(disk.path()))
    EXPECT_EQ(entry.path().filename(), "filler") << "left behind: " << entry.path();
  disk.Unfill();
  const test::Outcome again = Mogra(databases->library, synth);
  EXPECT_EQ(again.exit_code, 0) << again.out;
  EXPECT_TRUE(fs::exists(out / "state.json"));
}

TEST_F(StorageFailure, ReadOnlyDatabase) {
  const test::SampleDatabases* databases = test::GetSampleDatabases();
  ASSERT_TRUE(databases && !databases->small.empty()) << (databases ? databases->error : "");
  Tmpfs disk(256u << 20);
  if (!disk.ok()) GTEST_SKIP() << disk.why();
  const std::string db = (disk.path() / "small.mogra").string();
  test::CopyDatabase(databases->small, db, /*link=*/false);
  const auto before = ClipRows(db);
  const size_t takes = TakeCount(db);
  ASSERT_TRUE(disk.SetReadOnly(true)) << std::strerror(errno);
  const auto expect_refused = [&](const std::vector<std::string>& args, const std::string& what) {
    const test::Outcome refused = Mogra(db, args);
    EXPECT_NE(refused.exit_code, 0) << what << "\n" << refused.out;
    EXPECT_NE(refused.out.find(db), std::string::npos)
        << what << ": the message names the database\n"
        << refused.out;
    EXPECT_TRUE(refused.out.find("read-only") != std::string::npos ||
                refused.out.find("readonly") != std::string::npos ||
                refused.out.find("Read-only") != std::string::npos)
        << what << ": the message says why\n"
        << refused.out;
  };
  expect_refused({"import", SomeSampleFiles(20).back()}, "import");
  expect_refused({"segment", "--all", "--method", "contacts"}, "segment");
  expect_refused({"clip", "add", "take:1", "0", "10", "walk"}, "clip add");
  // Synth into a read-only directory (the database elsewhere).
  if (!databases->library.empty()) {
    const fs::path out = disk.path() / "screen";
    const test::Outcome refused =
        Mogra(databases->library,
              {"synth", kSource + "/examples/diagrams/screen.json", "-o", out.string(), "--chains",
               "1", "--iterations", "20", "--time-limit", "0"});
    EXPECT_EQ(refused.exit_code, 1) << refused.out;
    EXPECT_NE(refused.out.find(out.string()), std::string::npos) << refused.out;
    EXPECT_NE(refused.out.find("Read-only file system"), std::string::npos) << refused.out;
  }
  ASSERT_TRUE(disk.SetReadOnly(false));
  ExpectCheckPasses(db, "after the read-only attempts");
  EXPECT_EQ(ClipRows(db), before);
  EXPECT_EQ(TakeCount(db), takes);
}

}  // namespace
}  // namespace mogra
