// Library: create/open, import outcomes, check and repair.
#include <gtest/gtest.h>

#include <filesystem>

#include "db/check.h"
#include "db/import.h"
#include "db/library.h"
#include "importers/bvh_reader.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;

class LibraryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto library = Library::Create((dir_ / "lib.mogra").string());
    ASSERT_TRUE(library.ok()) << library.error().message;
    library_.emplace(std::move(*library));
  }
  std::string WriteBvh(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    test::WriteTextFile(path, text);
    return path.string();
  }
  ImportReport Import(std::vector<std::string> inputs, ImportOptions options = {}) {
    options.inputs = std::move(inputs);
    options.jobs = 2;
    auto report = ImportFiles(*library_, options);
    EXPECT_TRUE(report.ok()) << report.error().message;
    return report.ok() ? *report : ImportReport{};
  }
  size_t TakeCount() { return library_->ListTakes()->size(); }
  size_t FilesInTakeStore() {
    return static_cast<size_t>(std::distance(fs::directory_iterator(library_->TakesDirectory()),
                                             fs::directory_iterator()));
  }

  test::TempDir dir_;
  std::optional<Library> library_;
};

// Two performers in one file: both roots' channels on every frame line.
std::string TwoRootBvh() {
  return "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n"
         " JOINT A2\n {\n  OFFSET 0 10 0\n  CHANNELS 1 Zrotation\n  End Site\n  {\n   OFFSET 0 5 "
         "0\n  }\n }\n}\n"
         "ROOT B\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation "
         "Zrotation\n"
         " End Site\n {\n  OFFSET 0 20 0\n }\n}\n"
         "MOTION\nFrames: 2\nFrame Time: 0.01\n"
         "1 2 3 45 100 200 300 10 20 30\n4 5 6 46 101 201 301 11 21 31\n";
}

TEST(LibraryOpen, CreateRefusesAnExistingDatabaseAndOpenNeedsOne) {
  test::TempDir dir;
  const std::string path = (dir / "x.mogra").string();
  auto missing = Library::Open(path);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("no mogra database at"), std::string::npos);
  ASSERT_TRUE(Library::Create(path).ok());
  auto again = Library::Create(path);
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.error().code, ErrorCode::kAlreadyExists);
  test::WriteTextFile(dir / "file", "x");
  EXPECT_FALSE(Library::Create((dir / "file").string()).ok());
  // No staging directories are left next to the database.
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename().string().find(".init-"), std::string::npos) << entry.path();
  }
}

TEST_F(LibraryTest, ImportRecordsTheTake) {
  ImportOptions options;
  options.performer = "Ana";
  options.session = "2026-12-01";
  const ImportReport report = Import({WriteBvh("walk.bvh", test::TinyBvh(40))}, options);
  ASSERT_EQ(report.imported, 1u);
  ASSERT_EQ(report.files[0].take_ids.size(), 1u);
  auto take = library_->GetTake(report.files[0].take_ids[0]);
  ASSERT_TRUE(take.ok());
  EXPECT_EQ(take->name, "walk");
  EXPECT_EQ(take->frames, 40u);
  EXPECT_EQ(take->joint_count, 9u);
  EXPECT_EQ(take->channel_count, 30u);
  EXPECT_EQ(take->unit, "cm");
  EXPECT_DOUBLE_EQ(take->unit_scale, 0.01);
  EXPECT_NE(take->unit_method.find("leg chain"), std::string::npos) << take->unit_method;
  EXPECT_EQ(take->performer, "Ana");
  EXPECT_EQ(take->session, "2026-12-01");
  EXPECT_EQ(take->sha256.size(), 64u);
  EXPECT_TRUE(fs::exists(library_->TakeFilePath(take->id)));
  auto loaded = library_->LoadTake(take->id, 10, 20);
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(loaded->motion.frame_count(), 10u);
  // Root X position of frame 10 is 20 cm in the file: 0.2 m in the database.
  EXPECT_FLOAT_EQ(loaded->motion.at(0, 0), 0.2f);
}

TEST_F(LibraryTest, ReimportingTheSameBytesIsANoOp) {
  const std::string path = WriteBvh("a.bvh", test::TinyBvh(5));
  const ImportReport first = Import({path});
  ASSERT_EQ(first.imported, 1u);
  const int64_t revision = *library_->CatalogRevision();
  // Same bytes under another name, and the same file again, in one run.
  const std::string copy = WriteBvh("copy.bvh", test::TinyBvh(5));
  const ImportReport second = Import({path, copy});
  EXPECT_EQ(second.imported, 0u);
  EXPECT_EQ(second.unchanged, 2u);
  EXPECT_EQ(second.files[0].outcome, ImportOutcome::kUnchanged);
  EXPECT_EQ(second.files[0].take_ids, first.files[0].take_ids);
  EXPECT_EQ(TakeCount(), 1u);
  EXPECT_EQ(*library_->CatalogRevision(), revision);
}

TEST_F(LibraryTest, DuplicateContentWithinOneRunImportsOnce) {
  const ImportReport report =
      Import({WriteBvh("a.bvh", test::TinyBvh(7)), WriteBvh("b.bvh", test::TinyBvh(7))});
  EXPECT_EQ(report.imported, 1u);
  EXPECT_EQ(report.unchanged, 1u);
  EXPECT_EQ(TakeCount(), 1u);
}

TEST_F(LibraryTest, MultiRootFileBecomesOneTakePerRoot) {
  const ImportReport report = Import({WriteBvh("duo.bvh", TwoRootBvh())}, [] {
    ImportOptions options;
    options.metres_per_unit = 0.01;
    return options;
  }());
  ASSERT_EQ(report.imported, 1u) << (report.files.empty() ? "" : report.files[0].message);
  ASSERT_EQ(report.files[0].take_ids.size(), 2u);
  auto a = library_->LoadTake(report.files[0].take_ids[0]);
  auto b = library_->LoadTake(report.files[0].take_ids[1]);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->name, "duo#A");
  EXPECT_EQ(b->name, "duo#B");
  EXPECT_EQ(a->skeleton.channel_count(), 4u);
  EXPECT_EQ(b->skeleton.channel_count(), 6u);
  EXPECT_FLOAT_EQ(a->motion.at(1, 3), 46.0f);  // A2.Zrotation, degrees unchanged
  EXPECT_FLOAT_EQ(b->motion.at(0, 0), 1.0f);   // 100 cm
  EXPECT_FLOAT_EQ(b->motion.at(1, 5), 31.0f);
  EXPECT_NE(a->units.method.find("--scale"), std::string::npos);
}

TEST_F(LibraryTest, OneBadFileFailsAloneByDefault) {
  const std::string good = WriteBvh("good.bvh", test::TinyBvh(5));
  const std::string bad = WriteBvh("bad.bvh", "HIERARCHY\nROOT Hips\n{\n");
  const ImportReport report = Import({good, bad});
  EXPECT_EQ(report.imported, 1u);
  EXPECT_EQ(report.failed, 1u);
  EXPECT_EQ(report.files[1].outcome, ImportOutcome::kFailed);
  EXPECT_NE(report.files[1].message.find("bad.bvh:4:1: unexpected end of file"), std::string::npos)
      << report.files[1].message;
  EXPECT_EQ(TakeCount(), 1u);
  EXPECT_EQ(FilesInTakeStore(), 1u);
}

TEST_F(LibraryTest, AllOrNothingImportsNothingWhenOneFails) {
  const int64_t revision = *library_->CatalogRevision();
  ImportOptions options;
  options.all_or_nothing = true;
  const ImportReport report =
      Import({WriteBvh("good.bvh", test::TinyBvh(5)), WriteBvh("bad.bvh", "garbage")}, options);
  EXPECT_EQ(report.imported, 0u);
  EXPECT_EQ(report.failed, 1u);
  EXPECT_EQ(report.skipped, 1u);
  EXPECT_EQ(TakeCount(), 0u);
  EXPECT_EQ(FilesInTakeStore(), 0u);
  EXPECT_EQ(*library_->CatalogRevision(), revision);
}

TEST_F(LibraryTest, MissingInputIsReportedPerFile) {
  const ImportReport report = Import({(dir_ / "nope.bvh").string()});
  ASSERT_EQ(report.failed, 1u);
  EXPECT_NE(report.files[0].message.find("cannot open"), std::string::npos);
}

TEST_F(LibraryTest, DirectoriesAreSearchedRecursively) {
  fs::create_directories(dir_ / "session/a");
  test::WriteTextFile(dir_ / "session/a/one.BVH", test::TinyBvh(3));
  test::WriteTextFile(dir_ / "session/two.bvh", test::TinyBvh(4));
  test::WriteTextFile(dir_ / "session/notes.txt", "not motion");
  const ImportReport report = Import({(dir_ / "session").string()});
  EXPECT_EQ(report.imported, 2u);
  EXPECT_EQ(report.files.size(), 2u);
}

TEST_F(LibraryTest, CheckFindsMissingAlteredAndOrphanFiles) {
  const ImportReport report =
      Import({WriteBvh("a.bvh", test::TinyBvh(20)), WriteBvh("b.bvh", test::TinyBvh(21))});
  ASSERT_EQ(report.imported, 2u);
  auto clean = CheckLibrary(*library_, false);
  ASSERT_TRUE(clean.ok());
  EXPECT_TRUE(clean->consistent());
  EXPECT_EQ(clean->takes_checked, 2u);

  const int64_t a = report.files[0].take_ids[0], b = report.files[1].take_ids[0];
  // b's file replaced by a's: right format, wrong data.
  fs::copy_file(library_->TakeFilePath(a), library_->TakeFilePath(b),
                fs::copy_options::overwrite_existing);
  test::WriteTextFile(fs::path(library_->TakesDirectory()) / ".import-1-leftover.exr", "partial");
  test::WriteTextFile(fs::path(library_->TakesDirectory()) / "77.exr", "orphan");
  auto broken = CheckLibrary(*library_, false);
  ASSERT_TRUE(broken.ok());
  EXPECT_FALSE(broken->consistent());
  int mismatches = 0, orphans = 0;
  for (const CheckIssue& issue : broken->issues) {
    mismatches += issue.kind == CheckIssue::Kind::kMismatch;
    orphans += issue.kind == CheckIssue::Kind::kOrphanFile;
  }
  EXPECT_EQ(mismatches, 1);
  EXPECT_EQ(orphans, 2);

  fs::remove(library_->TakeFilePath(a));
  auto repaired = CheckLibrary(*library_, true);
  ASSERT_TRUE(repaired.ok());
  EXPECT_FALSE(repaired->consistent());  // a missing take file cannot be repaired
  bool missing = false;
  for (const CheckIssue& issue : repaired->issues)
    missing |= issue.kind == CheckIssue::Kind::kMissingFile;
  EXPECT_TRUE(missing);
  EXPECT_FALSE(fs::exists(fs::path(library_->TakesDirectory()) / "77.exr"));
  EXPECT_FALSE(fs::exists(fs::path(library_->TakesDirectory()) / ".import-1-leftover.exr"));
  EXPECT_EQ(TakeCount(), 2u);  // repair never touches the catalog
}

TEST(TakeRef, Parses) {
  EXPECT_EQ(ParseTakeRef("take:12"), 12);
  EXPECT_EQ(ParseTakeRef("7"), 7);
  EXPECT_FALSE(ParseTakeRef("take:"));
  EXPECT_FALSE(ParseTakeRef("take:0"));
  EXPECT_FALSE(ParseTakeRef("take:1x"));
  EXPECT_FALSE(ParseTakeRef("clip:3"));
}

}  // namespace
}  // namespace mogra
