// `mogra migrate`: rewrites the take files of an older layout (db/take_store.h) in the current
// one, bit for bit the same channels.
//
// Per take, in take id order, crash-safe like an import (db/import.h):
//   1. read the old file through the store's one reader and check its data against the
//      catalog's data_sha256 (a file that does not match is reported and left alone);
//   2. encode it in the current layout, write takes/.import-<pid>-<random>.exr under flock,
//      fsync it, read it back and check the hash again ("written");
//   3. inside BEGIN IMMEDIATE: update the row's layout and exr_bytes, rename the temp file over
//      takes/<id>.exr ("renamed"), fsync takes/ ("before-commit"), commit ("after-commit").
// A kill at any moment leaves every take file complete and readable with the same channels:
// the rename replaces one whole file with another. What can remain: the temp file (import
// debris, which `mogra check` lists and the next import or `check --repair` removes), or a
// renamed file whose row still says the old layout. Running `mogra migrate` again resumes: the
// latter only needs its row updated (after the hash check).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/result.h"
#include "db/library.h"
#include "db/take_store.h"

namespace mogra {

struct MigrateOptions {
  int level = TakeEncoding{}.level;  // libdeflate level of the new files
  bool dry_run = false;              // count what would be rewritten, write nothing
  std::function<void(size_t done, size_t total)> progress;
  // When it becomes true (a Ctrl-C), the migration stops after the take being rewritten.
  const std::atomic<bool>* stop = nullptr;
  // Called at each step above ("written", "renamed", "before-commit", "after-commit"); the
  // crash tests kill the process there (tests/db/crash_migrate.cpp).
  std::function<void(const char* step)> on_protocol_step;
};

struct MigrateReport {
  size_t pending = 0;                 // takes whose catalog layout is older than the current one
  size_t rewritten = 0;               // files rewritten in the current layout
  size_t resumed = 0;                 // files already rewritten by a killed migration: row updated
  std::vector<std::string> failures;  // "take:N: why", left as they were
  uint64_t bytes_before = 0, bytes_after = 0;  // of the rewritten and resumed files
  bool interrupted = false;
};

// Fails as a whole only when the database cannot be used; per-take failures are in the report.
Result<MigrateReport> MigrateTakes(Library& library, const MigrateOptions& options = {});

}  // namespace mogra
