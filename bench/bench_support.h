// What the benchmarks share: their main's guard, where this executable is, the load average to
// print beside every figure, the sample corpus, and the curated database the synthesis and board
// benchmarks measure on.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/guarded_main.h"

// The source tree (CMake defines it for every bench; "." when built otherwise).
#ifndef MOGRA_BENCH_SOURCE_DIR
#define MOGRA_BENCH_SOURCE_DIR "."
#endif

namespace mogra::bench {

// Exit code of a bench whose corpus is missing: CTest reports it skipped.
inline constexpr int kExitSkip = 77;

using mogra::GuardedMain;

inline std::string SelfDirectory() {
  std::error_code ec;
  return std::filesystem::read_symlink("/proc/self/exe", ec).parent_path().string();
}

inline std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

// The sample corpus: $MOGRA_SAMPLES, else ../shared/mocap beside the source tree `source`.
inline std::string SampleCorpus(const std::string& source) {
  if (const char* env = std::getenv("MOGRA_SAMPLES"); env && *env) return env;
  return (std::filesystem::path(source) / "../shared/mocap").lexically_normal().string();
}

inline std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

// `db` when given (77 when it does not exist); else the curated library built by
// scripts/build-library.sh (under `source`, with the mogra binary beside this one, over
// $MOGRA_SAMPLES) in a fresh temporary directory `temp` that the caller removes. Returns 0, or
// the exit code to stop with (1 error, 77 no corpus).
inline int CuratedDatabase(const std::string& source, const std::string& tag, std::string& db,
                           std::filesystem::path& temp) {
  namespace fs = std::filesystem;
  if (!db.empty()) {
    if (fs::exists(db)) return 0;
    std::fprintf(stderr, "bench: no database at '%s'\n", db.c_str());
    return 77;
  }
  const std::string samples = SampleCorpus(source);
  if (!fs::is_directory(samples)) {
    std::fprintf(stderr, "bench: no sample corpus at '%s'\n", samples.c_str());
    return 77;
  }
  temp = fs::temp_directory_path() / ("mogra-bench-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(temp);
  fs::create_directories(temp);
  db = (temp / "basketball.mogra").string();
  const std::string command = "MOGRA=" + Quote(SelfDirectory() + "/mogra") +
                              " MOGRA_SAMPLES=" + Quote(samples) + " bash " +
                              Quote(source + "/scripts/build-library.sh") + " " + Quote(db) +
                              " > " + Quote((temp / "build-library.log").string()) + " 2>&1";
  std::fprintf(stderr, "bench: %s\n", command.c_str());
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "bench: build-library.sh failed (log: %s)\n",
                 (temp / "build-library.log").c_str());
    return 1;
  }
  return 0;
}

}  // namespace mogra::bench
