// Import throughput per capture format (issue 20): BVH, glTF (.glb) and FBX, parsed and built
// into takes in memory (importers/capture_import.h: what an import does before storage), on the
// files that scripts/make-blender-fixtures.py makes (the blender_fixtures_make test's output)
// and on the BVH captures they were made from.
//
//   mogra_bench_formats --fixtures build/release/tests/importers/blender_fixtures [--reps 5]
//
// Figures are CPU time of this thread (CLOCK_THREAD_CPUTIME_ID), not wall time: the machine that
// measures is often loaded. MB are source bytes (10^6).
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench/bench_support.h"
#include "core/file_io.h"
#include "importers/capture_import.h"

namespace {

namespace fs = std::filesystem;

double CpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

struct Row {
  size_t files = 0;
  uint64_t bytes = 0, frames = 0;
  double seconds = 0.0;
};

int Run(int argc, char** argv) {
  CLI::App app{"mogra_bench_formats: import MB/s per capture format"};
  std::string fixtures;
  int reps = 5;
  app.add_option("--fixtures", fixtures, "Folder of Blender's .glb/.fbx files (fixtures.json)")
      ->required();
  app.add_option("--reps", reps, "Repetitions per file (the best is kept)");
  CLI11_PARSE(app, argc, argv);
  if (!fs::exists(fs::path(fixtures) / "fixtures.json")) {
    std::fprintf(stderr, "no fixtures in %s (run ctest -R blender_fixtures_make)\n",
                 fixtures.c_str());
    return mogra::bench::kExitSkip;
  }
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(fixtures)) {
    if (mogra::IsCapturePath(entry.path().string())) files.push_back(entry.path().string());
  }
  const std::string samples = mogra::bench::SampleCorpus(MOGRA_BENCH_SOURCE_DIR);
  for (const char* capture :
       {"cmu/06_03.bvh", "bandai1/dataset-1_walk_normal_001.bvh", "cmu-3dsmax/131_01.bvh"}) {
    files.push_back((fs::path(samples) / capture).string());
  }
  std::sort(files.begin(), files.end());
  std::map<std::string, Row> rows;
  for (const std::string& path : files) {
    auto bytes = mogra::ReadWholeFile(path);
    if (!bytes) {
      std::fprintf(stderr, "%s\n", bytes.error().message.c_str());
      return 1;
    }
    double best = 1e30;
    uint64_t frames = 0;
    std::string format;
    for (int r = 0; r < reps; ++r) {
      std::string copy = *bytes;
      const double start = CpuSeconds();
      auto file = mogra::ImportCapture(std::move(copy), path);
      const double seconds = CpuSeconds() - start;
      if (!file) {
        std::fprintf(stderr, "%s\n", file.error().message.c_str());
        return 1;
      }
      best = std::min(best, seconds);
      frames = 0;
      for (const mogra::Take& take : file->takes) frames += take.motion.frame_count();
      format = std::string(mogra::CaptureFormatName(file->format));
    }
    Row& row = rows[format];
    ++row.files;
    row.bytes += bytes->size();
    row.frames += frames;
    row.seconds += best;
  }
  std::printf(
      "import throughput per format (parse + build, no storage), best of %d, CPU time, "
      "load %s\n",
      reps, mogra::bench::LoadAverage().c_str());
  std::printf("%-6s %6s %10s %8s %10s %10s\n", "format", "files", "MB", "frames", "MB/s",
              "frames/s");
  for (const auto& [format, row] : rows) {
    std::printf("%-6s %6zu %10.2f %8llu %10.1f %10.0f\n", format.c_str(), row.files,
                row.bytes / 1e6, static_cast<unsigned long long>(row.frames),
                row.bytes / 1e6 / row.seconds, row.frames / row.seconds);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return mogra::bench::GuardedMain("mogra_bench_formats", argc, argv, Run);
}
