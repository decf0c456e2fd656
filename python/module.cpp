// PYBIND11_MODULE(_mogra): the errors, the shared conversions, and each concept's bindings.
#include <nlohmann/json.hpp>

#include "python/bindings.h"

namespace mogra::python {
namespace {

// mogra.Error and one subclass per ErrorCode, created once with the module. Handles, not
// objects: the module owns the types, and a static py::object would be released after the
// interpreter has finalised.
struct ErrorTypes {
  py::handle base, invalid_input, not_found, already_exists, io, database, corrupt, conflict,
      unsupported, internal;
};
ErrorTypes& Errors() {
  static ErrorTypes types;
  return types;
}

}  // namespace

void Raise(const Error& error) {
  ErrorTypes& t = Errors();
  py::handle type;
  switch (error.code) {
    case ErrorCode::kInvalidInput:
      type = t.invalid_input;
      break;
    case ErrorCode::kNotFound:
      type = t.not_found;
      break;
    case ErrorCode::kAlreadyExists:
      type = t.already_exists;
      break;
    case ErrorCode::kIo:
      type = t.io;
      break;
    case ErrorCode::kDatabase:
      type = t.database;
      break;
    case ErrorCode::kCorrupt:
      type = t.corrupt;
      break;
    case ErrorCode::kConflict:
      type = t.conflict;
      break;
    case ErrorCode::kUnsupported:
      type = t.unsupported;
      break;
    case ErrorCode::kInternal:
      type = t.internal;
      break;
  }
  PyErr_SetString(type.ptr(), error.message.c_str());
  throw py::error_already_set();
}

py::object ToPython(const nlohmann::json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

py::array_t<float> OwnedArray(std::vector<float>&& values, const std::vector<py::ssize_t>& shape) {
  auto* owned = new std::vector<float>(std::move(values));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<float>*>(p); });
  return py::array_t<float>(shape, owned->data(), free_when_done);
}

void BindErrors(py::module_& m) {
  ErrorTypes& t = Errors();
  auto make = [&m](const char* name, py::handle base, const char* doc) {
    py::object type = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
        (std::string("mogra.") + name).c_str(), doc, base.ptr(), nullptr));
    m.attr(name) = type;  // the module keeps the type alive
    return py::handle(type);
  };
  t.base = make("Error", PyExc_Exception,
                "Every error mogra raises; the message is the CLI's, with its location "
                "(file:line, a JSON pointer, take:N or clip:N).");
  t.invalid_input =
      make("InvalidInputError", t.base, "A file or argument that does not follow its format.");
  t.not_found = make("NotFoundError", t.base, "A take, clip or path that does not exist.");
  t.already_exists = make("AlreadyExistsError", t.base, "E.g. creating a database where one is.");
  t.io = make("IoError", t.base, "The operating system refused a read, write, rename or fsync.");
  t.database = make("DatabaseError", t.base, "SQLite reported an error.");
  t.corrupt = make("CorruptError", t.base, "Stored data disagrees with the catalog.");
  t.conflict = make("ConflictError", t.base,
                    "A concurrent edit won: the row changed since the version given.");
  t.unsupported = make("UnsupportedError", t.base, "Valid input that mogra does not handle.");
  t.internal = make("InternalError", t.base, "A bug: an invariant did not hold.");
}

}  // namespace mogra::python

PYBIND11_MODULE(_mogra, m) {
  using namespace mogra::python;
  m.doc() = "mogra's C++ library for Python (see docs/python.md); import it as `mogra`.";
  BindErrors(m);
  DatabaseClass database = BindDatabase(m);
  BindTakes(m, database);
  BindClips(m, database);
  BindGrammar(m);
  BindTransitions(m, database);
  BindSynthesis(m, database);
}
