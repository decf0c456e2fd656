// Importing capture files (BVH, glTF, FBX: importers/capture_import.h) into a Library.
//
// Files are read, hashed, parsed and encoded to EXR by a pool of worker threads; the calling
// thread commits them to the catalog in input order (so take ids do not depend on thread
// timing), in batches that share one fsync of the takes directory and one transaction.
//
// Crash safety, in order, for every take:
//   1. the EXR is written to takes/.import-*.exr and held under flock;
//   2. once per batch, syncfs makes every temp file of the batch durable;
//   3. inside BEGIN IMMEDIATE, the rows are inserted and the file renamed to takes/<id>.exr;
//   4. the directory is fsynced, then the transaction commits; then the lock is released.
// A crash at any point leaves at most an orphan file (a temp file, or a renamed file whose row
// never committed), which `mogra check` reports and `check --repair` removes; never a row
// without its file. A locked file belongs to a running import and is left alone.
//
// Re-importing a file whose SHA-256 is already in the catalog does nothing and says so. An
// import first removes the debris of earlier imports that died (FindImportDebris).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/result.h"
#include "db/library.h"
#include "db/take_store.h"

namespace mogra {

struct ImportProgress {
  size_t files_done = 0;
  size_t files_total = 0;
  uint64_t bytes_done = 0;
  uint64_t bytes_total = 0;
};

struct ImportOptions {
  std::vector<std::string>
      inputs;  // files, or directories searched for *.bvh, *.gltf, *.glb, *.fbx
  std::optional<double> metres_per_unit;  // --scale; detected per take otherwise
  std::optional<double> fps;  // --fps: the frame rate glTF and FBX animations are sampled at
  std::optional<std::string> performer;
  std::optional<std::string> session;
  unsigned jobs = 0;            // worker threads; 0 = all cores
  bool all_or_nothing = false;  // any failure → nothing is committed
  // Accept near-miss BVH files (importers/bvh_reader.h): each acceptance is a warning, in the
  // report and in the catalog's take_warnings.
  bool lenient = false;
  // libdeflate level of the take files' chunks (0-12; db/take_store.h TakeEncoding::level).
  int zip_level = TakeEncoding{}.level;
  // The take files' layout. Imports write the current one; layout 1 is for the tests and benches
  // that need a database as older mogras wrote it (the migration tests, the before/after bench).
  TakeLayout layout = kCurrentTakeLayout;
  // `--precision`: 0 stores every take bit-exactly; > 0 is an FK error bound in metres under
  // which takes are stored lossily (db/take_precision.h), each checked on its stored file; a take
  // that cannot meet it, or would not get smaller, is stored bit-exactly. Takes already in the
  // catalog are never touched.
  double precision = 0.0;
  std::function<void(const ImportProgress&)> progress;  // called on the calling thread
  // When it becomes true (a Ctrl-C), the import stops at the next batch boundary: the batch
  // already prepared is committed, nothing after it is, the workers' temp files are removed, and
  // the files not reached are kSkipped ("not imported: interrupted").
  const std::atomic<bool>* stop = nullptr;
  // Called at each step of the crash-safety protocol above: "exr-written" (step 1, on a worker
  // thread), "renamed" (3, once per take), "before-commit" (4, after the directory fsync) and
  // "after-commit". The crash tests kill the process there (tests/db/crash_import.cpp); null
  // otherwise.
  std::function<void(const char* step)> on_protocol_step;
};

enum class ImportOutcome { kImported, kUnchanged, kFailed, kSkipped };

struct ImportedFile {
  std::string path;
  ImportOutcome outcome = ImportOutcome::kFailed;
  std::vector<int64_t> take_ids;  // new takes, or the existing ones for kUnchanged
  std::string message;            // the error for kFailed
  // What --lenient accepted ("file:line:column: …"), what a glTF or FBX import approximated.
  std::vector<std::string> warnings;
  uint64_t bytes = 0;
  uint64_t frames = 0;
  size_t lossy_takes = 0;     // with --precision: takes stored lossily (the others are exact)
  double max_fk_error = 0.0;  // the largest FK error of those (metres)
};

struct ImportReport {
  std::vector<ImportedFile> files;
  size_t imported = 0, unchanged = 0, failed = 0, skipped = 0;
  uint64_t bytes = 0;      // source file bytes read
  uint64_t frames = 0;     // frames imported
  uint64_t exr_bytes = 0;  // bytes written to the take store
  size_t lossy_takes = 0;  // with --precision, over all files
  double max_fk_error = 0.0;
  double seconds = 0.0;
  bool interrupted = false;   // options.stop was set before the last file
  size_t debris_removed = 0;  // temp files of earlier imports that died, removed first
};

// Temp files (takes/.import-<pid>-*.exr) that an import which is no longer running left behind
// (killed, crashed, power cut): their process is gone and nobody holds their lock. They never got
// a catalog row; deleting them loses nothing. Files of a running import (locked, or whose process
// is alive) are not listed.
std::vector<std::string> FindImportDebris(const std::string& takes_directory);

// A temp file of the take store, takes/.import-<pid>-<random>.exr, created (O_EXCL) and held
// under an exclusive flock until `fd` is closed: what imports and migrations write before the
// rename, and what FindImportDebris and `mogra check` recognise. On error `fd` may be open
// (the caller closes it and unlinks `path`).
Status CreateLockedTempFile(const std::string& takes_directory, std::string& path, int& fd);
// Truncates the file and writes `bytes` (durability is the caller's: syncfs or fsync).
Status ReplaceTempFileContents(int fd, const std::string& path, const std::string& bytes);

// Expands directories (recursively, *.bvh, *.gltf, *.glb and *.fbx in any case, sorted) and
// keeps files as given.
Result<std::vector<std::string>> ExpandImportInputs(const std::vector<std::string>& inputs);

// Fails as a whole only when the database cannot be used; per-file failures are in the report.
Result<ImportReport> ImportFiles(Library& library, const ImportOptions& options);

}  // namespace mogra
