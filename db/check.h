// Verifying a Library: every take file against its catalog row, and nothing left over.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/result.h"
#include "db/library.h"

namespace mogra {

struct CheckIssue {
  // kDebris: a temp file of an import whose process is gone (FindImportDebris): harmless, not
  // counted against consistency; --repair or the next import removes it.
  enum class Kind { kCatalog, kMissingFile, kMismatch, kOrphanFile, kInProgress, kDebris } kind;
  std::string subject;  // "take:3", a file path, …
  std::string message;
  bool repaired = false;
};

struct CheckReport {
  size_t takes_checked = 0;
  // Take files by the layout their header declares (db/take_store.h); layout 1 files are
  // consistent, `mogra migrate` rewrites them.
  std::map<int, size_t> takes_by_layout;
  std::vector<CheckIssue> issues;
  // Consistent: no issue other than in-progress files, import debris, and repaired orphans.
  bool consistent() const;
};

// Checks SQLite integrity and foreign keys, replays the annotation log against the clips, events
// and relations (db/log_replay.h), then reads every take file in full and compares its
// layout, channels, frame count and data hash with the catalog, then looks for orphan files. With
// `repair`, orphan files are deleted (nothing else is ever changed).
Result<CheckReport> CheckLibrary(Library& library, bool repair,
                                 const std::function<void(size_t, size_t)>& progress = {});

}  // namespace mogra
