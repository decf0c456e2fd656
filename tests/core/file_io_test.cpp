// Atomic file writes and staged output directories (core/file_io.h).
#include "core/file_io.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "tests/support/test_support.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Names(const fs::path& directory) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(directory))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(StagedDirectory, AppearsOnlyWhenPublished) {
  test::TempDir dir;
  const fs::path target = dir / "out";
  auto staged = StagedDirectory::Create((target.string() + "/"));  // a trailing separator is fine
  ASSERT_TRUE(staged.ok()) << staged.error().message;
  EXPECT_EQ(staged->target(), target.string());
  ASSERT_TRUE(WriteFileAtomically(staged->path() + "/a.txt", "new a").ok());
  EXPECT_FALSE(fs::exists(target));  // nothing under the final name before Publish
  ASSERT_TRUE(staged->Publish().ok());
  EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"out"});  // no staging left behind
  EXPECT_EQ(test::ReadTextFile(target / "a.txt"), "new a");
}

TEST(StagedDirectory, ReplacesAnExistingDirectoryAsAWhole) {
  test::TempDir dir;
  const fs::path target = dir / "out";
  fs::create_directories(target);
  test::WriteTextFile(target / "a.txt", "old a");
  test::WriteTextFile(target / "b.txt", "old b");  // not written again: must disappear
  auto staged = StagedDirectory::Create(target.string());
  ASSERT_TRUE(staged.ok());
  ASSERT_TRUE(WriteFileAtomically(staged->path() + "/a.txt", "new a").ok());
  EXPECT_EQ(test::ReadTextFile(target / "a.txt"), "old a");
  ASSERT_TRUE(staged->Publish().ok());
  EXPECT_EQ(Names(target), std::vector<std::string>{"a.txt"});
  EXPECT_EQ(test::ReadTextFile(target / "a.txt"), "new a");
  EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"out"});
}

TEST(StagedDirectory, AnUnpublishedStagingDirectoryIsRemoved) {
  test::TempDir dir;
  {
    auto staged = StagedDirectory::Create((dir / "out").string());
    ASSERT_TRUE(staged.ok());
    ASSERT_TRUE(WriteFileAtomically(staged->path() + "/a.txt", "a").ok());
  }
  EXPECT_TRUE(Names(dir.path()).empty());
}

TEST(StagedDirectory, DebrisOfAProcessThatDiedIsRemovedByTheNextRun) {
  test::TempDir dir;
  // A child creates a staging directory and dies without publishing or cleaning up.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto staged = StagedDirectory::Create((dir / "out").string());
    if (staged.ok()) (void)WriteFileAtomically(staged->path() + "/a.txt", "a");
    ::_exit(staged.ok() ? 0 : 1);  // no destructors: like a kill -9
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  ASSERT_EQ(Names(dir.path()).size(), 1u);
  EXPECT_EQ(Names(dir.path())[0].rfind(".out.partial-" + std::to_string(child) + "-", 0), 0u);
  auto staged = StagedDirectory::Create((dir / "out").string());
  ASSERT_TRUE(staged.ok());
  ASSERT_TRUE(staged->Publish().ok());
  EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"out"});
}

TEST(StagedDirectory, RefusesAFileAndTheCurrentDirectory) {
  test::TempDir dir;
  test::WriteTextFile(dir / "file", "x");
  EXPECT_FALSE(StagedDirectory::Create((dir / "file").string()).ok());
  EXPECT_FALSE(StagedDirectory::Create("/").ok());
}

}  // namespace
}  // namespace mogra
