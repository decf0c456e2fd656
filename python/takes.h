// What the take and clip bindings share: a take of one database, frame ranges, the arrays.
#pragma once

#include <optional>
#include <string>

#include "core/take.h"
#include "db/take_listing.h"
#include "python/bindings.h"

namespace mogra::python {

// A take as `mogra takes` lists it: the catalog row with its labelling status.
struct PyTake {
  DatabasePtr db;
  TakeListRow row;
  const TakeRecord& record() const { return row.take; }
};

// take:N as the listing has it (NotFoundError when there is none).
PyTake ListedTake(const DatabasePtr& db, int64_t take_id);

struct FrameRange {
  uint32_t first = 0, end = 0;
};
// [first, end) of `take` (None: 0 / its frame count); InvalidInputError outside the take.
FrameRange ResolveFrames(const TakeRecord& take, std::optional<uint32_t> first,
                         std::optional<uint32_t> end);
Take LoadFrames(DatabaseHandle& db, int64_t take_id, FrameRange range);
// Frames x channels; the motion's array is moved into numpy, not copied.
py::array_t<float> ChannelArray(Take&& take);
// Frames x joints x 3, metres (core/fk.h ComputeGlobalPoses), computed without the GIL.
py::array_t<float> PositionArray(const Take& take);
// "bvh", "gltf" or "csv" from `format` or the path's extension.
std::string ExportFormatOf(const std::string& path, const std::optional<std::string>& format);
void ExportTake(const Take& take, const std::string& path, const std::string& format,
                double metres_per_unit);

}  // namespace mogra::python
