#include "db/import.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <random>
#include <thread>
#include <unordered_map>

#include "core/file_io.h"
#include "core/text.h"
#include "db/sha256.h"
#include "db/skeleton_json.h"
#include "db/take_precision.h"
#include "db/take_store.h"
#include "importers/capture_import.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;

// A commit batch closes at this many files or after this long, whichever comes first: one
// directory fsync and one catalog commit per batch instead of per file, while bounding what a
// crash can lose and how long another process waits for the write lock.
constexpr size_t kMaxBatchFiles = 64;
constexpr auto kMaxBatchTime = std::chrono::milliseconds(250);

// A take encoded and written to a locked temp file, waiting for its catalog rows.
struct PreparedTake {
  std::string name;
  std::string root_name;
  uint32_t source_root = 0;
  uint32_t joints = 0, channels = 0, frames = 0;
  double frame_time = 0.0;
  UnitDetection units;
  std::vector<BvhWarning> warnings;  // lenient reading, approximations; recorded with the take
  std::string skeleton_json, skeleton_hash, data_sha256;
  std::string temp_path;
  int fd = -1;  // open and flock'ed until the batch is committed or abandoned
  int64_t exr_bytes = 0;
  TakeLayout layout = kCurrentTakeLayout;
  double precision = 0.0;  // lossy: the FK bound (m) it was stored under; 0 = bit-exact
  double fk_error = 0.0;   // lossy: the largest FK error measured on the stored file (m)
};

struct PreparedFile {
  std::string path;
  std::string sha256;
  std::string format;  // "bvh", "gltf", "glb", "fbx" (takes.format)
  uint64_t bytes = 0;
  bool known = false;  // SHA-256 already in the catalog when the worker looked
  std::string error;   // non-empty: the file failed
  std::vector<PreparedTake> takes;
};

void Release(PreparedTake& take, bool remove_file) {
  if (remove_file && !take.temp_path.empty()) ::unlink(take.temp_path.c_str());
  if (take.fd >= 0) ::close(take.fd);
  take.fd = -1;
}

void ReleaseAll(PreparedFile& file, bool remove_files) {
  for (PreparedTake& take : file.takes) Release(take, remove_files);
}

std::string RandomName() {
  thread_local std::mt19937_64 generator{std::random_device{}()};
  static const char kDigits[] = "0123456789abcdefghijklmnopqrstuvwxyz";
  std::string name(12, '0');
  for (char& c : name) c = kDigits[generator() % 36];
  return name;
}

// Replaces the temp file's contents with `bytes` (the lossy mode may write it more than once).
Status WriteTempContents(const std::string& bytes, PreparedTake& take) {
  MOGRA_TRY(ReplaceTempFileContents(take.fd, take.temp_path, bytes));
  // Made durable by the batch's syncfs, before any rename (see CommitBatch).
  take.exr_bytes = static_cast<int64_t>(bytes.size());
  return Status::Ok();
}

Status WriteLockedTemp(const std::string& directory, const std::string& bytes, PreparedTake& take) {
  MOGRA_TRY(CreateLockedTempFile(directory, take.temp_path, take.fd));
  return WriteTempContents(bytes, take);
}

// The lossy mode: the coarsest quantization (kPrecisionStepFactors) whose FK error, measured on
// the temp file read back through the store's one reader, is within the bound and whose file is
// smaller than the lossless one already in the temp file. Otherwise the lossless file stays.
Status TryLossy(const Take& take, const TakeFileHeader& header, const ImportOptions& options,
                size_t lossless_bytes, PreparedTake& out) {
  TakeEncoding encoding;
  encoding.layout = TakeLayout::kChannelChunks;
  encoding.level = options.zip_level;
  encoding.precision = options.precision;
  std::vector<float> stored;
  for (double factor : kPrecisionStepFactors) {
    encoding.steps = PrecisionSteps(take.skeleton, options.precision, factor);
    auto encoded = EncodeTakeExr(take.skeleton, take.motion, header, encoding);
    if (!encoded) return encoded.error();
    if (encoded->size() >= lossless_bytes) return Status::Ok();  // finer steps only grow
    MOGRA_TRY(WriteTempContents(*encoded, out));
    MOGRA_TRY(
        ReadTakeExrFrames(out.temp_path, take.skeleton, 0, take.motion.frame_count(), stored));
    const Motion back(take.motion.frame_count(), take.motion.channel_count(),
                      take.motion.frame_time(), stored);
    const double error = MaxFkError(take.skeleton, take.motion, back);
    if (error <= options.precision) {
      out.precision = options.precision;
      out.fk_error = error;
      out.data_sha256 = Sha256Hex(stored);
      return Status::Ok();
    }
  }
  return Status::Ok();
}

// The protocol step hook of ImportOptions, when one is set (the crash tests').
void ReachedStep(const ImportOptions& options, const char* step) {
  if (options.on_protocol_step) options.on_protocol_step(step);
}

Status PrepareTake(const Take& take, const std::string& source_sha, const std::string& directory,
                   const ImportOptions& options, PreparedTake& out) {
  out.name = take.name;
  out.root_name = take.root_name;
  out.source_root = take.source_root;
  out.joints = take.skeleton.joint_count();
  out.channels = take.skeleton.channel_count();
  out.frames = take.motion.frame_count();
  out.frame_time = take.motion.frame_time();
  out.units = take.units;
  out.skeleton_json = SkeletonToJson(take.skeleton);
  out.skeleton_hash = Sha256Hex(out.skeleton_json);
  out.data_sha256 = Sha256Hex(take.motion.values());
  const TakeFileHeader header{take.motion.frame_time(), take.units.metres_per_unit, source_sha,
                              out.skeleton_json};
  TakeEncoding encoding;
  encoding.layout = options.layout;
  encoding.level = options.zip_level;
  out.layout = options.layout;
  auto encoded = EncodeTakeExr(take.skeleton, take.motion, header, encoding);
  if (!encoded) return encoded.error();
  MOGRA_TRY(WriteLockedTemp(directory, *encoded, out));
  if (options.precision > 0.0 && options.layout == TakeLayout::kChannelChunks) {
    MOGRA_TRY(TryLossy(take, header, options, encoded->size(), out));
    // Not lossy after all (bound not met, or no smaller): the lossless file goes back.
    if (out.precision == 0.0 && static_cast<size_t>(out.exr_bytes) != encoded->size()) {
      MOGRA_TRY(WriteTempContents(*encoded, out));
    }
  }
  ReachedStep(options, "exr-written");
  return Status::Ok();
}

// Everything a worker does for one input file; never touches the catalog.
void PrepareFile(const std::string& path, const ImportOptions& options,
                 const std::string& directory, const std::unordered_map<std::string, bool>& known,
                 PreparedFile& out) {
  out.path = path;
  auto text = ReadWholeFile(path);
  if (!text) {
    out.error = text.error().message;
    return;
  }
  out.bytes = text->size();
  out.sha256 = Sha256Hex(*text);
  if (known.count(out.sha256)) {
    out.known = true;
    return;
  }
  CaptureImportOptions capture;
  capture.bvh.lenient = options.lenient;
  capture.metres_per_unit = options.metres_per_unit;
  capture.fps = options.fps;
  auto file = ImportCapture(std::move(*text), path, capture);
  if (!file) {
    out.error = file.error().message;
    return;
  }
  out.format = std::string(CaptureFormatName(file->format));
  const std::vector<Take>* takes = &file->takes;
  out.takes.resize(takes->size());
  for (size_t i = 0; i < takes->size(); ++i) {
    out.takes[i].warnings = file->warnings;
    if (Status status = PrepareTake((*takes)[i], out.sha256, directory, options, out.takes[i]);
        !status) {
      out.error = path + ": not imported: " + status.error().message;
      ReleaseAll(out, true);
      out.takes.clear();
      return;
    }
  }
}

// Runs PrepareFile over all inputs on `jobs` threads; results are consumed in input order.
class PreparePool {
 public:
  PreparePool(const std::vector<std::string>& paths, const ImportOptions& options,
              std::string directory, std::unordered_map<std::string, bool> known, unsigned jobs)
      : paths_(paths),
        options_(options),
        directory_(std::move(directory)),
        known_(std::move(known)),
        results_(paths.size()),
        ready_(paths.size(), 0) {
    for (unsigned t = 0; t < jobs; ++t) threads_.emplace_back([this] { Work(); });
  }
  ~PreparePool() {
    stop_ = true;
    for (std::thread& thread : threads_) thread.join();
    // Whatever was prepared but never taken is abandoned.
    for (size_t i = 0; i < results_.size(); ++i) {
      if (ready_[i] && !taken_[i]) ReleaseAll(results_[i], true);
    }
  }
  // Blocks until file i is prepared, or `stop` is set (then nullptr).
  PreparedFile* Wait(size_t i, const std::atomic<bool>* stop) {
    std::unique_lock lock(mutex_);
    while (!ready_[i]) {
      if (stop && stop->load()) return nullptr;
      cv_.wait_for(lock, std::chrono::milliseconds(50));
    }
    taken_[i] = true;
    return &results_[i];
  }
  // A file taken but not committed: its temp files go.
  void Abandon(size_t i) { ReleaseAll(results_[i], true); }

 private:
  void Work() {
    for (;;) {
      const size_t i = next_.fetch_add(1);
      if (i >= paths_.size() || stop_ || (options_.stop && options_.stop->load())) return;
      PrepareFile(paths_[i], options_, directory_, known_, results_[i]);
      {
        std::lock_guard lock(mutex_);
        ready_[i] = 1;
      }
      cv_.notify_all();
    }
  }

  const std::vector<std::string>& paths_;
  const ImportOptions& options_;
  std::string directory_;
  std::unordered_map<std::string, bool> known_;
  std::vector<PreparedFile> results_;
  std::vector<char> ready_;
  std::vector<bool> taken_ = std::vector<bool>(results_.size(), false);
  std::atomic<size_t> next_{0};
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::thread> threads_;
};

Result<std::unordered_map<std::string, bool>> KnownHashes(Library& library) {
  auto query = library.connection().Prepare("SELECT DISTINCT sha256 FROM takes");
  if (!query) return query.error();
  std::unordered_map<std::string, bool> known;
  for (;;) {
    auto row = query->Step();
    if (!row) return row.error();
    if (!*row) return known;
    known.emplace(query->Text(0), true);
  }
}

Result<std::vector<int64_t>> TakesWithHash(Library& library, const std::string& sha256) {
  auto query = library.connection().Prepare("SELECT id FROM takes WHERE sha256 = ? ORDER BY id");
  if (!query) return query.error();
  return query->Bind(1, sha256).IntColumn();
}

Result<int64_t> UpsertSkeleton(sql::Connection& db, const PreparedTake& take) {
  auto insert = db.Prepare(
      "INSERT INTO skeletons (hash, root_name, joint_count, channel_count, definition) VALUES (?, "
      "?, ?, ?, ?) "
      "ON CONFLICT(hash) DO NOTHING");
  if (!insert) return insert.error();
  insert->Bind(1, take.skeleton_hash)
      .Bind(2, take.root_name)
      .Bind(3, static_cast<int64_t>(take.joints));
  insert->Bind(4, static_cast<int64_t>(take.channels)).Bind(5, take.skeleton_json);
  MOGRA_TRY(insert->Run());
  auto select = db.Prepare("SELECT id FROM skeletons WHERE hash = ?");
  if (!select) return select.error();
  select->Bind(1, take.skeleton_hash);
  auto row = select->Step();
  if (!row) return row.error();
  return select->Int(0);
}

Result<int64_t> InsertTake(sql::Connection& db, const PreparedFile& file, const PreparedTake& take,
                           int64_t skeleton_id, const ImportOptions& options) {
  auto insert = db.Prepare(
      "INSERT INTO takes (name, source_path, source_root, sha256, source_bytes, skeleton_id, "
      "frames, "
      "frame_time, unit, unit_scale, unit_method, performer, session, data_sha256, exr_bytes, "
      "layout, precision_m, fk_error_m, format) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, NULLIF(?, 0.0), "
      "CASE WHEN ? > 0.0 THEN ? END, ?)");
  if (!insert) return insert.error();
  insert->Bind(1, take.name).Bind(2, fs::absolute(file.path).lexically_normal().string());
  insert->Bind(3, static_cast<int64_t>(take.source_root)).Bind(4, file.sha256);
  insert->Bind(5, static_cast<int64_t>(file.bytes)).Bind(6, skeleton_id);
  insert->Bind(7, static_cast<int64_t>(take.frames)).Bind(8, take.frame_time);
  insert->Bind(9, take.units.unit).Bind(10, take.units.metres_per_unit).Bind(11, take.units.method);
  insert->Bind(12, options.performer).Bind(13, options.session);
  insert->Bind(14, take.data_sha256).Bind(15, take.exr_bytes);
  insert->Bind(16, static_cast<int64_t>(take.layout)).Bind(17, take.precision);
  insert->Bind(18, take.precision).Bind(19, take.fk_error).Bind(20, file.format);
  MOGRA_TRY(insert->Run());
  const int64_t take_id = db.LastInsertId();
  for (const BvhWarning& warning : take.warnings) {
    auto note = db.Prepare("INSERT INTO take_warnings (take_id, line, message) VALUES (?, ?, ?)");
    if (!note) return note.error();
    note->Bind(1, take_id).Bind(2, static_cast<int64_t>(warning.line)).Bind(3, warning.message);
    MOGRA_TRY(note->Run());
  }
  return take_id;
}

// Inserts one file's rows and renames its temp files into place (inside the open transaction).
// `renamed` collects final paths so a failed commit can remove them again.
Status StageFile(Library& library, PreparedFile& file, const ImportOptions& options,
                 ImportedFile& report, std::vector<std::string>& renamed) {
  auto existing = TakesWithHash(library, file.sha256);
  if (!existing) return existing.error();
  if (!existing->empty()) {  // another process, or an identical earlier file in this run
    report.outcome = ImportOutcome::kUnchanged;
    report.take_ids = *existing;
    ReleaseAll(file, true);
    return Status::Ok();
  }
  for (PreparedTake& take : file.takes) {
    auto skeleton_id = UpsertSkeleton(library.connection(), take);
    if (!skeleton_id) return skeleton_id.error();
    auto take_id = InsertTake(library.connection(), file, take, *skeleton_id, options);
    if (!take_id) return take_id.error();
    const std::string final_path = library.TakeFilePath(*take_id);
    if (::rename(take.temp_path.c_str(), final_path.c_str()) != 0) {
      return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot rename to", final_path));
    }
    take.temp_path.clear();
    renamed.push_back(final_path);
    ReachedStep(options, "renamed");
    report.take_ids.push_back(*take_id);
    report.frames += take.frames;
    if (take.precision > 0.0) {
      ++report.lossy_takes;
      report.max_fk_error = std::max(report.max_fk_error, take.fk_error);
    }
    if (report.warnings.empty()) {  // one file's takes share its warnings
      for (const BvhWarning& w : take.warnings) report.warnings.push_back(w.message);
    }
  }
  report.outcome = ImportOutcome::kImported;
  return Status::Ok();
}

// Commits files[first, last) as one transaction. On failure nothing of the batch remains.
Status CommitBatch(Library& library, std::vector<PreparedFile*>& files,
                   std::vector<ImportedFile*>& reports, const ImportOptions& options) {
  std::vector<std::string> renamed;
  auto fail = [&](const Error& error) {
    for (const std::string& path : renamed) ::unlink(path.c_str());
    for (size_t i = 0; i < files.size(); ++i) {
      ReleaseAll(*files[i], true);
      reports[i]->outcome = ImportOutcome::kFailed;
      reports[i]->take_ids.clear();
      reports[i]->warnings.clear();
      reports[i]->lossy_takes = 0;
      reports[i]->max_fk_error = 0.0;
      reports[i]->message = files[i]->path + ": not imported: " + error.message;
    }
    return Status(error);
  };
  // Every temp file of the batch reaches the disk before any of them gets its final name.
  if (Status synced = SyncFilesystem(library.TakesDirectory()); !synced)
    return fail(synced.error());
  auto transaction = sql::Transaction::Begin(library.connection());
  if (!transaction) return fail(transaction.error());
  for (size_t i = 0; i < files.size(); ++i) {
    if (Status staged = StageFile(library, *files[i], options, *reports[i], renamed); !staged) {
      return fail(staged.error());
    }
  }
  if (Status synced = SyncDirectory(library.TakesDirectory()); !synced) return fail(synced.error());
  ReachedStep(options, "before-commit");
  if (Status committed = transaction->Commit(); !committed) return fail(committed.error());
  ReachedStep(options, "after-commit");
  for (PreparedFile* file : files) ReleaseAll(*file, false);
  return Status::Ok();
}

void Tally(ImportReport& report) {
  for (const ImportedFile& file : report.files) {
    switch (file.outcome) {
      case ImportOutcome::kImported:
        ++report.imported;
        report.frames += file.frames;
        report.lossy_takes += file.lossy_takes;
        report.max_fk_error = std::max(report.max_fk_error, file.max_fk_error);
        break;
      case ImportOutcome::kUnchanged:
        ++report.unchanged;
        break;
      case ImportOutcome::kFailed:
        ++report.failed;
        break;
      case ImportOutcome::kSkipped:
        ++report.skipped;
        break;
    }
    report.bytes += file.bytes;
  }
}

}  // namespace

Status CreateLockedTempFile(const std::string& takes_directory, std::string& path, int& fd) {
  path = takes_directory + "/.import-" + std::to_string(::getpid()) + "-" + RandomName() + ".exr";
  fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot create", path));
  if (::flock(fd, LOCK_EX) != 0) {
    return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot lock", path));
  }
  return Status::Ok();
}

Status ReplaceTempFileContents(int fd, const std::string& path, const std::string& bytes) {
  if (::ftruncate(fd, 0) != 0 || ::lseek(fd, 0, SEEK_SET) != 0) {
    return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot rewrite", path));
  }
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t put = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (put < 0 && errno == EINTR) continue;
    if (put < 0) return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot write", path));
    done += static_cast<size_t>(put);
  }
  return Status::Ok();
}

std::vector<std::string> FindImportDebris(const std::string& takes_directory) {
  std::vector<std::string> debris;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(takes_directory, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(".import-", 0) != 0) continue;
    const size_t dash = name.find('-', 8);
    const std::string digits = name.substr(8, dash == std::string::npos ? 0 : dash - 8);
    if (digits.empty() || !std::all_of(digits.begin(), digits.end(), ::isdigit) ||
        digits.size() > 9)
      continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH)
      continue;  // alive (or not ours to ask)
    // A reused pid's process might still be… anything: the lock says whether an import holds it.
    const int fd = ::open(entry.path().c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) continue;
    const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
    ::close(fd);
    if (free) debris.push_back(entry.path().string());
  }
  std::sort(debris.begin(), debris.end());
  return debris;
}

Result<std::vector<std::string>> ExpandImportInputs(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (!fs::is_directory(input, ec)) {
      files.push_back(input);  // a missing file fails in its own report line
      continue;
    }
    std::vector<std::string> found;
    for (auto it = fs::recursive_directory_iterator(
             input, fs::directory_options::skip_permission_denied, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (IsCapturePath(it->path().string()) && it->is_regular_file(ec))
        found.push_back(it->path().string());
    }
    if (ec) return MakeError(ErrorCode::kIo, "cannot list '" + input + "': " + ec.message());
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

Result<ImportReport> ImportFiles(Library& library, const ImportOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  auto paths = ExpandImportInputs(options.inputs);
  if (!paths) return paths.error();
  auto known = KnownHashes(library);
  if (!known) return known.error();

  ImportReport report;
  for (const std::string& path : FindImportDebris(library.TakesDirectory())) {
    report.debris_removed += ::unlink(path.c_str()) == 0;
  }
  report.files.resize(paths->size());
  ImportProgress progress{0, paths->size(), 0, 0};
  for (size_t i = 0; i < paths->size(); ++i) {
    report.files[i].path = (*paths)[i];
    std::error_code ec;
    const auto size = fs::file_size((*paths)[i], ec);
    progress.bytes_total += ec ? 0 : size;
  }
  unsigned jobs = options.jobs ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  jobs = static_cast<unsigned>(std::min<size_t>(jobs, std::max<size_t>(1, paths->size())));
  PreparePool pool(*paths, options, library.TakesDirectory(), std::move(*known), jobs);

  std::vector<PreparedFile*> batch_files;
  std::vector<ImportedFile*> batch_reports;
  auto flush = [&] {
    if (batch_files.empty()) return;
    (void)CommitBatch(library, batch_files, batch_reports, options);  // failures are in the reports
    for (PreparedFile* file : batch_files) {
      progress.files_done++;
      progress.bytes_done += file->bytes;
    }
    batch_files.clear();
    batch_reports.clear();
    if (options.progress) options.progress(progress);
  };

  bool any_failed = false;
  auto batch_started = std::chrono::steady_clock::now();
  for (size_t i = 0; i < paths->size(); ++i) {
    PreparedFile* prepared = pool.Wait(i, options.all_or_nothing ? nullptr : options.stop);
    if (!prepared || (options.stop && options.stop->load() && !options.all_or_nothing)) {
      // Interrupted: this file and the rest are not imported; the batch so far still commits.
      report.interrupted = true;
      for (size_t k = i; k < paths->size(); ++k) {
        report.files[k].outcome = ImportOutcome::kSkipped;
        report.files[k].message = "not imported: interrupted";
      }
      if (prepared) pool.Abandon(i);
      break;
    }
    PreparedFile& file = *prepared;
    ImportedFile& entry = report.files[i];
    entry.bytes = file.bytes;
    if (!file.error.empty() || file.known) {
      if (!file.error.empty()) {
        entry.outcome = ImportOutcome::kFailed;
        entry.message = file.error;
        any_failed = true;
      } else {
        entry.outcome = ImportOutcome::kUnchanged;
        auto ids = TakesWithHash(library, file.sha256);
        if (ids) entry.take_ids = *ids;
      }
      if (!options.all_or_nothing) {
        progress.files_done++;
        progress.bytes_done += file.bytes;
        if (options.progress && batch_files.empty()) options.progress(progress);
      }
      continue;
    }
    if (batch_files.empty()) batch_started = std::chrono::steady_clock::now();
    batch_files.push_back(&file);
    batch_reports.push_back(&entry);
    const bool batch_done = batch_files.size() >= kMaxBatchFiles ||
                            std::chrono::steady_clock::now() - batch_started >= kMaxBatchTime;
    if (!options.all_or_nothing && batch_done) flush();
  }
  if (options.all_or_nothing) {
    if (options.stop && options.stop->load()) {
      report.interrupted = true;
      any_failed = true;  // nothing is committed: the import was not all done
    }
    if (any_failed) {
      for (size_t k = 0; k < batch_files.size(); ++k) {
        ReleaseAll(*batch_files[k], true);
        batch_reports[k]->outcome = ImportOutcome::kSkipped;
        batch_reports[k]->message =
            report.interrupted ? "not imported: interrupted, and --all-or-nothing is set"
                               : "not imported: another file failed and --all-or-nothing is set";
      }
      batch_files.clear();
    }
    flush();
  } else {
    flush();
  }
  Tally(report);
  for (const ImportedFile& file : report.files) {
    for (int64_t id : file.take_ids) {
      if (file.outcome == ImportOutcome::kImported) {
        std::error_code ec;
        report.exr_bytes += fs::file_size(library.TakeFilePath(id), ec);
      }
    }
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace mogra
