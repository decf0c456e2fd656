// JSON forms the CLI adds to the catalog rows' (db/records_json.h).
#pragma once

#include <nlohmann/json.hpp>

#include "core/skeleton.h"
#include "db/library.h"

namespace mogra::cli {

nlohmann::json SkeletonJointsToJson(const Skeleton& skeleton);

}  // namespace mogra::cli
