// Library: a motion database directory.
//
//   lib.mogra/
//     catalog.sqlite      SQLite catalog (WAL, foreign keys on, schema_version + migrations)
//     takes/<id>.exr      one OpenEXR file per take; rewritten only by `mogra migrate`, which
//                         replaces it atomically with the same channels in a newer layout
//
// A Library owns one SQLite connection and is used from one thread at a time; open one per
// thread (or per process) for concurrency. Every write is a transaction.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/motion.h"
#include "core/result.h"
#include "core/skeleton.h"
#include "core/take.h"
#include "db/sqlite.h"

namespace mogra {

struct TakeRecord {
  int64_t id = 0;
  std::string name;
  std::string source_path;
  uint32_t source_root = 0;
  std::string sha256;
  int64_t source_bytes = 0;
  int64_t skeleton_id = 0;
  uint32_t joint_count = 0;
  uint32_t channel_count = 0;
  uint32_t frames = 0;
  double frame_time = 0.0;
  std::string unit;
  double unit_scale = 1.0;  // metres per file unit
  std::string unit_method;
  std::optional<std::string> performer;
  std::optional<std::string> session;
  std::optional<std::string> date;  // capture day, "YYYY-MM-DD"
  std::string data_sha256;
  int64_t exr_bytes = 0;
  std::string imported_at;
  int layout = 1;  // of the take file (db/take_store.h TakeLayout), per the catalog
  // A lossy take's FK error bound and the largest FK error measured at import (metres); 0 for a
  // bit-exact take.
  double precision_m = 0.0;
  double fk_error_m = 0.0;
  std::string format = "bvh";  // of the source file: "bvh", "gltf", "glb" or "fbx"
};

class Library {
 public:
  // Creates a new, empty database directory; fails if `path` already holds one.
  static Result<Library> Create(const std::string& path);
  // Opens an existing database, applying pending schema migrations.
  static Result<Library> Open(const std::string& path);

  const std::string& path() const { return path_; }
  std::string CatalogPath() const { return path_ + "/catalog.sqlite"; }
  std::string TakesDirectory() const { return path_ + "/takes"; }
  std::string TakeFilePath(int64_t take_id) const;
  sql::Connection& connection() { return connection_; }

  Result<std::vector<TakeRecord>> ListTakes();
  Result<TakeRecord> GetTake(int64_t take_id);
  // Parsed once per connection (skeleton rows never change); the result is the caller's copy.
  Result<Skeleton> LoadSkeleton(int64_t skeleton_id);
  // The whole take, or frames [first, end) of it (end = 0 means the last frame).
  Result<Take> LoadTake(int64_t take_id, uint32_t first = 0, uint32_t end = 0);
  // What `import --lenient` accepted in the take's source file, in file order (empty if nothing).
  Result<std::vector<std::string>> TakeWarnings(int64_t take_id);
  // Bumped by every change to takes or clips.
  Result<int64_t> CatalogRevision();

 private:
  Library(std::string path, sql::Connection connection)
      : path_(std::move(path)), connection_(std::move(connection)) {}
  std::string path_;
  sql::Connection connection_;
  // Skeleton rows are content-addressed and never change once inserted (db/import.cpp), so a
  // parsed skeleton stays right for the connection's life. Parsing its JSON was most of the cost
  // of reading a short clip (issue 17), so LoadSkeleton parses each one once. Bounded: a library
  // has a handful of skeletons; past kMaxCachedSkeletons the cache starts again.
  static constexpr size_t kMaxCachedSkeletons = 256;
  std::unordered_map<int64_t, Skeleton> skeletons_;
  // GetTake's and LoadSkeleton's queries, prepared once and reset after each use (an unreset
  // statement would hold its read snapshot). Declared after connection_, so finalized before it.
  sql::Statement take_query_;
  sql::Statement skeleton_query_;
};

// The columns of a TakeRecord in a SELECT over `takes t JOIN skeletons s ON s.id = t.skeleton_id`,
// and the record read back from a row whose first of them is column `first` (for db/'s other
// take queries: the take listing).
const char* TakeRecordColumns();
TakeRecord ReadTakeRecord(const sql::Statement& row, int first = 0);

// "take:12" or "12" → 12.
std::optional<int64_t> ParseTakeRef(const std::string& text);

}  // namespace mogra
