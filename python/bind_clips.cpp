// mogra.Clip, Database.clips (the filters of `mogra query`) and labelling through ClipStore: the
// same annotation log, version checks and undo as the CLI and the annotator.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <nlohmann/json.hpp>

#include "db/annotation_log.h"
#include "db/clips.h"
#include "db/label_propagation.h"
#include "db/records_json.h"
#include "python/bindings.h"
#include "python/takes.h"

namespace mogra::python {
namespace {

struct PyClip {
  DatabasePtr db;
  Clip clip;
};

std::vector<PyClip> Wrap(const DatabasePtr& db, std::vector<Clip>&& clips) {
  std::vector<PyClip> out;
  out.reserve(clips.size());
  for (Clip& c : clips) out.push_back({db, std::move(c)});
  return out;
}

std::vector<ClipAtVersion> ClipsAtVersions(const py::object& clips,
                                           std::optional<int64_t> version) {
  std::vector<ClipAtVersion> out;
  if (py::isinstance<py::str>(clips) || py::isinstance<py::int_>(clips) ||
      py::hasattr(clips, "row_version")) {
    out.push_back({ClipRef(clips), version});
    if (!version && py::hasattr(clips, "row_version"))
      out.back().version = clips.attr("row_version").cast<int64_t>();
    return out;
  }
  if (version) {
    Raise(MakeError(ErrorCode::kInvalidInput,
                    "version: applies to one clip; for several, pass Clip objects (each "
                    "carries its row_version)"));
  }
  for (const py::handle item : clips) {
    ClipAtVersion at{ClipRef(item), std::nullopt};
    if (py::hasattr(item, "row_version")) at.version = item.attr("row_version").cast<int64_t>();
    out.push_back(at);
  }
  return out;
}

}  // namespace

void BindClips(py::module_& m, DatabaseClass& database) {
  py::class_<PyClip>(m, "Clip",
                     "A clip: frames [first, end) of a take with a grammar symbol, proposed or "
                     "confirmed. Its fields are those of `mogra query --json`.")
      .def_property_readonly("id", [](const PyClip& c) { return c.clip.id; })
      .def_property_readonly("ref", [](const PyClip& c) { return RecordRef("clip", c.clip.id); })
      .def_property_readonly("take_id", [](const PyClip& c) { return c.clip.take_id; })
      .def_property_readonly("first", [](const PyClip& c) { return c.clip.first; })
      .def_property_readonly(
          "end", [](const PyClip& c) { return c.clip.end; },
          "The first frame after the clip (exclusive).")
      .def_property_readonly("frames", [](const PyClip& c) { return c.clip.frames(); })
      .def_property_readonly("symbol", [](const PyClip& c) { return c.clip.symbol; })
      .def_property_readonly(
          "status", [](const PyClip& c) { return c.clip.status; }, "'proposed' or 'confirmed'.")
      .def_property_readonly(
          "confidence", [](const PyClip& c) { return c.clip.confidence; },
          "A machine proposal's confidence in [0, 1]; None once a person chose.")
      .def_property_readonly(
          "performer", [](const PyClip& c) { return c.clip.Performer(); },
          "The clip's own performer, else its take's.")
      .def_property_readonly("tags", [](const PyClip& c) { return c.clip.tags; })
      .def_property_readonly("origin", [](const PyClip& c) { return c.clip.origin; })
      .def_property_readonly(
          "row_version", [](const PyClip& c) { return c.clip.row_version; },
          "Passed back by edits: a stale one raises ConflictError.")
      .def(
          "to_dict", [](const PyClip& c) { return ToPython(ClipJson(c.clip)); },
          "The row in the words of `mogra query --json` (docs/json.md).")
      .def(
          "take", [](PyClip& c) { return ListedTake(c.db, c.clip.take_id); }, "The clip's Take.")
      .def(
          "channels",
          [](PyClip& c) {
            return ChannelArray(LoadFrames(*c.db, c.clip.take_id, {c.clip.first, c.clip.end}));
          },
          "The clip's frames of Take.channels() (frames x channels, float32).")
      .def(
          "positions",
          [](PyClip& c) {
            return PositionArray(LoadFrames(*c.db, c.clip.take_id, {c.clip.first, c.clip.end}));
          },
          "The clip's global joint positions, metres (frames x joints x 3, float32).")
      .def(
          "export",
          [](PyClip& c, const std::filesystem::path& path, const std::optional<std::string>& format,
             double metres_per_unit) {
            const std::string f = ExportFormatOf(path.string(), format);
            ExportTake(LoadFrames(*c.db, c.clip.take_id, {c.clip.first, c.clip.end}), path.string(),
                       f, metres_per_unit);
          },
          py::arg("path"), py::arg("format") = py::none(), py::arg("metres_per_unit") = 1.0,
          "Writes the clip as its take's frames [first, end): BVH, glTF or CSV.")
      .def(
          "events",
          [](PyClip& c) {
            auto events = WithDatabase(*c.db, [&c](Library& library) {
              return ClipStore(library, "").EventsOf(c.clip.take_id, c.clip.first, c.clip.end);
            });
            py::list out;
            for (const Event& e : events) out.append(ToPython(EventJson(e)));
            return out;
          },
          "The take's events inside the clip, as dicts (`mogra events --json`).")
      .def(
          "relations",
          [](PyClip& c) {
            auto relations = WithDatabase(*c.db, [&c](Library& library) {
              return ClipStore(library, "").RelationsOf(c.clip.id);
            });
            py::list out;
            for (const Relation& r : relations) out.append(ToPython(RelationJson(r)));
            return out;
          },
          "Relations with other clips (pass->catch, …) as dicts: their dt in seconds and the "
          "partner pose (B in A's root frame: metres, radians).")
      .def("__len__", [](const PyClip& c) { return c.clip.frames(); })
      .def("__repr__", [](const PyClip& c) {
        return "<mogra.Clip clip:" + std::to_string(c.clip.id) + " '" + c.clip.symbol +
               "' take:" + std::to_string(c.clip.take_id) + " [" + std::to_string(c.clip.first) +
               ", " + std::to_string(c.clip.end) + ") " + c.clip.status + ">";
      });

  database.def(
      "clips",
      [](PyDatabase& d, std::optional<std::string> symbol, std::optional<std::string> status,
         const py::object& take, std::optional<std::string> event,
         std::optional<std::string> related, std::optional<std::string> performer,
         std::optional<uint32_t> min_frames, std::optional<uint32_t> max_frames) {
        ClipQuery query;
        query.symbol = std::move(symbol);
        query.status = std::move(status);
        if (!take.is_none()) query.take_id = TakeRef(take);
        query.has_event = std::move(event);
        query.related = std::move(related);
        query.performer = std::move(performer);
        query.min_frames = min_frames;
        query.max_frames = max_frames;
        return Wrap(d.db, WithDatabase(*d.db, [&](Library& library) {
                      return ClipStore(library, d.db->who, d.db->track).Find(query);
                    }));
      },
      py::kw_only(), py::arg("symbol") = py::none(), py::arg("status") = py::none(),
      py::arg("take") = py::none(), py::arg("event") = py::none(), py::arg("related") = py::none(),
      py::arg("performer") = py::none(), py::arg("min_frames") = py::none(),
      py::arg("max_frames") = py::none(),
      "Clips matching every filter given, as `mogra query` (same filters, same order): "
      "symbol, status ('proposed'/'confirmed'), take (take:N or N), event (clips holding an "
      "event of this kind), related (clips in a relation of this kind), performer, and a "
      "frame-count range.");
  database.def(
      "clip",
      [](PyDatabase& d, const py::object& ref) {
        const int64_t id = ClipRef(ref);
        return PyClip{d.db, WithDatabase(*d.db, [&](Library& library) {
                        return ClipStore(library, d.db->who, d.db->track).Get(id);
                      })};
      },
      py::arg("ref"), "The clip clip:N (or N). Raises NotFoundError.");
  database.def(
      "add_clip",
      [](PyDatabase& d, const py::object& take, uint32_t first, uint32_t end, std::string symbol,
         bool confirm) {
        NewClip clip;
        clip.take_id = TakeRef(take);
        clip.first = first;
        clip.end = end;
        clip.symbol = std::move(symbol);
        if (confirm) clip.status = kConfirmed;
        clip.origin = d.db->who;
        return PyClip{d.db, WithDatabase(*d.db, [&](Library& library) {
                        return ClipStore(library, d.db->who, d.db->track).Add(clip);
                      })};
      },
      py::arg("take"), py::arg("first"), py::arg("end"), py::arg("symbol"), py::kw_only(),
      py::arg("confirm") = false,
      "Adds a clip of frames [first, end) of a take (`mogra clips add`), one logged batch.");
  database.def(
      "label",
      [](PyDatabase& d, const py::object& clip, const std::string& symbol, bool confirm,
         std::optional<int64_t> version) {
        const int64_t id = ClipRef(clip);
        if (!version && py::hasattr(clip, "row_version"))
          version = clip.attr("row_version").cast<int64_t>();
        return PyClip{
            d.db, WithDatabase(*d.db, [&](Library& library) {
              return ClipStore(library, d.db->who, d.db->track).Label(id, symbol, confirm, version);
            })};
      },
      py::arg("clip"), py::arg("symbol"), py::kw_only(), py::arg("confirm") = false,
      py::arg("version") = py::none(),
      "Sets a clip's symbol (and confirms it with confirm=True), as `mogra label`. A Clip "
      "carries its row_version: if the clip changed since, ConflictError.");
  database.def(
      "confirm",
      [](PyDatabase& d, const py::object& clips, std::optional<int64_t> version) {
        const std::vector<ClipAtVersion> asked = ClipsAtVersions(clips, version);
        auto result = WithDatabase(*d.db, [&](Library& library) {
          return ClipStore(library, d.db->who, d.db->track).Confirm(asked);
        });
        py::dict out;
        out["clips"] = Wrap(d.db, std::move(result.clips));
        out["newly_confirmed"] = result.newly_confirmed;
        return out;
      },
      py::arg("clips"), py::kw_only(), py::arg("version") = py::none(),
      "Confirms one clip or a list of clips in one batch, all or none (`mogra confirm`). "
      "Returns {'clips': [...], 'newly_confirmed': n}.");
  database.def(
      "confirm_above",
      [](PyDatabase& d, double confidence) {
        auto result = WithDatabase(*d.db, [&](Library& library) {
          return ClipStore(library, d.db->who, d.db->track).ConfirmAbove(confidence);
        });
        return result.newly_confirmed;
      },
      py::arg("confidence"),
      "Confirms every proposal at or above this confidence (`mogra confirm --above`).");
  database.def(
      "propagate",
      [](PyDatabase& d, uint32_t k, const std::string& reference) {
        if (k < 1) Raise(MakeError(ErrorCode::kInvalidInput, "k: expected at least 1, found 0"));
        if (reference != "facing" && reference != "capture-z") {
          Raise(MakeError(ErrorCode::kInvalidInput,
                          "reference: expected facing or capture-z, found '" + reference + "'"));
        }
        LabelPropagationOptions options;
        options.loop.k = k;
        options.features.reference =
            reference == "capture-z" ? DirectionReference::kCaptureZ : DirectionReference::kFacing;
        PropagationReport report = WithDatabase(*d.db, [&](Library& library) {
          ClipStore store(library, d.db->who, d.db->track);
          return PropagateLabels(store, options);
        });
        py::dict out;
        out["clips"] = report.clips;
        out["confirmed"] = report.confirmed;
        out["changed"] = report.changed;
        out["relabelled"] = report.relabelled;
        std::vector<std::string> changed;
        for (int64_t id : report.changed_clips) changed.push_back(RecordRef("clip", id));
        out["changed_clips"] = changed;
        return out;
      },
      py::kw_only(), py::arg("k") = 5, py::arg("reference") = "facing",
      "kNN label propagation from the confirmed clips to the proposed ones (`mogra label "
      "--propagate`): one logged batch; returns clips, confirmed, changed, relabelled and the "
      "changed clips. The GIL is released.");
  database.def(
      "undo",
      [](PyDatabase& d, bool anyone) {
        auto report = WithDatabase(*d.db, [&](Library& library) {
          return UndoLastBatch(library, d.db->who, anyone ? UndoScope::kAnyone : UndoScope::kOwn);
        });
        py::dict out;
        out["undone_batch"] = report.undone_batch;
        out["command"] = report.command;
        out["who"] = report.who;
        out["at"] = report.at;
        out["rows"] = report.rows;
        return out;
      },
      py::kw_only(), py::arg("anyone") = false,
      "Reverts this author's latest edit (anyone's with anyone=True), as `mogra undo`.");
}

}  // namespace mogra::python
