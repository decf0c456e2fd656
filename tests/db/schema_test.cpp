// Catalog migrations: an old catalog upgrades with its data, a newer one is refused.
#include <gtest/gtest.h>

#include "db/library.h"
#include "db/schema.h"
#include "db/sqlite.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

std::string CatalogAtVersion(const test::TempDir& dir, int version) {
  const std::string db = (dir / "old.mogra").string();
  std::filesystem::create_directories(db + "/takes");
  auto connection = sql::Connection::Open(db + "/catalog.sqlite", true);
  EXPECT_TRUE(connection.ok());
  EXPECT_TRUE(Migrate(*connection, version).ok());
  return db;
}

// A skeleton and a 120-frame take, in the columns every version has.
constexpr const char* kOldTake =
    "INSERT INTO skeletons (id, hash, root_name, joint_count, channel_count, definition) "
    "VALUES (1, 'h', 'Hips', 1, 6, '{}');"
    "INSERT INTO takes (name, source_path, sha256, source_bytes, skeleton_id, frames, frame_time, "
    "unit, "
    "unit_scale, unit_method, data_sha256, exr_bytes) "
    "VALUES ('old', '/x.bvh', 's', 10, 1, 120, 0.01, 'cm', 0.01, 'test', 'd', 0)";

int64_t Count(sql::Connection& connection, const std::string& query) {
  auto statement = connection.Prepare(query);
  EXPECT_TRUE(statement.ok()) << query;
  EXPECT_TRUE(statement->Step().ok());
  return statement->Int(0);
}

TEST(Schema, FreshCatalogIsAtTheLatestVersion) {
  test::TempDir dir;
  auto library = Library::Create((dir / "a.mogra").string());
  ASSERT_TRUE(library.ok()) << library.error().message;
  auto version = ReadSchemaVersion(library->connection());
  ASSERT_TRUE(version.ok());
  EXPECT_EQ(*version, LatestSchemaVersion());
  EXPECT_GE(LatestSchemaVersion(), 3);
  EXPECT_EQ(Count(library->connection(), "SELECT count(*) FROM schema_version"),
            LatestSchemaVersion());
}

TEST(Schema, VersionOneCatalogMigratesKeepingItsRows) {
  test::TempDir dir;
  const std::string db = CatalogAtVersion(dir, 1);
  {
    auto connection = sql::Connection::Open(db + "/catalog.sqlite", false);
    ASSERT_TRUE(connection.ok());
    EXPECT_EQ(*ReadSchemaVersion(*connection), 1);
    ASSERT_TRUE(connection->Exec(kOldTake).ok());
    // Version 1 has no clips table yet.
    EXPECT_FALSE(connection->Exec("SELECT * FROM clips").ok());
  }
  auto library = Library::Open(db);
  ASSERT_TRUE(library.ok()) << library.error().message;
  EXPECT_EQ(*ReadSchemaVersion(library->connection()), LatestSchemaVersion());
  auto takes = library->ListTakes();
  ASSERT_TRUE(takes.ok());
  ASSERT_EQ(takes->size(), 1u);
  EXPECT_EQ(takes->front().name, "old");
  EXPECT_EQ(takes->front().frames, 120u);

  // Migration 2's clips table and its range trigger, migration 3's revision counter.
  auto& connection = library->connection();
  const int64_t revision = *library->CatalogRevision();
  ASSERT_TRUE(connection
                  .Exec("INSERT INTO clips (take_id, first_frame, end_frame, symbol) VALUES (1, 0, "
                        "60, 'walk')")
                  .ok());
  EXPECT_EQ(*library->CatalogRevision(), revision + 1);
  const Status past_end = connection.Exec(
      "INSERT INTO clips (take_id, first_frame, end_frame, symbol) VALUES (1, 100, 121, 'walk')");
  ASSERT_FALSE(past_end.ok());
  EXPECT_NE(past_end.error().message.find("clip ends after the last frame"), std::string::npos);
  EXPECT_FALSE(connection
                   .Exec("INSERT INTO clips (take_id, first_frame, end_frame, symbol) VALUES (1, "
                         "10, 10, 'walk')")
                   .ok());
  EXPECT_FALSE(connection
                   .Exec("INSERT INTO clips (take_id, first_frame, end_frame, symbol, status) "
                         "VALUES (1, 0, 5, 'walk', 'maybe')")
                   .ok());
  // Foreign keys are enforced.
  EXPECT_FALSE(connection
                   .Exec("INSERT INTO clips (take_id, first_frame, end_frame, symbol) VALUES (99, "
                         "0, 5, 'walk')")
                   .ok());
  EXPECT_EQ(Count(connection, "SELECT count(*) FROM clips"), 1);
}

// Version 5 (relation frames, from main) and 6 (take_warnings, import --lenient) were written on
// two branches: catalogs at 4 and at 5 both reach the latest version with their rows and gain
// both.
TEST(Schema, VersionFourAndFiveCatalogsGainRelationFramesAndTakeWarnings) {
  for (int version : {4, 5}) {
    SCOPED_TRACE("from version " + std::to_string(version));
    test::TempDir dir;
    const std::string db = CatalogAtVersion(dir, version);
    {
      auto connection = sql::Connection::Open(db + "/catalog.sqlite", false);
      ASSERT_TRUE(connection.ok());
      ASSERT_TRUE(
          connection
              ->Exec(std::string(kOldTake) +
                     ";"
                     "INSERT INTO clips (id, take_id, first_frame, end_frame, symbol) VALUES (1, "
                     "1, 0, 60, 'walk');"
                     "INSERT INTO clips (id, take_id, first_frame, end_frame, symbol) VALUES (2, "
                     "1, 60, 120, 'run');"
                     "INSERT INTO relations (kind, clip_a, clip_b, dt, rel_x, rel_z, rel_heading) "
                     "VALUES ('pass', 1, 2, 0.5, 1, 2, 0)")
              .ok());
      EXPECT_FALSE(connection->Exec("SELECT * FROM take_warnings").ok());
      EXPECT_EQ(connection->Exec("SELECT frame_a FROM relations").ok(), version >= 5);
    }
    auto library = Library::Open(db);
    ASSERT_TRUE(library.ok()) << library.error().message;
    auto& connection = library->connection();
    EXPECT_EQ(*ReadSchemaVersion(connection), LatestSchemaVersion());
    EXPECT_EQ(Count(connection, "SELECT count(*) FROM schema_version"), LatestSchemaVersion());
    EXPECT_EQ(Count(connection, "SELECT count(*) FROM clips"), 2);
    // The v4 row keeps NULL frames; new rows can carry them.
    EXPECT_EQ(Count(connection,
                    "SELECT count(*) FROM relations WHERE frame_a IS NULL AND frame_b IS NULL"),
              1);
    ASSERT_TRUE(
        connection
            .Exec("INSERT INTO relations (kind, clip_a, clip_b, dt, rel_x, rel_z, rel_heading, "
                  "frame_a, frame_b) VALUES ('catch', 2, 1, 0.4, 0, 1, 0, 70, 30)")
            .ok());
    ASSERT_TRUE(connection
                    .Exec("INSERT INTO take_warnings (take_id, line, message) "
                          "VALUES (1, 9, 'x.bvh:9:1: trailing text ignored')")
                    .ok());
    EXPECT_EQ(Count(connection, "SELECT count(*) FROM take_warnings"), 1);
    // A warning goes with its take.
    ASSERT_TRUE(
        connection.Exec("DELETE FROM relations; DELETE FROM clips; DELETE FROM takes").ok());
    EXPECT_EQ(Count(connection, "SELECT count(*) FROM take_warnings"), 0);
  }
}

// Issue 20: every take before version 10 came from a BVH file; new takes say their format.
TEST(Schema, VersionNineCatalogsGainTheSourceFormat) {
  test::TempDir dir;
  const std::string db = CatalogAtVersion(dir, 9);
  {
    auto connection = sql::Connection::Open(db + "/catalog.sqlite", false);
    ASSERT_TRUE(connection.ok());
    ASSERT_TRUE(connection->Exec(kOldTake).ok());
    EXPECT_FALSE(connection->Exec("SELECT format FROM takes").ok());
  }
  auto library = Library::Open(db);
  ASSERT_TRUE(library.ok()) << library.error().message;
  auto takes = library->ListTakes();
  ASSERT_TRUE(takes.ok()) << takes.error().message;
  ASSERT_EQ(takes->size(), 1u);
  EXPECT_EQ(takes->front().format, "bvh");
  auto& connection = library->connection();
  EXPECT_FALSE(connection.Exec("UPDATE takes SET format = 'obj'").ok());  // CHECK constraint
  EXPECT_TRUE(connection.Exec("UPDATE takes SET format = 'fbx'").ok());
}

TEST(Schema, NewerCatalogIsRefused) {
  test::TempDir dir;
  const std::string db = CatalogAtVersion(dir, LatestSchemaVersion());
  {
    auto connection = sql::Connection::Open(db + "/catalog.sqlite", false);
    ASSERT_TRUE(connection->Exec("INSERT INTO schema_version (version) VALUES (999)").ok());
  }
  auto library = Library::Open(db);
  ASSERT_FALSE(library.ok());
  EXPECT_NE(library.error().message.find("schema version 999 is newer"), std::string::npos)
      << library.error().message;
}

TEST(Schema, MigratingTwiceIsANoOp) {
  test::TempDir dir;
  const std::string db = CatalogAtVersion(dir, LatestSchemaVersion());
  auto connection = sql::Connection::Open(db + "/catalog.sqlite", false);
  ASSERT_TRUE(Migrate(*connection).ok());
  EXPECT_EQ(Count(*connection, "SELECT count(*) FROM schema_version"), LatestSchemaVersion());
}

TEST(Schema, CatalogUsesWalAndForeignKeys) {
  test::TempDir dir;
  auto library = Library::Create((dir / "a.mogra").string());
  ASSERT_TRUE(library.ok());
  auto mode = library->connection().Prepare("PRAGMA journal_mode");
  ASSERT_TRUE(mode->Step().ok());
  EXPECT_EQ(mode->Text(0), "wal");
  EXPECT_EQ(Count(library->connection(), "PRAGMA foreign_keys"), 1);
}

}  // namespace
}  // namespace mogra
