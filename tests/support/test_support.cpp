#include "tests/support/test_support.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

namespace mogra::test {

std::filesystem::path SamplesDir() {
  if (const char* env = std::getenv("MOGRA_SAMPLES"); env && *env) return env;
  return std::filesystem::path(__FILE__).parent_path() / "../../../shared/mocap";
}

std::vector<std::filesystem::path> SampleBvhFiles() {
  std::vector<std::filesystem::path> files;
  const auto root = SamplesDir();
  if (!std::filesystem::is_directory(root)) return files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.is_regular_file() && entry.path().extension() == ".bvh")
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string MograBinary() {
  if (const char* env = std::getenv("MOGRA_BIN"); env && *env) return env;
  // Every executable lands in the build's bin/ (CMAKE_RUNTIME_OUTPUT_DIRECTORY).
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("mogra") : (self.parent_path() / "mogra").string();
}

bool BuildCuratedLibrary(const std::string& source_dir, const std::filesystem::path& db,
                         const std::filesystem::path& log) {
  const std::string command =
      "MOGRA='" + MograBinary() + "' MOGRA_SAMPLES='" + SamplesDir().string() + "' bash '" +
      source_dir + "/scripts/build-library.sh' '" + db.string() + "' > '" + log.string() + "' 2>&1";
  return std::system(command.c_str()) == 0;
}

TempDir::TempDir() {
  std::random_device device;
  const auto base = std::filesystem::temp_directory_path();
  for (;;) {
    path_ = base / ("mogra-test-" + std::to_string(::getpid()) + "-" + std::to_string(device()));
    if (std::filesystem::create_directory(path_)) break;
  }
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

void WriteTextFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string ReadTextFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::string TinyBvh(int frames) {
  std::string text =
      "HIERARCHY\n"
      "ROOT Hips\n"
      "{\n"
      "\tOFFSET 0 0 0\n"
      "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "\tJOINT Chest\n"
      "\t{\n"
      "\t\tOFFSET 0 20 0\n"
      "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tJOINT Head\n"
      "\t\t{\n"
      "\t\t\tOFFSET 0 30 0\n"
      "\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\t\tEnd Site\n"
      "\t\t\t{\n"
      "\t\t\t\tOFFSET 0 15 0\n"
      "\t\t\t}\n"
      "\t\t}\n"
      "\t}\n"
      "\tJOINT LeftUpLeg\n"
      "\t{\n"
      "\t\tOFFSET 10 0 0\n"
      "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tJOINT LeftLeg\n"
      "\t\t{\n"
      "\t\t\tOFFSET 0 -45 0\n"
      "\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\t\tJOINT LeftFoot\n"
      "\t\t\t{\n"
      "\t\t\t\tOFFSET 0 -45 0\n"
      "\t\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\t\t\tEnd Site\n"
      "\t\t\t\t{\n"
      "\t\t\t\t\tOFFSET 0 -5 12\n"
      "\t\t\t\t}\n"
      "\t\t\t}\n"
      "\t\t}\n"
      "\t}\n"
      "\tJOINT RightUpLeg\n"
      "\t{\n"
      "\t\tOFFSET -10 0 0\n"
      "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tJOINT RightLeg\n"
      "\t\t{\n"
      "\t\t\tOFFSET 0 -45 0\n"
      "\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\t\tJOINT RightFoot\n"
      "\t\t\t{\n"
      "\t\t\t\tOFFSET 0 -45 0\n"
      "\t\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\t\t\tEnd Site\n"
      "\t\t\t\t{\n"
      "\t\t\t\t\tOFFSET 0 -5 12\n"
      "\t\t\t\t}\n"
      "\t\t\t}\n"
      "\t\t}\n"
      "\t}\n"
      "}\n"
      "MOTION\n";
  text += "Frames: ";
  text += std::to_string(frames);
  text += "\nFrame Time: 0.0333333\n";
  // 6 + 8 × 3 = 30 channels.
  for (int f = 0; f < frames; ++f) {
    text += std::to_string(f * 2);
    text += " 100 ";
    text += std::to_string(f * 5);
    for (int c = 3; c < 30; ++c) {
      text += ' ';
      text += std::to_string((c * 7 + f * 3) % 40 - 20);
      text += ".5";
    }
    text += '\n';
  }
  return text;
}

TempDir* CuratedLibraryTest::dir_ = nullptr;
std::string CuratedLibraryTest::db_;
bool CuratedLibraryTest::built_ = false;

void CuratedLibraryTest::SetUpTestSuite() {
  if (SampleBvhFiles().empty()) return;
  dir_ = new TempDir();
  db_ = (dir_->path() / "basketball.mogra").string();
  built_ = BuildCuratedLibrary(MOGRA_SOURCE_DIR, db_, dir_->path() / "build.log");
}

void CuratedLibraryTest::TearDownTestSuite() {
  delete dir_;
  dir_ = nullptr;
  built_ = false;
}

void CuratedLibraryTest::SetUp() {
  if (SampleBvhFiles().empty()) GTEST_SKIP() << "no sample corpus";
  ASSERT_TRUE(built_) << "scripts/build-library.sh failed; see " << (dir_->path() / "build.log");
}

}  // namespace mogra::test
