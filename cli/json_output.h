// JSON forms of catalog records, shared by every command that takes --json.
#pragma once

#include <nlohmann/json.hpp>

#include "core/skeleton.h"
#include "db/library.h"

namespace mogra::cli {

nlohmann::json SkeletonJointsToJson(const Skeleton& skeleton);

}  // namespace mogra::cli
