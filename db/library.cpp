#include "db/library.h"

#include <charconv>
#include <filesystem>
#include <random>

#include "core/file_io.h"
#include "db/schema.h"
#include "db/skeleton_json.h"
#include "db/take_store.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTakeColumns =
    "t.id, t.name, t.source_path, t.source_root, t.sha256, t.source_bytes, t.skeleton_id, "
    "s.joint_count, s.channel_count, t.frames, t.frame_time, t.unit, t.unit_scale, t.unit_method, "
    "t.performer, t.session, t.data_sha256, t.exr_bytes, t.imported_at, t.date, "
    "t.layout, coalesce(t.precision_m, 0), coalesce(t.fk_error_m, 0), t.format";

}  // namespace

const char* TakeRecordColumns() {
  return kTakeColumns;
}

TakeRecord ReadTakeRecord(const sql::Statement& row, int first) {
  TakeRecord take;
  take.id = row.Int(first + 0);
  take.name = row.Text(first + 1);
  take.source_path = row.Text(first + 2);
  take.source_root = static_cast<uint32_t>(row.Int(first + 3));
  take.sha256 = row.Text(first + 4);
  take.source_bytes = row.Int(first + 5);
  take.skeleton_id = row.Int(first + 6);
  take.joint_count = static_cast<uint32_t>(row.Int(first + 7));
  take.channel_count = static_cast<uint32_t>(row.Int(first + 8));
  take.frames = static_cast<uint32_t>(row.Int(first + 9));
  take.frame_time = row.Real(first + 10);
  take.unit = row.Text(first + 11);
  take.unit_scale = row.Real(first + 12);
  take.unit_method = row.Text(first + 13);
  take.performer = row.OptionalText(first + 14);
  take.session = row.OptionalText(first + 15);
  take.data_sha256 = row.Text(first + 16);
  take.exr_bytes = row.Int(first + 17);
  take.imported_at = row.Text(first + 18);
  take.date = row.OptionalText(first + 19);
  take.layout = static_cast<int>(row.Int(first + 20));
  take.precision_m = row.Real(first + 21);
  take.fk_error_m = row.Real(first + 22);
  take.format = row.Text(first + 23);
  return take;
}

namespace {

std::string RandomSuffix() {
  std::random_device device;
  return std::to_string(device()) + std::to_string(device());
}

}  // namespace

Result<Library> Library::Create(const std::string& path) {
  std::error_code ec;
  if (fs::exists(path, ec)) {
    if (fs::exists(fs::path(path) / "catalog.sqlite", ec)) {
      return MakeError(ErrorCode::kAlreadyExists, "'" + path + "' already holds a mogra database");
    }
    if (!fs::is_directory(path, ec) || !fs::is_empty(path, ec)) {
      return MakeError(ErrorCode::kAlreadyExists,
                       "'" + path + "' exists and is not an empty directory");
    }
    fs::remove(path, ec);
  }
  // Build the database beside its final place and rename it in, so a crash never leaves a
  // half-made database at `path`.
  const fs::path target = fs::absolute(path).lexically_normal();
  const fs::path staging =
      target.parent_path() / ("." + target.filename().string() + ".init-" + RandomSuffix());
  if (!fs::create_directories(staging / "takes", ec)) {
    return MakeError(ErrorCode::kIo, "cannot create '" + staging.string() + "': " + ec.message());
  }
  {
    auto connection = sql::Connection::Open((staging / "catalog.sqlite").string(), true);
    if (!connection) {
      fs::remove_all(staging, ec);
      return connection.error();
    }
    if (Status migrated = Migrate(*connection); !migrated) {
      fs::remove_all(staging, ec);
      return migrated.error();
    }
  }
  fs::rename(staging, target, ec);
  if (ec) {
    fs::remove_all(staging);
    return MakeError(ErrorCode::kIo, "cannot create '" + path + "': " + ec.message());
  }
  MOGRA_TRY(SyncDirectory(target.parent_path().string()));
  return Open(path);
}

Result<Library> Library::Open(const std::string& path) {
  std::error_code ec;
  const std::string catalog = path + "/catalog.sqlite";
  if (!fs::is_regular_file(catalog, ec)) {
    // Suggest `mogra init` only where it would work: a path that is missing or an empty folder.
    if (fs::exists(path, ec) && !fs::is_directory(path, ec)) {
      return MakeError(ErrorCode::kNotFound,
                       "no mogra database at '" + path +
                           "': it is a file, not a database directory (--db names the "
                           "directory made by 'mogra init')");
    }
    if (fs::is_directory(path, ec) && !fs::is_empty(path, ec)) {
      return MakeError(ErrorCode::kNotFound,
                       "no mogra database at '" + path +
                           "': the folder holds other files and no catalog.sqlite (--db "
                           "names the directory made by 'mogra init'; is it the right path?)");
    }
    return MakeError(ErrorCode::kNotFound,
                     "no mogra database at '" + path + "' (run 'mogra init " + path + "')");
  }
  auto connection = sql::Connection::Open(catalog, false);
  if (!connection) return connection.error();
  MOGRA_TRY(Migrate(*connection));
  fs::create_directories(fs::path(path) / "takes", ec);
  return Library(path, std::move(*connection));
}

std::string Library::TakeFilePath(int64_t take_id) const {
  return TakesDirectory() + "/" + std::to_string(take_id) + ".exr";
}

Result<std::vector<TakeRecord>> Library::ListTakes() {
  auto query =
      connection_.Prepare(std::string("SELECT ") + TakeRecordColumns() +
                          " FROM takes t JOIN skeletons s ON s.id = t.skeleton_id ORDER BY t.id");
  if (!query) return query.error();
  std::vector<TakeRecord> takes;
  for (;;) {
    auto row = query->Step();
    if (!row) return row.error();
    if (!*row) break;
    takes.push_back(ReadTakeRecord(*query));
  }
  return takes;
}

namespace {

// Prepares `sql` into `statement` the first time; afterwards the statement is reused.
Status PrepareOnce(sql::Connection& connection, sql::Statement& statement, std::string_view sql) {
  if (statement.prepared()) return Status::Ok();
  auto prepared = connection.Prepare(sql);
  if (!prepared) return prepared.error();
  statement = std::move(*prepared);
  return Status::Ok();
}

// Resets a reused statement when the read is over, whichever way it ends.
struct ResetOnExit {
  sql::Statement& statement;
  ~ResetOnExit() { statement.Reset(); }
};

}  // namespace

Result<TakeRecord> Library::GetTake(int64_t take_id) {
  MOGRA_TRY(
      PrepareOnce(connection_, take_query_,
                  std::string("SELECT ") + TakeRecordColumns() +
                      " FROM takes t JOIN skeletons s ON s.id = t.skeleton_id WHERE t.id = ?"));
  const ResetOnExit reset{take_query_};
  take_query_.Bind(1, take_id);
  auto row = take_query_.Step();
  if (!row) return row.error();
  if (!*row) {
    return MakeError(ErrorCode::kNotFound,
                     "no take:" + std::to_string(take_id) + " in '" + path_ + "'");
  }
  return ReadTakeRecord(take_query_);
}

Result<Skeleton> Library::LoadSkeleton(int64_t skeleton_id) {
  if (auto cached = skeletons_.find(skeleton_id); cached != skeletons_.end()) {
    return cached->second;
  }
  MOGRA_TRY(
      PrepareOnce(connection_, skeleton_query_, "SELECT definition FROM skeletons WHERE id = ?"));
  const ResetOnExit reset{skeleton_query_};
  skeleton_query_.Bind(1, skeleton_id);
  auto row = skeleton_query_.Step();
  if (!row) return row.error();
  if (!*row)
    return MakeError(ErrorCode::kCorrupt, "missing skeleton " + std::to_string(skeleton_id));
  auto skeleton = SkeletonFromJson(skeleton_query_.Text(0));
  if (!skeleton) return skeleton;
  if (skeletons_.size() >= kMaxCachedSkeletons) skeletons_.clear();
  skeletons_.emplace(skeleton_id, *skeleton);
  return skeleton;
}

Result<Take> Library::LoadTake(int64_t take_id, uint32_t first, uint32_t end) {
  auto record = GetTake(take_id);
  if (!record) return record.error();
  auto skeleton = LoadSkeleton(record->skeleton_id);
  if (!skeleton) return skeleton.error();
  if (end == 0) end = record->frames;
  std::vector<float> values;
  MOGRA_TRY(
      ReadTakeExrFrames(TakeFilePath(take_id), *skeleton, first, end, values, record->data_sha256));
  Take take;
  take.name = record->name;
  take.source_root = record->source_root;
  take.root_name = skeleton->name(0);
  take.units = UnitDetection{record->unit_scale, record->unit, record->unit_method, 0.0};
  take.motion =
      Motion(end - first, skeleton->channel_count(), record->frame_time, std::move(values));
  take.skeleton = std::move(*skeleton);
  return take;
}

Result<int64_t> Library::CatalogRevision() {
  auto query = connection_.Prepare("SELECT value FROM catalog_state WHERE key = 'revision'");
  if (!query) return query.error();
  auto row = query->Step();
  if (!row) return row.error();
  return *row ? query->Int(0) : 0;
}

Result<std::vector<std::string>> Library::TakeWarnings(int64_t take_id) {
  auto query =
      connection_.Prepare("SELECT message FROM take_warnings WHERE take_id = ? ORDER BY id");
  if (!query) return query.error();
  query->Bind(1, take_id);
  std::vector<std::string> warnings;
  for (;;) {
    auto row = query->Step();
    if (!row) return row.error();
    if (!*row) return warnings;
    warnings.push_back(query->Text(0));
  }
}

std::optional<int64_t> ParseTakeRef(const std::string& text) {
  std::string_view digits = text;
  if (digits.rfind("take:", 0) == 0) digits.remove_prefix(5);
  int64_t id = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), id);
  if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size() || id <= 0)
    return std::nullopt;
  return id;
}

}  // namespace mogra
