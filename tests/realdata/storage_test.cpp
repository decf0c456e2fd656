// The take store on every shared sample take (issue 18): layout 2 is bit-exact and within the
// size thresholds of data/storage_thresholds.txt per kind of sample; the lossy mode keeps every
// take's FK error within its 0.1 mm bound, measured here again against a fresh parse of the
// source file, and within its size thresholds.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "core/file_io.h"
#include "db/import.h"
#include "db/library.h"
#include "db/take_precision.h"
#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;

struct Thresholds {
  double lossless = 0.0, lossy = 0.0;
};

std::map<std::string, Thresholds> ReadThresholds() {
  std::ifstream in(fs::path(MOGRA_SOURCE_DIR) / "tests/realdata/data/storage_thresholds.txt");
  std::map<std::string, Thresholds> thresholds;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string kind;
    Thresholds t;
    if (fields >> kind >> t.lossless >> t.lossy) thresholds[kind] = t;
  }
  return thresholds;
}

std::string KindOf(const fs::path& file) {
  return fs::relative(file, test::SamplesDir()).begin()->string();
}

struct Corpus {
  std::map<std::string, uint64_t> text_bytes;  // per kind, and "all"
  std::map<int64_t, std::string> kind_of_take;
};

// Imports every sample with `precision`; the take files' bytes per kind.
std::map<std::string, uint64_t> Import(const std::string& db, double precision, Corpus& corpus) {
  auto library = Library::Create(db);
  EXPECT_TRUE(library.ok());
  ImportOptions options;
  for (const fs::path& file : test::SampleBvhFiles()) options.inputs.push_back(file.string());
  options.precision = precision;
  options.jobs = 2;
  auto report = ImportFiles(*library, options);
  EXPECT_TRUE(report.ok());
  EXPECT_EQ(report->failed, 0u);
  std::map<std::string, uint64_t> stored;
  for (const ImportedFile& file : report->files) {
    const std::string kind = KindOf(file.path);
    corpus.text_bytes[kind] = corpus.text_bytes[kind];  // every kind gets a row
    for (int64_t id : file.take_ids) {
      const uint64_t bytes = fs::file_size(library->TakeFilePath(id));
      stored[kind] += bytes;
      stored["all"] += bytes;
      corpus.kind_of_take[id] = kind;
    }
  }
  return stored;
}

class SampleStorage : public ::testing::Test {
 protected:
  void SetUp() override {
    if (test::SampleBvhFiles().empty()) GTEST_SKIP() << "no sample corpus";
    for (const fs::path& file : test::SampleBvhFiles()) {
      corpus_.text_bytes[KindOf(file)] += fs::file_size(file);
      corpus_.text_bytes["all"] += fs::file_size(file);
    }
    thresholds_ = ReadThresholds();
    ASSERT_FALSE(thresholds_.empty());
  }
  test::TempDir dir_;
  Corpus corpus_;
  std::map<std::string, Thresholds> thresholds_;
};

std::vector<TakeRecord> AllTakes(Library& library) {
  auto takes = library.ListTakes();
  EXPECT_TRUE(takes.ok());
  return takes.ok() ? *takes : std::vector<TakeRecord>{};
}

// The takes as the importer built them, straight from the source files.
std::map<std::string, Take> ParsedTakes(Library& library) {
  std::map<std::string, Take> parsed;
  for (const TakeRecord& record : AllTakes(library)) {
    if (parsed.count(record.source_path + "#" + std::to_string(record.source_root))) continue;
    auto text = ReadWholeFile(record.source_path);
    EXPECT_TRUE(text.ok());
    auto raw = ParseBvh(*text, record.source_path);
    EXPECT_TRUE(raw.ok());
    auto takes = BuildTakes(std::move(*raw), fs::path(record.source_path).stem().string());
    EXPECT_TRUE(takes.ok());
    for (Take& take : *takes) {
      parsed[record.source_path + "#" + std::to_string(take.source_root)] = std::move(take);
    }
  }
  return parsed;
}

TEST_F(SampleStorage, LosslessIsBitExactAndSmall) {
  const std::string db = (dir_.path() / "exact.mogra").string();
  const auto stored = Import(db, 0.0, corpus_);
  auto library = Library::Open(db);
  ASSERT_TRUE(library.ok());
  const auto parsed = ParsedTakes(*library);
  for (const TakeRecord& record : AllTakes(*library)) {
    EXPECT_EQ(record.layout, 2);
    auto take = library->LoadTake(record.id);
    ASSERT_TRUE(take.ok()) << take.error().message;
    const Take& source = parsed.at(record.source_path + "#" + std::to_string(record.source_root));
    ASSERT_EQ(take->motion.values().size(), source.motion.values().size()) << record.name;
    EXPECT_EQ(std::memcmp(take->motion.values().data(), source.motion.values().data(),
                          source.motion.values().size_bytes()),
              0)
        << record.name << " is not bit-exact";
  }
  for (const auto& [kind, bytes] : stored) {
    const double ratio = static_cast<double>(bytes) / corpus_.text_bytes.at(kind);
    ASSERT_TRUE(thresholds_.count(kind)) << "no threshold for " << kind;
    EXPECT_LE(ratio, thresholds_.at(kind).lossless) << kind;
    EXPECT_LE(ratio, 0.25) << kind;  // the issue's target
    std::printf("lossless %-11s %.3fx the BVH text\n", kind.c_str(), ratio);
  }
}

TEST_F(SampleStorage, LossyKeepsEveryTakeWithinItsBound) {
  const std::string db = (dir_.path() / "lossy.mogra").string();
  const auto stored = Import(db, kDefaultPrecisionMetres, corpus_);
  auto library = Library::Open(db);
  ASSERT_TRUE(library.ok());
  const auto parsed = ParsedTakes(*library);
  double worst = 0.0;
  size_t lossy = 0;
  for (const TakeRecord& record : AllTakes(*library)) {
    auto take = library->LoadTake(record.id);
    ASSERT_TRUE(take.ok()) << take.error().message;
    const Take& source = parsed.at(record.source_path + "#" + std::to_string(record.source_root));
    const double error = MaxFkError(source.skeleton, source.motion, take->motion);
    EXPECT_LE(error, kDefaultPrecisionMetres) << record.name;
    if (record.precision_m > 0.0) {
      ++lossy;
      EXPECT_DOUBLE_EQ(record.precision_m, kDefaultPrecisionMetres);
      EXPECT_NEAR(record.fk_error_m, error, 1e-9) << record.name;  // what the import measured
    } else {
      EXPECT_EQ(error, 0.0) << record.name << " is recorded exact";
    }
    worst = std::max(worst, error);
  }
  EXPECT_GT(lossy, AllTakes(*library).size() / 2);
  for (const auto& [kind, bytes] : stored) {
    const double ratio = static_cast<double>(bytes) / corpus_.text_bytes.at(kind);
    EXPECT_LE(ratio, thresholds_.at(kind).lossy) << kind;
    std::printf("lossy    %-11s %.3fx the BVH text\n", kind.c_str(), ratio);
  }
  EXPECT_LE(static_cast<double>(stored.at("all")) / corpus_.text_bytes.at("all"), 0.10);
  std::printf("lossy: %zu takes lossy, largest FK error %.4f mm\n", lossy, worst * 1e3);
}

}  // namespace
}  // namespace mogra
