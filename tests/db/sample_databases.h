// Databases built once per test process from the sample corpus, for the tests that kill, starve
// or freeze commands (operations_crash_test, storage_failure_test):
//   small    16 takes of the corpus, segmented by speed, every third clip confirmed;
//   library  the curated basketball library (scripts/build-library.sh), for synth.
// Both are null when the corpus is missing. Tests copy them (CopyDatabase) before writing.
#pragma once

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tests/support/process.h"

namespace mogra::test {

struct SampleDatabases {
  std::filesystem::path dir;
  std::string small, library;  // empty when they could not be built
  std::string error;           // why, when they could not
};

// Built on first use; nullptr without the sample corpus.
const SampleDatabases* GetSampleDatabases();

// A copy: the catalog copied, the take files hard-linked when `link` (they are never modified;
// copied when the copy goes to another file system).
void CopyDatabase(const std::filesystem::path& from, const std::filesystem::path& to,
                  bool link = true);

// mogra --db DB ARGS… with MOGRA_USER set; optionally killed after a delay.
Outcome Mogra(const std::string& db, std::vector<std::string> args,
              std::optional<std::chrono::microseconds> kill_after = std::nullopt);

}  // namespace mogra::test
