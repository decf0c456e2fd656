// CSV export: global joint positions per frame, for spreadsheets, plotting and other tools.
//
// Header: `frame,time,<Joint>.x,<Joint>.y,<Joint>.z,…` for every joint in skeleton order, then
// one row per frame. Time is frame × frame_time in seconds; positions are global, in metres,
// Y up, from mogra::ComputeGlobalPoses. Numbers are the shortest text that reads back to the
// same float/double (std::to_chars). Header fields containing a comma, a quote or a line break
// are quoted as RFC 4180 says; rows end with "\n".
#pragma once

#include <string>

#include "core/motion.h"
#include "core/result.h"
#include "core/skeleton.h"

namespace mogra {

// `motion` must match `skeleton` (same channel count).
std::string WritePositionsCsv(const Skeleton& skeleton, const Motion& motion);

// WritePositionsCsv, then an atomic write to `path` (temp file, fsync, rename).
Status WritePositionsCsvFile(const std::string& path, const Skeleton& skeleton,
                             const Motion& motion);

}  // namespace mogra
