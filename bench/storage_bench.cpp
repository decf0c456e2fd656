// mogra_bench_storage: the take store's layouts on the real sample corpus (issue 18).
//
// For each kind of sample (the corpus' top folders: cmu, cmu-3dsmax, bandai1, misc) and for all
// of it, and for each way of storing takes (layout 1, one scanline per frame, what databases
// before layout 2 hold; layout 2, channel chunks, the default; layout 2 lossy under the default
// 0.1 mm FK bound), it imports the files with ImportFiles (jobs = 1) into a fresh database and
// reports:
//   * the take files' size (takes/) against the BVH text, and the whole database's (with the
//     catalog, whose empty schema alone is about 0.25 MB: it dominates a one-file corpus);
//   * the import rate (MB of BVH per second of process CPU time, one worker);
//   * for the lossy mode, how many takes were stored lossily and the largest FK error measured;
// then, on the whole-corpus databases, reads through Library::LoadTake (the one reader):
//   * every take whole: decode MB/s (of float channels) and the median per take;
//   * 1,000-frame ranges at fixed-seed random starts in every take of at least 1,000 frames:
//     median and 95th percentile latency (file open + header + the chunks covering the range).
// The page cache is warm (each read runs once untimed first): these are CPU costs, not the disk.
// The decoded-chunk cache (db/take_store.h) is emptied before every timed read.
// No timing is asserted. Exit codes: 0 measured, 1 error, 2 usage, 77 corpus missing.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/bench_support.h"
#include "db/import.h"
#include "db/library.h"
#include "db/take_precision.h"
#include "db/take_store.h"

namespace mogra::bench {
namespace {

namespace fs = std::filesystem;

struct Mode {
  std::string name;
  TakeLayout layout;
  int level;
  double precision;
};

const Mode kModes[] = {
    {"layout 1 (frame scanlines, zip 1)", TakeLayout::kFrameScanlines, 1, 0.0},
    {"layout 2 (channel chunks)", TakeLayout::kChannelChunks, TakeEncoding{}.level, 0.0},
    {"layout 2 lossy 0.1 mm", TakeLayout::kChannelChunks, TakeEncoding{}.level,
     kDefaultPrecisionMetres},
};

double CpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

uint64_t DirectoryBytes(const fs::path& dir) {
  uint64_t bytes = 0;
  std::error_code ec;
  for (const auto& entry : fs::recursive_directory_iterator(dir, ec)) {
    if (entry.is_regular_file(ec)) bytes += entry.file_size(ec);
  }
  return bytes;
}

struct ImportRow {
  std::string corpus, mode;
  uint64_t bvh_bytes = 0, database_bytes = 0, takes_bytes = 0;
  size_t takes = 0, lossy_takes = 0;
  double cpu_seconds = 0.0, max_fk_error = 0.0;
};

Result<ImportRow> ImportCorpus(const std::vector<std::string>& files, const std::string& corpus,
                               const Mode& mode, const fs::path& db) {
  fs::remove_all(db);
  ImportRow row{corpus, mode.name};
  {
    auto library = Library::Create(db.string());
    if (!library) return library.error();
    ImportOptions options;
    options.inputs = files;
    options.jobs = 1;
    options.layout = mode.layout;
    options.zip_level = mode.level;
    options.precision = mode.precision;
    const double start = CpuSeconds();
    auto report = ImportFiles(*library, options);
    const double cpu = CpuSeconds() - start;
    if (!report) return report.error();
    if (report->failed) return MakeError(ErrorCode::kInternal, "an import failed");
    row.bvh_bytes = report->bytes;
    row.takes = report->imported;
    row.lossy_takes = report->lossy_takes;
    row.max_fk_error = report->max_fk_error;
    row.cpu_seconds = cpu;
  }
  // Measured with the database closed: SQLite has checkpointed its WAL into catalog.sqlite.
  row.takes_bytes = DirectoryBytes(db / "takes");
  row.database_bytes = DirectoryBytes(db);
  return row;
}

struct ReadRow {
  std::string mode;
  uint64_t float_bytes = 0;
  double whole_seconds = 0.0;  // every take read whole, once
  double whole_median_ms = 0.0;
  double range_median_ms = 0.0, range_p95_ms = 0.0;
  size_t ranges = 0;
};

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[static_cast<size_t>(std::lround(p * static_cast<double>(values.size() - 1)))];
}

Result<ReadRow> MeasureReads(const fs::path& db, const std::string& mode, int reps) {
  auto library = Library::Open(db.string());
  if (!library) return library.error();
  auto takes = library->ListTakes();
  if (!takes) return takes.error();
  ReadRow row{mode};
  std::vector<double> per_take;
  for (const TakeRecord& take : *takes) {
    MOGRA_TRY(library->LoadTake(take.id));  // warm the page cache and the catalog
    std::vector<double> times;
    for (int r = 0; r < reps; ++r) {
      ForgetDecodedChunks();  // each read decodes its chunks from the file
      const double start = WallSeconds();
      auto loaded = library->LoadTake(take.id);
      times.push_back(WallSeconds() - start);
      if (!loaded) return loaded.error();
    }
    const double median = Percentile(times, 0.5);
    per_take.push_back(median * 1e3);
    row.whole_seconds += median;
    row.float_bytes += uint64_t{take.frames} * take.channel_count * sizeof(float);
  }
  row.whole_median_ms = Percentile(per_take, 0.5);
  std::mt19937 random(18);
  std::vector<double> ranges;
  for (const TakeRecord& take : *takes) {
    if (take.frames < 1000) continue;
    for (int i = 0; i < 20 * reps; ++i) {
      const uint32_t first = std::uniform_int_distribution<uint32_t>(0, take.frames - 1000)(random);
      ForgetDecodedChunks();
      const double start = WallSeconds();
      auto loaded = library->LoadTake(take.id, first, first + 1000);
      ranges.push_back((WallSeconds() - start) * 1e3);
      if (!loaded) return loaded.error();
    }
  }
  row.ranges = ranges.size();
  row.range_median_ms = Percentile(ranges, 0.5);
  row.range_p95_ms = Percentile(ranges, 0.95);
  return row;
}

int Run(int argc, char** argv) {
  CLI::App app{"mogra take store benchmark: size, import rate and read latency per layout"};
  std::string samples = SampleCorpus(MOGRA_BENCH_SOURCE_DIR);
  std::string temp = fs::temp_directory_path().string();
  int reps = 5;
  bool json = false;
  app.add_option("--samples", samples, "BVH corpus directory ($MOGRA_SAMPLES)");
  app.add_option("--tmp", temp, "directory for the temporary databases");
  app.add_option("--reps", reps, "repetitions of each read")->check(CLI::Range(1, 100));
  app.add_flag("--json", json, "print JSON instead of the tables");
  CLI11_PARSE(app, argc, argv);
  if (!fs::is_directory(samples)) {
    std::fprintf(stderr, "bench: no sample corpus at '%s'\n", samples.c_str());
    return kExitSkip;
  }
  std::map<std::string, std::vector<std::string>> corpora;
  for (const auto& entry : fs::recursive_directory_iterator(samples)) {
    std::string extension = entry.path().extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
    if (!entry.is_regular_file() || extension != ".bvh") continue;
    const std::string kind = fs::relative(entry.path(), samples).begin()->string();
    corpora[kind].push_back(entry.path().string());
    corpora["all"].push_back(entry.path().string());
  }
  for (auto& [kind, files] : corpora) std::sort(files.begin(), files.end());
  const std::string load_before = LoadAverage();
  const fs::path work = fs::path(temp) / ("mogra-bench-storage-" + std::to_string(::getpid()));
  std::vector<ImportRow> imports;
  std::vector<ReadRow> reads;
  for (const auto& [kind, files] : corpora) {
    for (size_t m = 0; m < std::size(kModes); ++m) {
      const fs::path db = work / (kind + "-" + std::to_string(m) + ".mogra");
      auto row = ImportCorpus(files, kind, kModes[m], db);
      if (!row) {
        std::fprintf(stderr, "bench: %s: %s\n", kind.c_str(), row.error().message.c_str());
        fs::remove_all(work);
        return 1;
      }
      imports.push_back(*row);
      if (kind == "all") {
        auto read = MeasureReads(db, kModes[m].name, reps);
        if (!read) {
          std::fprintf(stderr, "bench: reads: %s\n", read.error().message.c_str());
          fs::remove_all(work);
          return 1;
        }
        reads.push_back(*read);
      }
      fs::remove_all(db);
    }
  }
  fs::remove_all(work);
  const std::string load_after = LoadAverage();
  if (json) {
    nlohmann::json out = {{"loadavg_before", load_before}, {"loadavg_after", load_after}};
    for (const ImportRow& r : imports) {
      out["imports"].push_back({{"corpus", r.corpus},
                                {"mode", r.mode},
                                {"bvh_bytes", r.bvh_bytes},
                                {"database_bytes", r.database_bytes},
                                {"takes_bytes", r.takes_bytes},
                                {"ratio", static_cast<double>(r.database_bytes) / r.bvh_bytes},
                                {"takes_ratio", static_cast<double>(r.takes_bytes) / r.bvh_bytes},
                                {"takes", r.takes},
                                {"lossy_takes", r.lossy_takes},
                                {"max_fk_error_m", r.max_fk_error},
                                {"import_mb_per_cpu_s", r.bvh_bytes / 1e6 / r.cpu_seconds}});
    }
    for (const ReadRow& r : reads) {
      out["reads"].push_back({{"mode", r.mode},
                              {"decode_mb_per_s", r.float_bytes / 1e6 / r.whole_seconds},
                              {"whole_take_median_ms", r.whole_median_ms},
                              {"range_1000_median_ms", r.range_median_ms},
                              {"range_1000_p95_ms", r.range_p95_ms},
                              {"ranges", r.ranges}});
    }
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::printf("mogra storage benchmark   load before %s, after %s\n\n", load_before.c_str(),
              load_after.c_str());
  std::printf("%-11s %-34s %5s %7s %8s %7s %7s %7s %8s %16s\n", "corpus", "mode", "takes", "BVH MB",
              "takes/ MB", "vs BVH", "db MB", "vs BVH", "MB/cpu-s", "lossy, max err");
  for (const ImportRow& r : imports) {
    char lossy[48] = "";
    if (r.mode.find("lossy") != std::string::npos) {
      std::snprintf(lossy, sizeof lossy, "%zu, %.4f mm", r.lossy_takes, r.max_fk_error * 1e3);
    }
    std::printf("%-11s %-34s %5zu %7.2f %8.2f %6.3fx %7.2f %6.3fx %8.1f %16s\n", r.corpus.c_str(),
                r.mode.c_str(), r.takes, r.bvh_bytes / 1e6, r.takes_bytes / 1e6,
                static_cast<double>(r.takes_bytes) / r.bvh_bytes, r.database_bytes / 1e6,
                static_cast<double>(r.database_bytes) / r.bvh_bytes,
                r.bvh_bytes / 1e6 / r.cpu_seconds, lossy);
  }
  std::printf("\n%-35s %12s %14s %16s %14s\n", "reads (whole corpus, warm cache)", "decode MB/s",
              "whole take ms", "1000 frames ms", "p95 ms");
  for (const ReadRow& r : reads) {
    std::printf("%-35s %12.1f %14.3f %16.3f %14.3f\n", r.mode.c_str(),
                r.float_bytes / 1e6 / r.whole_seconds, r.whole_median_ms, r.range_median_ms,
                r.range_p95_ms);
  }
  std::printf("(%zu 1000-frame reads per mode; MB/s of float channels; MB = 10^6 bytes)\n",
              reads.empty() ? size_t{0} : reads.front().ranges);
  return 0;
}

}  // namespace
}  // namespace mogra::bench

int main(int argc, char** argv) {
  return mogra::bench::GuardedMain("mogra_bench_storage", argc, argv, mogra::bench::Run);
}
