// Skeleton ↔ JSON, the form stored in the catalog and in each take's EXR header.
//
// {"joints":[{"name":"Hips","parent":-1,"offset":[x,y,z],"channels":["Xposition",…]},…],
//  "end_sites":[{"parent":5,"offset":[x,y,z]},…]}   — offsets in metres.
#pragma once

#include <string>

#include "core/result.h"
#include "core/skeleton.h"

namespace mogra {

std::string SkeletonToJson(const Skeleton& skeleton);
Result<Skeleton> SkeletonFromJson(const std::string& json);

}  // namespace mogra
