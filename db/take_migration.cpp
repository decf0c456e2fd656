#include "db/take_migration.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "core/file_io.h"
#include "db/import.h"
#include "db/sha256.h"

namespace mogra {
namespace {

void Reached(const MigrateOptions& options, const char* step) {
  if (options.on_protocol_step) options.on_protocol_step(step);
}

struct PendingTake {
  int64_t id = 0;
  int64_t skeleton_id = 0;
  uint32_t frames = 0;
  std::string data_sha256;
};

Result<std::vector<PendingTake>> ListPending(Library& library) {
  auto query = library.connection().Prepare(
      "SELECT id, skeleton_id, frames, data_sha256 FROM takes WHERE layout <> ? ORDER BY id");
  if (!query) return query.error();
  query->Bind(1, static_cast<int64_t>(kCurrentTakeLayout));
  std::vector<PendingTake> pending;
  for (;;) {
    auto row = query->Step();
    if (!row) return row.error();
    if (!*row) return pending;
    pending.push_back(
        {query->Int(0), query->Int(1), static_cast<uint32_t>(query->Int(2)), query->Text(3)});
  }
}

// Reads the whole take through the store's reader and checks it against the catalog's hash.
Status ReadChecked(const std::string& path, const Skeleton& skeleton, const PendingTake& take,
                   std::vector<float>& values) {
  MOGRA_TRY(ReadTakeExrFrames(path, skeleton, 0, take.frames, values));
  if (Sha256Hex(values) != take.data_sha256) {
    return MakeError(ErrorCode::kCorrupt,
                     path + ": channel data does not match its recorded hash; left as it is");
  }
  return Status::Ok();
}

// Records the row's new layout and size; with `rename_from`, renames that temp file over the
// take file inside the same transaction (the protocol of db/take_migration.h).
Status CommitRow(Library& library, const PendingTake& take, int64_t bytes,
                 const std::string& rename_from, const MigrateOptions& options) {
  auto transaction = sql::Transaction::Begin(library.connection());
  if (!transaction) return transaction.error();
  auto update =
      library.connection().Prepare("UPDATE takes SET layout = ?, exr_bytes = ? WHERE id = ?");
  if (!update) return update.error();
  update->Bind(1, static_cast<int64_t>(kCurrentTakeLayout)).Bind(2, bytes).Bind(3, take.id);
  MOGRA_TRY(update->Run());
  if (!rename_from.empty()) {
    const std::string final_path = library.TakeFilePath(take.id);
    if (::rename(rename_from.c_str(), final_path.c_str()) != 0) {
      return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot rename to", final_path));
    }
    Reached(options, "renamed");
    MOGRA_TRY(SyncDirectory(library.TakesDirectory()));
  }
  Reached(options, "before-commit");
  MOGRA_TRY(transaction->Commit());
  Reached(options, "after-commit");
  return Status::Ok();
}

// Closes and (unless renamed) removes the temp file.
struct TempFile {
  std::string path;
  int fd = -1;
  ~TempFile() {
    if (fd >= 0) ::close(fd);
    if (!path.empty()) ::unlink(path.c_str());
  }
};

Status MigrateOne(Library& library, const PendingTake& take, const MigrateOptions& options,
                  MigrateReport& report) {
  const std::string path = library.TakeFilePath(take.id);
  auto skeleton = library.LoadSkeleton(take.skeleton_id);
  if (!skeleton) return skeleton.error();
  auto info = ReadTakeExrInfo(path);
  if (!info) return info.error();
  std::vector<float> values;
  MOGRA_TRY(ReadChecked(path, *skeleton, take, values));
  std::error_code size_error;
  const auto old_bytes = static_cast<int64_t>(std::filesystem::file_size(path, size_error));
  if (info->layout == kCurrentTakeLayout) {
    // Renamed by a migration that was killed before its commit: only the row is behind.
    if (options.dry_run) return Status::Ok();
    MOGRA_TRY(CommitRow(library, take, old_bytes, "", options));
    ++report.resumed;
    report.bytes_before += static_cast<uint64_t>(old_bytes);
    report.bytes_after += static_cast<uint64_t>(old_bytes);
    return Status::Ok();
  }
  if (options.dry_run) return Status::Ok();
  const Motion motion(take.frames, skeleton->channel_count(), info->header.frame_time,
                      std::move(values));
  TakeEncoding encoding;
  encoding.level = options.level;
  auto encoded = EncodeTakeExr(*skeleton, motion, info->header, encoding);
  if (!encoded) return encoded.error();
  TempFile temp;
  MOGRA_TRY(CreateLockedTempFile(library.TakesDirectory(), temp.path, temp.fd));
  MOGRA_TRY(ReplaceTempFileContents(temp.fd, temp.path, *encoded));
  if (::fsync(temp.fd) != 0) {
    return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot fsync", temp.path));
  }
  // The new file must give back the very channels the old one held.
  std::vector<float> back;
  MOGRA_TRY(ReadChecked(temp.path, *skeleton, take, back));
  Reached(options, "written");
  MOGRA_TRY(CommitRow(library, take, static_cast<int64_t>(encoded->size()), temp.path, options));
  temp.path.clear();  // renamed: nothing to remove
  ++report.rewritten;
  report.bytes_before += static_cast<uint64_t>(old_bytes);
  report.bytes_after += encoded->size();
  return Status::Ok();
}

}  // namespace

Result<MigrateReport> MigrateTakes(Library& library, const MigrateOptions& options) {
  MigrateReport report;
  auto pending = ListPending(library);
  if (!pending) return pending.error();
  report.pending = pending->size();
  for (size_t i = 0; i < pending->size(); ++i) {
    if (options.stop && options.stop->load()) {
      report.interrupted = true;
      break;
    }
    const PendingTake& take = (*pending)[i];
    if (Status s = MigrateOne(library, take, options, report); !s) {
      report.failures.push_back("take:" + std::to_string(take.id) + ": " + s.error().message);
    }
    if (options.progress) options.progress(i + 1, pending->size());
  }
  return report;
}

}  // namespace mogra
