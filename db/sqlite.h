// A thin RAII layer over SQLite: connections, prepared statements and transactions that report
// failures as mogra::Status instead of return codes.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"

struct sqlite3;
struct sqlite3_stmt;

namespace mogra::sql {

class Statement {
 public:
  Statement() = default;
  Statement(sqlite3* db, sqlite3_stmt* stmt) : db_(db), stmt_(stmt) {}
  ~Statement();
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are 1-based, as in SQLite.
  Statement& Bind(int index, int64_t value);
  Statement& Bind(int index, double value);
  Statement& Bind(int index, std::string_view value);
  Statement& Bind(int index, const char* value) { return Bind(index, std::string_view(value)); }
  Statement& Bind(int index, const std::string& value) {
    return Bind(index, std::string_view(value));
  }
  Statement& Bind(int index, const std::optional<std::string>& value);
  Statement& BindNull(int index);

  // true when a row is available, false when done.
  Result<bool> Step();
  // Steps to completion, for statements that return no rows.
  Status Run();
  // Steps to completion, collecting the first column of every row as an integer (a list of ids).
  Result<std::vector<int64_t>> IntColumn();
  void Reset();
  bool prepared() const { return stmt_ != nullptr; }

  int64_t Int(int column) const;
  double Real(int column) const;
  std::string Text(int column) const;
  std::optional<std::string> OptionalText(int column) const;
  bool IsNull(int column) const;

 private:
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
  Status first_bind_error_;
};

class Connection {
 public:
  Connection() = default;
  ~Connection();
  Connection(Connection&& other) noexcept;
  Connection& operator=(Connection&& other) noexcept;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Opens (creating when `create`) with WAL, foreign keys and a generous busy timeout, so
  // that a second process waits for the writer instead of failing.
  static Result<Connection> Open(const std::string& path, bool create);

  Status Exec(std::string_view sql);
  Result<Statement> Prepare(std::string_view sql);
  int64_t LastInsertId() const;
  std::string ErrorMessage() const;
  sqlite3* handle() const { return db_; }

 private:
  sqlite3* db_ = nullptr;
};

// A scalar SQL function of one text argument with an integer result, registered on a connection
// for as long as this object lives (and unregistered when it goes out of scope): queries reach a
// rule that lives in C++ (a grammar's verdict on an action string) without leaving SQL. SQLite
// calls it on the thread that steps the statement; a NULL argument gives NULL without a call.
class ScalarFunction {
 public:
  using Fn = std::function<int64_t(std::string_view)>;
  static Result<ScalarFunction> Register(Connection& connection, const char* name, Fn fn);
  ScalarFunction() = default;
  ScalarFunction(ScalarFunction&& other) noexcept
      : db_(other.db_), name_(std::move(other.name_)), fn_(std::move(other.fn_)) {
    other.db_ = nullptr;
  }
  ScalarFunction& operator=(ScalarFunction&& other) noexcept;
  ScalarFunction(const ScalarFunction&) = delete;
  ScalarFunction& operator=(const ScalarFunction&) = delete;
  ~ScalarFunction();

 private:
  void Unregister();
  sqlite3* db_ = nullptr;
  std::string name_;
  std::unique_ptr<Fn> fn_;  // its address is SQLite's user data
};

// BEGIN IMMEDIATE … COMMIT, rolled back when it goes out of scope uncommitted. IMMEDIATE takes
// the write lock up front, so two writers queue instead of deadlocking on lock upgrade.
class Transaction {
 public:
  static Result<Transaction> Begin(Connection& connection);
  Transaction() = default;  // holds nothing
  Transaction(Transaction&& other) noexcept : connection_(other.connection_) {
    other.connection_ = nullptr;
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  Transaction& operator=(Transaction&&) = delete;
  ~Transaction();
  Status Commit();

 private:
  explicit Transaction(Connection* connection) : connection_(connection) {}
  Connection* connection_ = nullptr;
};

// SAVEPOINT … RELEASE inside an open transaction: a step that can fail on its own without
// undoing what the transaction did before it. Rolled back to its start when it goes out of scope
// unreleased.
class Savepoint {
 public:
  static Result<Savepoint> Begin(Connection& connection);
  Savepoint() = default;  // holds nothing
  bool held() const { return connection_ != nullptr; }
  Savepoint(Savepoint&& other) noexcept : connection_(other.connection_) {
    other.connection_ = nullptr;
  }
  Savepoint(const Savepoint&) = delete;
  Savepoint& operator=(const Savepoint&) = delete;
  Savepoint& operator=(Savepoint&&) = delete;
  ~Savepoint();
  Status Release();

 private:
  explicit Savepoint(Connection* connection) : connection_(connection) {}
  Connection* connection_ = nullptr;
};

}  // namespace mogra::sql
