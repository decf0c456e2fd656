// Every input a fuzzer found a crash, hang or failed check with is kept under
// tests/fuzz/<target>/ and must now pass through its target; so must every seed file
// (fuzz/seed_sources.txt). A failure aborts the test binary (fuzz::Check) or trips ASan/UBSan in
// the sanitizer build, and names the file on stderr first.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fuzz/fuzz_targets.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;

// Files of a `dir/*.ext` or `dir/*` pattern, sorted.
std::vector<fs::path> Expand(const std::string& pattern) {
  const fs::path path = fs::path(MOGRA_SOURCE_DIR) / pattern;
  const std::string name = path.filename().string();
  std::vector<fs::path> files;
  std::error_code ec;
  if (name.find('*') == std::string::npos) {
    if (fs::is_regular_file(path, ec)) files.push_back(path);
    return files;
  }
  const std::string suffix = name.substr(name.find('*') + 1);
  for (const auto& entry : fs::directory_iterator(path.parent_path(), ec)) {
    const std::string file = entry.path().filename().string();
    if (entry.is_regular_file() && file.size() >= suffix.size() &&
        file.compare(file.size() - suffix.size(), suffix.size(), suffix) == 0 && file[0] != '.')
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// target name → its seed and regression files, from fuzz/seed_sources.txt.
std::map<std::string, std::vector<fs::path>> Inputs() {
  std::map<std::string, std::vector<fs::path>> inputs;
  std::ifstream in(fs::path(MOGRA_SOURCE_DIR) / "fuzz/seed_sources.txt");
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string target, pattern;
    words >> target;
    while (words >> pattern) {
      for (const fs::path& file : Expand(pattern)) inputs[target].push_back(file);
    }
  }
  return inputs;
}

TEST(FuzzRegression, EveryTargetHasSeeds) {
  const auto inputs = Inputs();
  for (const fuzz::Target& target : fuzz::Targets()) {
    const auto it = inputs.find(std::string(target.name));
    ASSERT_NE(it, inputs.end()) << target.name << " is missing from fuzz/seed_sources.txt";
    EXPECT_GE(it->second.size(), 3u) << target.name;
  }
}

TEST(FuzzRegression, SeedsAndFindingsPassTheirTargets) {
  const auto inputs = Inputs();
  size_t replayed = 0;
  for (const fuzz::Target& target : fuzz::Targets()) {
    for (const fs::path& file : inputs.at(std::string(target.name))) {
      const std::string bytes = test::ReadTextFile(file);
      std::fprintf(stderr, "%s: %s\n", std::string(target.name).c_str(), file.c_str());
      EXPECT_EQ(target.run(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()), 0);
      ++replayed;
    }
  }
  EXPECT_GT(replayed, 40u);
}

}  // namespace
}  // namespace mogra
