// Errors as values across module boundaries (Recast/Detour style status results).
//
// A module never lets an exception escape its public functions: failures come back as
// `Status` or `Result<T>`, with a message a person can act on. Parsers put the location first,
// as "file:line:column: expected X, found Y", so editors and CI logs can jump to it.
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace mogra {

// What kind of failure happened; lets the CLI pick an exit code without parsing messages.
enum class ErrorCode {
  kInvalidInput,   // a file or argument that does not follow its format
  kNotFound,       // a take, clip or path that does not exist
  kAlreadyExists,  // e.g. creating a database where one is
  kIo,             // the operating system refused a read, write, rename or fsync
  kDatabase,       // SQLite reported an error
  kCorrupt,        // stored data disagrees with the catalog
  kConflict,       // a concurrent edit won (optimistic concurrency)
  kUnsupported,    // valid input that mogra does not handle (documented limits)
  kInternal,       // a bug: an invariant did not hold
};

struct Error {
  ErrorCode code = ErrorCode::kInternal;
  std::string message;
};

inline Error MakeError(ErrorCode code, std::string message) {
  return Error{code, std::move(message)};
}

// Result<T> holds either a T or an Error. Check ok() before value().
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}      // NOLINT: implicit by design
  Result(Error error) : state_(std::move(error)) {}  // NOLINT: implicit by design

  bool ok() const { return state_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & {
    assert(ok());
    return std::get<0>(state_);
  }
  const T& value() const& {
    assert(ok());
    return std::get<0>(state_);
  }
  T&& value() && {
    assert(ok());
    return std::get<0>(std::move(state_));
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const {
    assert(!ok());
    return std::get<1>(state_);
  }

 private:
  std::variant<T, Error> state_;
};

// Status is a Result with no value.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT: implicit by design
  static Status Ok() { return Status(); }

  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const Error& error() const {
    assert(!ok_);
    return error_;
  }

 private:
  Error error_;
  bool ok_ = true;
};

}  // namespace mogra

// Early return for Status/Result inside functions that themselves return Status or Result.
// Binds by reference: a named Result (MOGRA_TRY(parsed) before using *parsed) is not copied, and
// a temporary lives until the end of the block.
#define MOGRA_TRY(expr)                                       \
  do {                                                        \
    const auto& mogra_try_status_ = (expr);                   \
    if (!mogra_try_status_) return mogra_try_status_.error(); \
  } while (0)
