#include "db/sqlite.h"

#include <sqlite3.h>
#include <sys/statvfs.h>

#include <cstring>
#include <filesystem>
#include <utility>

namespace mogra::sql {
namespace {

// Failures of the file system under the catalog (full disk, read-only directory, I/O error)
// name the catalog's file and the system's reason, so the message says where to look.
Error SqlError(sqlite3* db, std::string_view what) {
  if (!db) return MakeError(ErrorCode::kDatabase, std::string(what) + ": no connection");
  std::string message = std::string(what) + ": " + sqlite3_errmsg(db);
  const int code = sqlite3_errcode(db) & 0xff;
  if (code == SQLITE_FULL || code == SQLITE_READONLY || code == SQLITE_IOERR ||
      code == SQLITE_CANTOPEN || code == SQLITE_PERM) {
    const char* file = sqlite3_db_filename(db, "main");
    if (file && *file) message += std::string(" ('") + file + "'";
    const int system = sqlite3_system_errno(db);
    if (system != 0) message += std::string(file && *file ? ": " : " (") + std::strerror(system);
    if ((file && *file) || system != 0) message += ")";
    return MakeError(ErrorCode::kIo, message);
  }
  return MakeError(ErrorCode::kDatabase, message);
}

// Ten minutes: a long import in another process commits in short batches, so waiting is fine.
constexpr int kBusyTimeoutMs = 600000;

}  // namespace

Statement::~Statement() {
  if (stmt_) sqlite3_finalize(stmt_);
}
Statement::Statement(Statement&& other) noexcept
    : db_(other.db_),
      stmt_(std::exchange(other.stmt_, nullptr)),
      first_bind_error_(std::move(other.first_bind_error_)) {}
Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    if (stmt_) sqlite3_finalize(stmt_);
    db_ = other.db_;
    stmt_ = std::exchange(other.stmt_, nullptr);
    first_bind_error_ = std::move(other.first_bind_error_);
  }
  return *this;
}

Statement& Statement::Bind(int index, int64_t value) {
  if (sqlite3_bind_int64(stmt_, index, value) != SQLITE_OK && first_bind_error_.ok()) {
    first_bind_error_ = SqlError(db_, "bind");
  }
  return *this;
}
Statement& Statement::Bind(int index, double value) {
  if (sqlite3_bind_double(stmt_, index, value) != SQLITE_OK && first_bind_error_.ok()) {
    first_bind_error_ = SqlError(db_, "bind");
  }
  return *this;
}
Statement& Statement::Bind(int index, std::string_view value) {
  if (sqlite3_bind_text64(stmt_, index, value.data(), value.size(), SQLITE_TRANSIENT,
                          SQLITE_UTF8) != SQLITE_OK &&
      first_bind_error_.ok()) {
    first_bind_error_ = SqlError(db_, "bind");
  }
  return *this;
}
Statement& Statement::Bind(int index, const std::optional<std::string>& value) {
  return value ? Bind(index, std::string_view(*value)) : BindNull(index);
}
Statement& Statement::BindNull(int index) {
  if (sqlite3_bind_null(stmt_, index) != SQLITE_OK && first_bind_error_.ok()) {
    first_bind_error_ = SqlError(db_, "bind");
  }
  return *this;
}

Result<bool> Statement::Step() {
  if (!first_bind_error_.ok()) return first_bind_error_.error();
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  if ((rc & 0xff) == SQLITE_CONSTRAINT) {
    // db/ checks its rules before writing and says so in words; this is the last line, for a
    // rule that no check caught, phrased for a person rather than as "query failed".
    return MakeError(ErrorCode::kInvalidInput,
                     std::string("the catalog refused the change (") + sqlite3_errmsg(db_) + ")");
  }
  return SqlError(db_, "query failed");
}

Status Statement::Run() {
  for (;;) {
    auto row = Step();
    if (!row) return row.error();
    if (!*row) return Status::Ok();
  }
}

Result<std::vector<int64_t>> Statement::IntColumn() {
  std::vector<int64_t> values;
  for (;;) {
    auto row = Step();
    if (!row) return row.error();
    if (!*row) return values;
    values.push_back(Int(0));
  }
}

void Statement::Reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
  first_bind_error_ = Status::Ok();
}

int64_t Statement::Int(int column) const {
  return sqlite3_column_int64(stmt_, column);
}
double Statement::Real(int column) const {
  return sqlite3_column_double(stmt_, column);
}
bool Statement::IsNull(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}
std::string Statement::Text(int column) const {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  return text ? std::string(text, static_cast<size_t>(sqlite3_column_bytes(stmt_, column)))
              : std::string();
}
std::optional<std::string> Statement::OptionalText(int column) const {
  if (IsNull(column)) return std::nullopt;
  return Text(column);
}

Connection::~Connection() {
  if (db_) sqlite3_close_v2(db_);
}
Connection::Connection(Connection&& other) noexcept : db_(std::exchange(other.db_, nullptr)) {}
Connection& Connection::operator=(Connection&& other) noexcept {
  if (this != &other) {
    if (db_) sqlite3_close_v2(db_);
    db_ = std::exchange(other.db_, nullptr);
  }
  return *this;
}

Result<Connection> Connection::Open(const std::string& path, bool create) {
  Connection connection;
  const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX | (create ? SQLITE_OPEN_CREATE : 0);
  if (sqlite3_open_v2(path.c_str(), &connection.db_, flags, nullptr) != SQLITE_OK) {
    return SqlError(connection.db_, "cannot open catalog '" + path + "'");
  }
  sqlite3_busy_timeout(connection.db_, kBusyTimeoutMs);
  sqlite3_extended_result_codes(connection.db_, 1);
  for (const char* pragma :
       {"PRAGMA journal_mode=WAL", "PRAGMA synchronous=FULL", "PRAGMA foreign_keys=ON"}) {
    if (Status set = connection.Exec(pragma); !set) {
      // The first statement reads the file and sets up the WAL journal beside it, which needs a
      // writable directory even to read.
      const std::string directory = std::filesystem::path(path).parent_path().string();
      struct statvfs fs {};
      if (::statvfs(directory.empty() ? "." : directory.c_str(), &fs) == 0 &&
          (fs.f_flag & ST_RDONLY)) {
        std::string message = "cannot open catalog '" + path;
        message.append("': '").append(directory).append(
            "' is on a read-only file system, and mogra writes its journal there even to read "
            "(mount it "
            "read-write)");
        return MakeError(ErrorCode::kIo, std::move(message));
      }
      return MakeError(set.error().code,
                       "cannot open catalog '" + path + "': " + set.error().message);
    }
  }
  return connection;
}

Status Connection::Exec(std::string_view sql) {
  char* message = nullptr;
  const std::string text(sql);
  if (sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    sqlite3_free(message);
    return SqlError(db_, "SQL failed");
  }
  return Status::Ok();
}

Result<Statement> Connection::Prepare(std::string_view sql) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &stmt, nullptr) !=
      SQLITE_OK) {
    return SqlError(db_, "cannot prepare '" + std::string(sql.substr(0, 60)) + "'");
  }
  return Statement(db_, stmt);
}

int64_t Connection::LastInsertId() const {
  return sqlite3_last_insert_rowid(db_);
}
std::string Connection::ErrorMessage() const {
  return sqlite3_errmsg(db_);
}

namespace {

void CallScalarFunction(sqlite3_context* context, int argc, sqlite3_value** argv) {
  if (argc != 1 || sqlite3_value_type(argv[0]) == SQLITE_NULL) {
    sqlite3_result_null(context);
    return;
  }
  const auto* text = reinterpret_cast<const char*>(sqlite3_value_text(argv[0]));
  const auto bytes = static_cast<size_t>(sqlite3_value_bytes(argv[0]));
  const auto& fn = *static_cast<const ScalarFunction::Fn*>(sqlite3_user_data(context));
  try {
    sqlite3_result_int64(context, fn(std::string_view(text ? text : "", bytes)));
  } catch (const std::exception& e) {  // never through SQLite's C frames
    sqlite3_result_error(context, e.what(), -1);
  }
}

}  // namespace

Result<ScalarFunction> ScalarFunction::Register(Connection& connection, const char* name, Fn fn) {
  ScalarFunction function;
  function.fn_ = std::make_unique<Fn>(std::move(fn));
  if (sqlite3_create_function_v2(connection.handle(), name, 1, SQLITE_UTF8, function.fn_.get(),
                                 CallScalarFunction, nullptr, nullptr, nullptr) != SQLITE_OK) {
    return SqlError(connection.handle(), std::string("cannot register SQL function ") + name);
  }
  function.db_ = connection.handle();
  function.name_ = name;
  return function;
}

void ScalarFunction::Unregister() {
  if (db_) {
    sqlite3_create_function_v2(db_, name_.c_str(), 1, SQLITE_UTF8, nullptr, nullptr, nullptr,
                               nullptr, nullptr);
  }
  db_ = nullptr;
}

ScalarFunction& ScalarFunction::operator=(ScalarFunction&& other) noexcept {
  if (this != &other) {
    Unregister();
    db_ = std::exchange(other.db_, nullptr);
    name_ = std::move(other.name_);
    fn_ = std::move(other.fn_);
  }
  return *this;
}

ScalarFunction::~ScalarFunction() {
  Unregister();
}

Result<Transaction> Transaction::Begin(Connection& connection) {
  MOGRA_TRY(connection.Exec("BEGIN IMMEDIATE"));
  return Transaction(&connection);
}

Transaction::~Transaction() {
  if (connection_) (void)connection_->Exec("ROLLBACK");
}

Status Transaction::Commit() {
  Status status = connection_->Exec("COMMIT");
  if (status.ok()) connection_ = nullptr;
  return status;
}

Result<Savepoint> Savepoint::Begin(Connection& connection) {
  MOGRA_TRY(connection.Exec("SAVEPOINT mogra_step"));
  return Savepoint(&connection);
}

Savepoint::~Savepoint() {
  // The innermost savepoint of that name: nested steps unwind in order.
  if (connection_) (void)connection_->Exec("ROLLBACK TO mogra_step; RELEASE mogra_step");
}

Status Savepoint::Release() {
  Status status = connection_->Exec("RELEASE mogra_step");
  if (status.ok()) connection_ = nullptr;
  return status;
}

}  // namespace mogra::sql
