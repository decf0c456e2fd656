// Helpers shared by the test suites: the sample corpus, temporary directories, small BVH files.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace mogra::test {

// $MOGRA_SAMPLES (set by CTest), or ../shared/mocap next to the source tree.
std::filesystem::path SamplesDir();
// Every *.bvh under the sample corpus, sorted; empty when the corpus is missing.
std::vector<std::filesystem::path> SampleBvhFiles();
// The `mogra` executable: $MOGRA_BIN, else the one beside the test executable.
std::string MograBinary();

// scripts/build-library.sh (under `source_dir`) with MograBinary() over SamplesDir(): the curated
// basketball library at `db`, the script's output in `log`. False when the script fails.
bool BuildCuratedLibrary(const std::string& source_dir, const std::filesystem::path& db,
                         const std::filesystem::path& log);

// A fresh directory under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// A suite over the curated library, built once per suite (BuildCuratedLibrary) in a temp dir:
// dir() and db(). SetUp skips without the corpus and fails when the build failed; a derived
// SetUp calls it first and returns when IsSkipped() or HasFatalFailure().
class CuratedLibraryTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite();
  static void TearDownTestSuite();
  void SetUp() override;
  static const std::filesystem::path& dir() { return dir_->path(); }
  static const std::string& db() { return db_; }

 private:
  static TempDir* dir_;
  static std::string db_;
  static bool built_;
};

void WriteTextFile(const std::filesystem::path& path, const std::string& text);
std::string ReadTextFile(const std::filesystem::path& path);

// A small valid BVH in centimetres: Hips (6 channels) → Chest → Head, and two legs
// (UpLeg → Leg → Foot); 9 joints, 30 channels, 3 end sites.
std::string TinyBvh(int frames = 3);

}  // namespace mogra::test
