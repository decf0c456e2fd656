// mogra.Database, mogra.init and Database.import_files (db/library.h, db/import.h).
#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <cstdlib>

#include "db/annotation_log.h"
#include "db/clips.h"
#include "db/import.h"
#include "db/records_json.h"
#include "python/bindings.h"

namespace mogra::python {
namespace {

PyDatabase Open(const std::filesystem::path& path, const std::optional<std::string>& who,
                const std::optional<std::string>& track, bool create) {
  Result<Library> library = [&] {
    py::gil_scoped_release release;
    return create ? Library::Create(path.string()) : Library::Open(path.string());
  }();
  // As the CLI: the argument, else $MOGRA_TRACK; "" and "default" are the default track.
  const char* env = std::getenv("MOGRA_TRACK");
  auto parsed = Unwrap(ParseTrack(track ? *track : (env ? env : "")));
  return {std::make_shared<DatabaseHandle>(Unwrap(std::move(library)), who ? *who : DefaultAuthor(),
                                           std::move(parsed))};
}

}  // namespace

int64_t TakeRef(const py::handle& ref) {
  if (py::isinstance<py::int_>(ref)) return ref.cast<int64_t>();
  const std::string text = py::str(ref);
  if (auto id = ParseTakeRef(text)) return *id;
  Raise(MakeError(ErrorCode::kInvalidInput,
                  "expected take:<id> (or the take's number), found '" + text + "'"));
}

int64_t ClipRef(const py::handle& ref) {
  if (py::isinstance<py::int_>(ref)) return ref.cast<int64_t>();
  if (py::hasattr(ref, "id") && !py::isinstance<py::str>(ref))
    return ref.attr("id").cast<int64_t>();
  const std::string text = py::str(ref);
  if (auto id = ParseClipRef(text)) return *id;
  Raise(MakeError(ErrorCode::kInvalidInput, "expected clip:<id>, found '" + text + "'"));
}

DatabaseClass BindDatabase(py::module_& m) {
  m.def(
      "init",
      [](const std::filesystem::path& path, const std::optional<std::string>& who,
         const std::optional<std::string>& track) { return Open(path, who, track, true); },
      py::arg("path"), py::arg("who") = py::none(), py::arg("track") = py::none(),
      "Creates an empty database directory at `path` (mogra init) and opens it. Raises "
      "AlreadyExistsError when one is there.");

  DatabaseClass database(m, "Database",
                         "An open mogra database directory (catalog.sqlite + takes/*.exr).\n\n"
                         "`who` is the author of its edits in the annotation log (default: "
                         "$MOGRA_USER, else $USER, else the login name), as the CLI's --who; "
                         "`track` the label track its clips are read and edited on (default: "
                         "$MOGRA_TRACK, else the default track), as the CLI's --track.");
  database.def(py::init([](const std::filesystem::path& path, const std::optional<std::string>& who,
                           const std::optional<std::string>& track) {
                 return Open(path, who, track, false);
               }),
               py::arg("path"), py::arg("who") = py::none(), py::arg("track") = py::none());
  database.def_property_readonly(
      "track", [](const PyDatabase& d) { return TrackName(d.db->track); },
      "The label track clips are read and edited on: 'default', or an annotator's name.");
  database.def_property_readonly("path", [](const PyDatabase& d) { return d.db->library.path(); });
  database.def_property_readonly("who", [](const PyDatabase& d) { return d.db->who; });
  database.def_property_readonly(
      "revision",
      [](PyDatabase& d) {
        return WithDatabase(*d.db, [](Library& library) { return library.CatalogRevision(); });
      },
      "The catalog revision: it changes whenever takes or clips change.");
  database.def("__repr__", [](const PyDatabase& d) {
    return "<mogra.Database '" + d.db->library.path() + "' who='" + d.db->who + "'>";
  });

  database.def(
      "import_files",
      [](PyDatabase& d, const std::vector<std::string>& inputs, std::optional<std::string> session,
         std::optional<std::string> performer, std::optional<double> scale,
         std::optional<double> fps, unsigned jobs, bool lenient, bool all_or_nothing,
         std::optional<std::function<void(py::dict)>> progress) {
        ImportOptions options;
        options.inputs = inputs;
        options.session = std::move(session);
        options.performer = std::move(performer);
        options.metres_per_unit = scale;
        if (fps && !(*fps > 0.0 && *fps <= 10000.0)) {
          throw py::value_error("fps must be in (0, 10000]");
        }
        options.fps = fps;
        options.jobs = jobs;
        options.lenient = lenient;
        options.all_or_nothing = all_or_nothing;
        std::atomic<bool> stop{false};
        bool interrupted_by_python = false;
        std::optional<py::error_already_set> callback_error;
        options.stop = &stop;
        // Called on this thread with the GIL released: take it back for the callback, and stop
        // at the next batch on Ctrl-C (the import commits what it prepared, as the CLI does).
        options.progress = [&](const ImportProgress& p) {
          py::gil_scoped_acquire acquire;
          if (PyErr_CheckSignals() != 0) {
            interrupted_by_python = true;
            stop = true;
            PyErr_Clear();
            return;
          }
          if (!progress) return;
          py::dict state;
          state["files_done"] = p.files_done;
          state["files_total"] = p.files_total;
          state["bytes_done"] = p.bytes_done;
          state["bytes_total"] = p.bytes_total;
          try {
            (*progress)(state);
          } catch (py::error_already_set& e) {
            callback_error.emplace(std::move(e));  // stop cleanly, then raise it here
            stop = true;
          }
        };
        ImportReport report = WithDatabase(
            *d.db, [&options](Library& library) { return ImportFiles(library, options); });
        if (callback_error) throw std::move(*callback_error);
        if (interrupted_by_python) {
          PyErr_SetNone(PyExc_KeyboardInterrupt);
          throw py::error_already_set();
        }
        return ToPython(ImportReportJson(report));
      },
      py::arg("inputs"), py::kw_only(), py::arg("session") = py::none(),
      py::arg("performer") = py::none(), py::arg("scale") = py::none(), py::arg("fps") = py::none(),
      py::arg("jobs") = 0, py::arg("lenient") = false, py::arg("all_or_nothing") = false,
      py::arg("progress") = py::none(),
      "Imports capture files (BVH, glTF .glb/.gltf, FBX) and folders (searched for them), as "
      "`mogra import`; `fps` resamples glTF and FBX animations (docs/import.md). Returns the "
      "report: counts and one entry per file (outcome imported/unchanged/failed/skipped, its "
      "takes, the error). `progress(state)` gets files_done/files_total/bytes_done/bytes_total. "
      "Ctrl-C stops at the next batch, keeping what was committed. The GIL is released.");
  return database;
}

}  // namespace mogra::python
