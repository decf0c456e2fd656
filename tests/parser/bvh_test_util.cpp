#include "tests/parser/bvh_test_util.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "db/import.h"
#include "db/library.h"
#include "tests/support/test_support.h"

namespace mogra::parser_test {
namespace {

const char* const kSmallLines[] = {
    "HIERARCHY",
    "ROOT Hips",
    "{",
    "\tOFFSET 0 0 0",
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation",
    "\tJOINT Chest",
    "\t{",
    "\t\tOFFSET 0 10 0",
    "\t\tCHANNELS 3 Zrotation Xrotation Yrotation",
    "\t\tEnd Site",
    "\t\t{",
    "\t\t\tOFFSET 0 5 0",
    "\t\t}",
    "\t}",
    "}",
    "MOTION",
    "Frames: 2",
    "Frame Time: 0.04",
    "1 2 3 4 5 6 7 8 9",
    "9 8 7 6 5 4 3 2 1",
};

}  // namespace

std::string SmallLines(int first, int last) {
  std::string out;
  for (int line = first; line <= last; ++line) {
    out += kSmallLines[line - 1];
    out += '\n';
  }
  return out;
}

std::string SmallBvh() {
  return SmallLines(1, 20);
}

void ExpectRejected(std::string_view text, int line, int column,
                    std::initializer_list<std::string_view> words, const char* caller_file,
                    int caller_line) {
  testing::ScopedTrace trace(caller_file, caller_line, "ExpectRejected");
  test::TempDir dir;
  const std::string path = (dir / "case.bvh").string();
  test::WriteTextFile(path, std::string(text));

  auto parsed = ParseBvh(text, path);
  ASSERT_FALSE(parsed.ok()) << "parsed without error";
  const Error& error = parsed.error();
  EXPECT_EQ(error.code, ErrorCode::kInvalidInput);
  const std::string prefix =
      path + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
  EXPECT_EQ(error.message.substr(0, prefix.size()), prefix) << error.message;
  for (std::string_view word : words) {
    EXPECT_NE(error.message.find(word), std::string::npos)
        << "'" << word << "' not in: " << error.message;
  }

  // The same file through the library import writes nothing.
  auto library = Library::Create((dir / "lib.mogra").string());
  ASSERT_TRUE(library.ok()) << library.error().message;
  auto revision_before = library->CatalogRevision();
  ASSERT_TRUE(revision_before.ok()) << revision_before.error().message;
  ImportOptions options;
  options.inputs = {path};
  options.jobs = 1;
  auto report = ImportFiles(*library, options);
  ASSERT_TRUE(report.ok()) << report.error().message;
  ASSERT_EQ(report->files.size(), 1u);
  EXPECT_EQ(report->files[0].outcome, ImportOutcome::kFailed);
  EXPECT_EQ(report->files[0].message, error.message);
  EXPECT_TRUE(report->files[0].take_ids.empty());
  EXPECT_EQ(report->failed, 1u);
  EXPECT_EQ(report->imported, 0u);
  EXPECT_EQ(report->frames, 0u);
  EXPECT_EQ(report->exr_bytes, 0u);
  auto takes = library->ListTakes();
  ASSERT_TRUE(takes.ok()) << takes.error().message;
  EXPECT_TRUE(takes->empty());
  auto revision_after = library->CatalogRevision();
  ASSERT_TRUE(revision_after.ok());
  EXPECT_EQ(*revision_after, *revision_before);
  std::vector<std::string> leftovers;
  for (const auto& entry : std::filesystem::directory_iterator(library->TakesDirectory())) {
    leftovers.push_back(entry.path().filename().string());
  }
  EXPECT_TRUE(leftovers.empty()) << "first leftover in takes/: " << leftovers.front();
}

std::string DeepChainBvh(int depth) {
  std::string text = "HIERARCHY\n";
  for (int j = 0; j < depth; ++j) {
    text += (j == 0 ? "ROOT J" : "JOINT J") + std::to_string(j) +
            "\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\n";
  }
  text += "End Site\n{\nOFFSET 0 1 0\n}\n";
  for (int j = 0; j < depth; ++j) text += "}\n";
  text += "MOTION\nFrames: 1\nFrame Time: 0.01\n";
  for (int j = 0; j < depth; ++j) text += j == 0 ? "0" : " 0";
  text += "\n";
  return text;
}

void ExpectSameBvh(const RawBvh& a, const RawBvh& b) {
  ASSERT_EQ(a.skeletons.size(), b.skeletons.size());
  for (size_t s = 0; s < a.skeletons.size(); ++s) {
    const auto& ja = a.skeletons[s].joints;
    const auto& jb = b.skeletons[s].joints;
    ASSERT_EQ(ja.size(), jb.size()) << "skeleton " << s;
    for (size_t j = 0; j < ja.size(); ++j) {
      EXPECT_EQ(ja[j].name, jb[j].name);
      EXPECT_EQ(ja[j].parent, jb[j].parent) << ja[j].name;
      EXPECT_EQ(ja[j].offset, jb[j].offset) << ja[j].name;
      EXPECT_EQ(ja[j].channels, jb[j].channels) << ja[j].name;
      EXPECT_EQ(ja[j].end_sites, jb[j].end_sites) << ja[j].name;
    }
  }
  EXPECT_EQ(a.first_column, b.first_column);
  EXPECT_EQ(a.channel_count, b.channel_count);
  EXPECT_EQ(a.frame_count, b.frame_count);
  EXPECT_EQ(a.frame_time, b.frame_time);
  EXPECT_EQ(a.values, b.values);
}

std::vector<std::string_view> SplitLines(std::string_view text) {
  std::vector<std::string_view> lines;
  size_t start = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n' || text[i] == '\r') {
      if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      lines.push_back(text.substr(start, i + 1 - start));
      start = i + 1;
    }
  }
  lines.push_back(text.substr(start));
  return lines;
}

}  // namespace mogra::parser_test
