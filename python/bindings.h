// The `mogra` Python module (pybind11): a thin binding over the C++ libraries. Each bind_*.cpp
// binds one concept and holds no logic of its own: it converts arguments, calls the function
// the CLI calls, and converts the result (numpy arrays, the records' JSON dicts, exceptions).
//
// Threads: the GIL is released around every call into the libraries. A Database serialises its
// calls with its own mutex (one SQLite connection), always taken with the GIL released, so a
// progress callback (which takes the GIL back) cannot deadlock with a second Python thread.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <mutex>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/result.h"
#include "db/library.h"

namespace mogra {
class TransitionIndex;
}

namespace mogra::python {

namespace py = pybind11;

// Raises the mogra.Error subclass of the error's code, with the library's message (the CLI's).
[[noreturn]] void Raise(const Error& error);
template <typename T>
T Unwrap(Result<T>&& result) {
  if (!result.ok()) Raise(result.error());
  return std::move(result).value();
}
inline void Check(const Status& status) {
  if (!status.ok()) Raise(status.error());
}

// An nlohmann::json value as the Python object json.loads would give (dict, list, str, …).
py::object ToPython(const nlohmann::json& value);

// A float32 array that owns `values` (moved, not copied), with the given shape (C order).
py::array_t<float> OwnedArray(std::vector<float>&& values, const std::vector<py::ssize_t>& shape);

// One open database: the library and the author of its edits (the annotation log's "who"),
// and the transition index once a call needed it (reloaded when the catalog revision moves).
struct DatabaseHandle {
  DatabaseHandle(Library opened, std::string author, std::optional<std::string> label_track)
      : library(std::move(opened)), who(std::move(author)), track(std::move(label_track)) {}
  Library library;
  std::string who;
  std::optional<std::string> track;  // the label track clips are read and edited on (db/clips.h)
  std::mutex mutex;
  std::shared_ptr<const TransitionIndex> index;
  int64_t index_revision = -1;
};
using DatabasePtr = std::shared_ptr<DatabaseHandle>;

// Runs `work(library)` with the GIL released and the database's mutex held; its Result is
// unwrapped (an error raises) after the GIL is back.
template <typename Work>
auto WithDatabase(DatabaseHandle& db, Work&& work) {
  using R = decltype(work(db.library));
  std::optional<R> result;
  {
    py::gil_scoped_release release;
    std::lock_guard lock(db.mutex);
    result.emplace(work(db.library));
  }
  if constexpr (std::is_same_v<R, Status>) {
    Check(*result);
  } else {
    return Unwrap(std::move(*result));
  }
}

// The Python `Database`: a handle that takes, clips and scenes keep alive.
struct PyDatabase {
  DatabasePtr db;
};
using DatabaseClass = py::class_<PyDatabase>;

// "take:3", "3" or 3 → 3 (kInvalidInput otherwise); the same for "clip:N".
int64_t TakeRef(const py::handle& ref);
int64_t ClipRef(const py::handle& ref);

void BindErrors(py::module_& m);
DatabaseClass BindDatabase(py::module_& m);
void BindTakes(py::module_& m, DatabaseClass& database);
void BindClips(py::module_& m, DatabaseClass& database);
void BindGrammar(py::module_& m);
void BindTransitions(py::module_& m, DatabaseClass& database);
void BindSynthesis(py::module_& m, DatabaseClass& database);

}  // namespace mogra::python
