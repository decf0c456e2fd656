#include "db/check.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "db/import.h"
#include "db/log_replay.h"
#include "db/sha256.h"
#include "db/take_store.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;

void Add(CheckReport& report, CheckIssue::Kind kind, std::string subject, std::string message) {
  report.issues.push_back({kind, std::move(subject), std::move(message), false});
}

Status CheckSqlite(Library& library, CheckReport& report) {
  for (const char* pragma : {"PRAGMA integrity_check", "PRAGMA foreign_key_check"}) {
    auto query = library.connection().Prepare(pragma);
    if (!query) return query.error();
    for (;;) {
      auto row = query->Step();
      if (!row) return row.error();
      if (!*row) break;
      const std::string text = query->Text(0);
      if (text != "ok") {
        Add(report, CheckIssue::Kind::kCatalog, "catalog.sqlite",
            std::string(pragma) + ": " + text);
      }
    }
  }
  return Status::Ok();
}

void CheckTakeFile(Library& library, const TakeRecord& take, CheckReport& report) {
  const std::string subject = "take:" + std::to_string(take.id);
  const std::string path = library.TakeFilePath(take.id);
  if (!fs::exists(path)) {
    Add(report, CheckIssue::Kind::kMissingFile, subject, "missing " + path);
    return;
  }
  auto skeleton = library.LoadSkeleton(take.skeleton_id);
  if (!skeleton) {
    Add(report, CheckIssue::Kind::kCatalog, subject, skeleton.error().message);
    return;
  }
  auto info = ReadTakeExrInfo(path);
  if (!info) {
    Add(report, CheckIssue::Kind::kMismatch, subject, info.error().message);
    return;
  }
  if (info->frames != take.frames) {
    Add(report, CheckIssue::Kind::kMismatch, subject,
        path + " has " + std::to_string(info->frames) + " frames, the catalog says " +
            std::to_string(take.frames));
    return;
  }
  std::vector<std::string> expected;
  for (uint32_t c = 0; c < skeleton->channel_count(); ++c)
    expected.push_back(skeleton->ChannelName(c));
  std::sort(expected.begin(), expected.end());
  std::vector<std::string> found = info->channel_names;
  std::sort(found.begin(), found.end());
  if (expected != found) {
    Add(report, CheckIssue::Kind::kMismatch, subject,
        path + " has " + std::to_string(found.size()) +
            " channels that differ from its skeleton's " + std::to_string(expected.size()));
    return;
  }
  ++report.takes_by_layout[static_cast<int>(info->layout)];
  if (static_cast<int>(info->layout) != take.layout) {
    Add(report, CheckIssue::Kind::kMismatch, subject,
        path + " is in layout " + std::to_string(static_cast<int>(info->layout)) +
            ", the catalog says " + std::to_string(take.layout) +
            " (an interrupted 'mogra migrate': run it again to finish)");
  }
  if ((info->precision > 0.0) != (take.precision_m > 0.0)) {
    Add(report, CheckIssue::Kind::kMismatch, subject,
        path + (info->precision > 0.0 ? " is lossy but the catalog says bit-exact"
                                      : " is bit-exact but the catalog says lossy"));
  }
  if (info->header.source_sha256 != take.sha256) {
    Add(report, CheckIssue::Kind::kMismatch, subject,
        path + " was written for another source file");
  }
  std::vector<float> values;
  if (Status read = ReadTakeExrFrames(path, *skeleton, 0, take.frames, values); !read) {
    Add(report, CheckIssue::Kind::kMismatch, subject, read.error().message);
    return;
  }
  if (Sha256Hex(values) != take.data_sha256) {
    Add(report, CheckIssue::Kind::kMismatch, subject,
        path + ": channel data does not match its recorded hash");
  }
}

// A running import holds an exclusive flock on its files until its batch commits.
bool IsLockedByImport(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool locked = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  return locked;
}

// Takes the catalog's write lock for the scan, so no import can commit between listing the
// directory and reading the catalog (which would make a just-committed file look orphaned).
Status ScanOrphans(Library& library, bool repair, CheckReport& report) {
  auto transaction = sql::Transaction::Begin(library.connection());
  if (!transaction) return transaction.error();
  std::set<int64_t> ids;
  auto query = library.connection().Prepare("SELECT id FROM takes");
  if (!query) return query.error();
  for (;;) {
    auto row = query->Step();
    if (!row) return row.error();
    if (!*row) break;
    ids.insert(query->Int(0));
  }
  const std::vector<std::string> debris = FindImportDebris(library.TakesDirectory());
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(library.TakesDirectory(), ec)) {
    const std::string name = entry.path().filename().string();
    const std::string stem = entry.path().stem().string();
    const bool take_file = entry.path().extension() == ".exr" && !stem.empty() &&
                           std::all_of(stem.begin(), stem.end(), ::isdigit);
    if (take_file && ids.count(std::stoll(stem))) continue;
    const std::string path = entry.path().string();
    if (IsLockedByImport(path)) {
      Add(report, CheckIssue::Kind::kInProgress, path, "being written by a running import");
      continue;
    }
    if (std::binary_search(debris.begin(), debris.end(), path)) {
      Add(report, CheckIssue::Kind::kDebris, path,
          "temp file of an import that stopped (its process is gone); harmless: --repair or the "
          "next import "
          "removes it");
      if (repair) {
        std::error_code removed;
        report.issues.back().repaired = fs::remove(entry.path(), removed) && !removed;
      }
      continue;
    }
    Add(report, CheckIssue::Kind::kOrphanFile, path,
        take_file ? "take file with no catalog row (an import that did not commit)"
                  : "leftover file (an interrupted import)");
    if (repair) {
      std::error_code removed;
      report.issues.back().repaired = fs::remove(entry.path(), removed) && !removed;
    }
  }
  if (ec) {
    return MakeError(ErrorCode::kIo,
                     "cannot list " + library.TakesDirectory() + ": " + ec.message());
  }
  return transaction->Commit();
}

}  // namespace

bool CheckReport::consistent() const {
  return std::all_of(issues.begin(), issues.end(), [](const CheckIssue& issue) {
    return issue.kind == CheckIssue::Kind::kInProgress || issue.kind == CheckIssue::Kind::kDebris ||
           (issue.kind == CheckIssue::Kind::kOrphanFile && issue.repaired);
  });
}

Result<CheckReport> CheckLibrary(Library& library, bool repair,
                                 const std::function<void(size_t, size_t)>& progress) {
  CheckReport report;
  MOGRA_TRY(CheckSqlite(library, report));
  auto replay = ReplayAnnotationLog(library.connection());
  if (!replay) return replay.error();
  for (const std::string& mismatch : replay->listed)
    Add(report, CheckIssue::Kind::kCatalog, "annotation_log", mismatch);
  if (replay->mismatches > replay->listed.size()) {
    Add(report, CheckIssue::Kind::kCatalog, "annotation_log",
        std::to_string(replay->mismatches - replay->listed.size()) +
            " more disagreement(s) with the catalog");
  }
  auto takes = library.ListTakes();
  if (!takes) return takes.error();
  for (size_t i = 0; i < takes->size(); ++i) {
    CheckTakeFile(library, (*takes)[i], report);
    ++report.takes_checked;
    if (progress) progress(i + 1, takes->size());
  }
  MOGRA_TRY(ScanOrphans(library, repair, report));
  return report;
}

}  // namespace mogra
