// mogra.Take and mogra.Skeleton: catalog fields, channels and global joint positions as numpy,
// frame ranges read without the rest of the take, and the exports of `mogra export`.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "core/fk.h"
#include "db/records_json.h"
#include "importers/bvh_writer.h"
#include "importers/csv_writer.h"
#include "importers/gltf_writer.h"
#include "python/bindings.h"
#include "python/takes.h"

namespace mogra::python {
namespace {

std::vector<std::string> JointNames(const Skeleton& skeleton) {
  std::vector<std::string> names;
  for (uint32_t j = 0; j < skeleton.joint_count(); ++j) names.push_back(skeleton.name(j));
  return names;
}

std::vector<std::string> ChannelNames(const Skeleton& skeleton) {
  std::vector<std::string> channels;
  for (uint32_t c = 0; c < skeleton.channel_count(); ++c)
    channels.push_back(skeleton.ChannelName(c));
  return channels;
}

}  // namespace

FrameRange ResolveFrames(const TakeRecord& take, std::optional<uint32_t> first,
                         std::optional<uint32_t> end) {
  FrameRange range{first.value_or(0), end.value_or(take.frames)};
  if (range.first >= range.end || range.end > take.frames) {
    Raise(MakeError(ErrorCode::kInvalidInput,
                    "frames [" + std::to_string(range.first) + ", " + std::to_string(range.end) +
                        ") are not a range of take:" + std::to_string(take.id) + " (" +
                        std::to_string(take.frames) +
                        " frames): expected 0 <= first < end <= " + std::to_string(take.frames)));
  }
  return range;
}

Take LoadFrames(DatabaseHandle& db, int64_t take_id, FrameRange range) {
  return WithDatabase(
      db, [&](Library& library) { return library.LoadTake(take_id, range.first, range.end); });
}

py::array_t<float> ChannelArray(Take&& take) {
  const auto frames = static_cast<py::ssize_t>(take.motion.frame_count());
  const auto channels = static_cast<py::ssize_t>(take.motion.channel_count());
  return OwnedArray(std::move(take.motion).ReleaseValues(), {frames, channels});
}

py::array_t<float> PositionArray(const Take& take) {
  const uint32_t frames = take.motion.frame_count();
  const uint32_t joints = take.skeleton.joint_count();
  std::vector<float> values(static_cast<size_t>(frames) * joints * 3);
  {
    py::gil_scoped_release release;
    std::span<glm::vec3> positions(reinterpret_cast<glm::vec3*>(values.data()),
                                   static_cast<size_t>(frames) * joints);
    static_assert(sizeof(glm::vec3) == 3 * sizeof(float));
    ComputeGlobalPoses(take.skeleton, take.motion, 0, frames, positions, {});
  }
  return OwnedArray(std::move(values),
                    {static_cast<py::ssize_t>(frames), static_cast<py::ssize_t>(joints), 3});
}

void ExportTake(const Take& take, const std::string& path, const std::string& format,
                double metres_per_unit) {
  Status written;
  {
    py::gil_scoped_release release;
    if (format == "bvh") {
      written = WriteBvhFile(path, take.skeleton, take.motion, metres_per_unit);
    } else if (format == "gltf") {
      written = WriteGltfFile(path, take.skeleton, take.motion, GltfOptions{take.name});
    } else if (format == "csv") {
      written = WritePositionsCsvFile(path, take.skeleton, take.motion);
    } else {
      written = MakeError(ErrorCode::kInvalidInput,
                          "format: expected bvh, gltf or csv, found '" + format + "'");
    }
  }
  Check(written);
}

std::string ExportFormatOf(const std::string& path, const std::optional<std::string>& format) {
  if (format) return *format;
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  if (ext == "bvh") return "bvh";
  if (ext == "glb" || ext == "gltf") return "gltf";
  if (ext == "csv") return "csv";
  Raise(MakeError(ErrorCode::kInvalidInput,
                  "format: give format= (bvh, gltf or csv) or a path ending in .bvh, .glb, "
                  ".gltf or .csv, found '" +
                      path + "'"));
}

void BindTakes(py::module_& m, DatabaseClass& database) {
  py::class_<Skeleton>(m, "Skeleton",
                       "A take's skeleton: joints in parent-first order, offsets in metres.")
      .def_property_readonly("joint_count", &Skeleton::joint_count)
      .def_property_readonly("channel_count", &Skeleton::channel_count)
      .def_property_readonly("names", &JointNames, "Joint names, index = joint.")
      .def_property_readonly(
          "parents",
          [](const Skeleton& s) {
            std::vector<int32_t> parents(s.parents().begin(), s.parents().end());
            return py::array_t<int32_t>(static_cast<py::ssize_t>(parents.size()), parents.data());
          },
          "Parent of each joint (int32, -1 for the root).")
      .def_property_readonly(
          "offsets",
          [](const Skeleton& s) {
            std::vector<float> values;
            for (uint32_t j = 0; j < s.joint_count(); ++j) {
              values.insert(values.end(), {s.offset(j).x, s.offset(j).y, s.offset(j).z});
            }
            return OwnedArray(std::move(values), {static_cast<py::ssize_t>(s.joint_count()), 3});
          },
          "Offset of each joint from its parent, metres (joints x 3, float32).")
      .def_property_readonly(
          "channels", &ChannelNames,
          "The channel layout, one name per column of Take.channels(): 'Hips.Xposition', …")
      .def_property_readonly(
          "channel_joints",
          [](const Skeleton& s) {
            std::vector<int32_t> joints;
            for (uint32_t c = 0; c < s.channel_count(); ++c)
              joints.push_back(static_cast<int32_t>(s.ChannelJoint(c)));
            return py::array_t<int32_t>(static_cast<py::ssize_t>(joints.size()), joints.data());
          },
          "The joint of each channel column (int32).")
      .def("index", &Skeleton::FindJoint, py::arg("name"),
           "Index of the joint with this exact name, or -1.")
      .def("__repr__", [](const Skeleton& s) {
        return "<mogra.Skeleton " + std::to_string(s.joint_count()) + " joints, " +
               std::to_string(s.channel_count()) + " channels, root '" +
               (s.joint_count() ? s.name(0) : std::string()) + "'>";
      });

  py::class_<PyTake>(m, "Take",
                     "A take of the catalog. Its motion is read on demand: channels() and "
                     "positions() read only the frames asked for.")
      .def_property_readonly("id", [](const PyTake& t) { return t.record().id; })
      .def_property_readonly("ref",
                             [](const PyTake& t) { return RecordRef("take", t.record().id); })
      .def_property_readonly("name", [](const PyTake& t) { return t.record().name; })
      .def_property_readonly("frames", [](const PyTake& t) { return t.record().frames; })
      .def_property_readonly(
          "frame_time", [](const PyTake& t) { return t.record().frame_time; }, "Seconds per frame.")
      .def_property_readonly("fps",
                             [](const PyTake& t) { return RoundedFps(t.record().frame_time); })
      .def_property_readonly("performer", [](const PyTake& t) { return t.record().performer; })
      .def_property_readonly("session", [](const PyTake& t) { return t.record().session; })
      .def_property_readonly("source_path", [](const PyTake& t) { return t.record().source_path; })
      .def_property_readonly("joint_count", [](const PyTake& t) { return t.record().joint_count; })
      .def_property_readonly("channel_count",
                             [](const PyTake& t) { return t.record().channel_count; })
      .def_property_readonly(
          "skeleton",
          [](PyTake& t) {
            const int64_t id = t.record().skeleton_id;
            return WithDatabase(*t.db, [id](Library& library) { return library.LoadSkeleton(id); });
          },
          "The take's Skeleton (metres).")
      .def_property_readonly(
          "status", [](const PyTake& t) { return TakeStatusName(t.row.status); },
          "'unlabelled' (no clip), 'proposed' (a clip to review) or "
          "'confirmed' (every clip confirmed).")
      .def_property_readonly("clip_count", [](const PyTake& t) { return t.row.clips; })
      .def_property_readonly("confirmed_clip_count",
                             [](const PyTake& t) { return t.row.confirmed; })
      .def_property_readonly("date", [](const PyTake& t) { return t.record().date; })
      .def(
          "to_dict", [](const PyTake& t) { return ToPython(TakeListRowJson(t.row)); },
          "The row in the words of `mogra takes --json` (docs/json.md).")
      .def(
          "channels",
          [](PyTake& t, std::optional<uint32_t> first, std::optional<uint32_t> end) {
            return ChannelArray(
                LoadFrames(*t.db, t.record().id, ResolveFrames(t.record(), first, end)));
          },
          py::arg("first") = py::none(), py::arg("end") = py::none(),
          "Channel values of frames [first, end) as float32 (frames x channels), in the "
          "skeleton's column order: positions in metres, rotations in degrees (the BVH's Euler "
          "angles). The array is the caller's own copy; it does not alias the database.")
      .def(
          "positions",
          [](PyTake& t, std::optional<uint32_t> first, std::optional<uint32_t> end) {
            return PositionArray(
                LoadFrames(*t.db, t.record().id, ResolveFrames(t.record(), first, end)));
          },
          py::arg("first") = py::none(), py::arg("end") = py::none(),
          "Global joint positions of frames [first, end) in metres (frames x joints x 3, "
          "float32), Y up, as `mogra export --format csv`.")
      .def(
          "export",
          [](PyTake& t, const std::filesystem::path& path, const std::optional<std::string>& format,
             std::optional<uint32_t> first, std::optional<uint32_t> end, double metres_per_unit) {
            const std::string f = ExportFormatOf(path.string(), format);
            ExportTake(LoadFrames(*t.db, t.record().id, ResolveFrames(t.record(), first, end)),
                       path.string(), f, metres_per_unit);
          },
          py::arg("path"), py::arg("format") = py::none(), py::arg("first") = py::none(),
          py::arg("end") = py::none(), py::arg("metres_per_unit") = 1.0,
          "Writes frames [first, end) as BVH, glTF (.glb/.gltf) or CSV of global joint "
          "positions, as `mogra export` (format from the extension unless given).")
      .def("__len__", [](const PyTake& t) { return t.record().frames; })
      .def("__repr__", [](const PyTake& t) {
        return "<mogra.Take take:" + std::to_string(t.record().id) + " '" + t.record().name + "' " +
               std::to_string(t.record().frames) + " frames>";
      });

  database.def(
      "takes",
      [](PyDatabase& d, const std::string& search, std::optional<std::string> session,
         std::optional<std::string> performer, const std::string& status, const std::string& sort) {
        TakeListQuery query;
        query.search = search;
        query.session = std::move(session);
        query.performer = std::move(performer);
        query.status = Unwrap(ParseTakeStatusFilter(status));
        if (query.status.invalid) {
          Raise(MakeError(ErrorCode::kInvalidInput,
                          "status: 'invalid' needs a grammar; use mogra takes --status invalid "
                          "or Grammar.validate on the takes' clips"));
        }
        auto order = ParseTakeOrder(sort);
        if (!order) {
          Raise(MakeError(ErrorCode::kInvalidInput,
                          "sort: expected id, name, session, frames or date (-KEY: descending), "
                          "found '" +
                              sort + "'"));
        }
        query.order = *order;
        TakeListPage page = WithDatabase(
            *d.db, [&](Library& library) { return ListTakePage(library, query, nullptr); });
        std::vector<PyTake> out;
        out.reserve(page.rows.size());
        for (TakeListRow& row : page.rows) out.push_back({d.db, std::move(row)});
        return out;
      },
      py::kw_only(), py::arg("search") = "", py::arg("session") = py::none(),
      py::arg("performer") = py::none(), py::arg("status") = "", py::arg("sort") = "id",
      "The takes as `mogra takes` lists them, with its filters: search (words in the name, "
      "source path, session or performer, or take:N), session and performer ('' for none), "
      "status ('unlabelled', 'proposed', 'confirmed', 'todo', comma-separated), sort (id, "
      "name, session, frames, date; -KEY descending).");
  database.def(
      "take", [](PyDatabase& d, const py::object& ref) { return ListedTake(d.db, TakeRef(ref)); },
      py::arg("ref"), "The take take:N (or N). Raises NotFoundError.");
}

PyTake ListedTake(const DatabasePtr& db, int64_t take_id) {
  TakeListQuery query;
  query.search = "take:" + std::to_string(take_id);
  TakeListPage page = WithDatabase(*db, [&](Library& library) -> Result<TakeListPage> {
    if (auto record = library.GetTake(take_id); !record) return record.error();
    return ListTakePage(library, query, nullptr);
  });
  if (page.rows.size() != 1 || page.rows[0].take.id != take_id)
    Raise(MakeError(ErrorCode::kNotFound, "no take take:" + std::to_string(take_id)));
  return {db, std::move(page.rows[0])};
}

}  // namespace mogra::python
