// Catalog schema and its migrations.
//
// The schema version lives in the `schema_version` table. Migrations are numbered from 1 and
// applied in order, each in its own transaction, so an interrupted upgrade leaves the catalog at
// the last complete version. A catalog newer than this build is refused, never downgraded.
#pragma once

#include "core/result.h"
#include "db/sqlite.h"

namespace mogra {

// The version this build creates and expects.
int LatestSchemaVersion();

// 0 for an empty catalog.
Result<int> ReadSchemaVersion(sql::Connection& connection);

// Applies migrations up to `target` (default: the latest).
Status Migrate(sql::Connection& connection, int target = -1);

}  // namespace mogra
