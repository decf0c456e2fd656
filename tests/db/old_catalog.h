// Catalogs as an older mogra left them, for the migration tests: a library directory whose
// catalog is at a given schema version, and the rows one skeleton and one take need there.
#pragma once

#include <filesystem>
#include <string>

#include "core/result.h"
#include "db/schema.h"
#include "db/sqlite.h"

namespace mogra::test {

// Creates the library directory `db` (with its takes/) and a catalog at schema `version`,
// returned open; close it before Library::Open migrates it the rest of the way.
inline Result<sql::Connection> CreateCatalogAtVersion(const std::string& db, int version) {
  std::filesystem::create_directories(db + "/takes");
  auto connection = sql::Connection::Open(db + "/catalog.sqlite", true);
  if (!connection) return connection.error();
  if (Status migrated = Migrate(*connection, version); !migrated) return migrated.error();
  return connection;
}

// Skeleton 1 and take 1 ('old', 120 frames), in the columns every version since 1 has.
inline constexpr const char* kOneTakeSql =
    "INSERT INTO skeletons (id, hash, root_name, joint_count, channel_count, definition) "
    "VALUES (1, 'h', 'Hips', 1, 6, '{}');"
    "INSERT INTO takes (name, source_path, sha256, source_bytes, skeleton_id, frames, "
    "frame_time, unit, unit_scale, unit_method, data_sha256, exr_bytes) "
    "VALUES ('old', '/x.bvh', 's', 10, 1, 120, 0.01, 'cm', 0.01, 'test', 'd', 0);";

}  // namespace mogra::test
