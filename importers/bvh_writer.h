// BVH writer: a built Skeleton + Motion back to BVH text.
//
// The hierarchy, joint order and channel order are those of the skeleton, so a take imported
// from a file is written back with the same layout. `metres_per_unit` chooses the output unit:
// 1 writes metres; the take's recorded factor writes the file's original units.
#pragma once

#include <string>

#include "core/motion.h"
#include "core/result.h"
#include "core/skeleton.h"

namespace mogra {

std::string WriteBvh(const Skeleton& skeleton, const Motion& motion, double metres_per_unit = 1.0);

// WriteBvh, then an atomic write to `path` (temp file, fsync, rename).
Status WriteBvhFile(const std::string& path, const Skeleton& skeleton, const Motion& motion,
                    double metres_per_unit = 1.0);

}  // namespace mogra
