#include "db/schema.h"

#include <string>
#include <vector>

namespace mogra {
namespace {

// Timestamps are ISO 8601 UTC with milliseconds.
#define MOGRA_NOW "strftime('%Y-%m-%dT%H:%M:%fZ','now')"

// Each entry upgrades version N to N+1. Never edit a shipped entry: add a new one.
const std::vector<const char*>& Migrations() {
  static const std::vector<const char*> kMigrations = {
      // 1: skeletons and takes.
      R"sql(
      CREATE TABLE skeletons (
        id            INTEGER PRIMARY KEY,
        hash          TEXT NOT NULL UNIQUE,      -- SHA-256 of `definition`
        root_name     TEXT NOT NULL,
        joint_count   INTEGER NOT NULL CHECK (joint_count > 0),
        channel_count INTEGER NOT NULL CHECK (channel_count > 0),
        definition    TEXT NOT NULL,             -- JSON, offsets in metres
        created_at    TEXT NOT NULL DEFAULT ()sql" MOGRA_NOW R"sql()
      );
      CREATE TABLE takes (
        id            INTEGER PRIMARY KEY AUTOINCREMENT,
        name          TEXT NOT NULL,
        source_path   TEXT NOT NULL,
        source_root   INTEGER NOT NULL DEFAULT 0,  -- which ROOT of a multi-root file
        sha256        TEXT NOT NULL,               -- of the source file's bytes
        source_bytes  INTEGER NOT NULL,
        skeleton_id   INTEGER NOT NULL REFERENCES skeletons(id),
        frames        INTEGER NOT NULL CHECK (frames > 0),
        frame_time    REAL NOT NULL CHECK (frame_time > 0),
        unit          TEXT NOT NULL,
        unit_scale    REAL NOT NULL CHECK (unit_scale > 0),  -- metres per file unit
        unit_method   TEXT NOT NULL,               -- how the unit was decided
        performer     TEXT,
        session       TEXT,
        data_sha256   TEXT NOT NULL,               -- of the stored float channels
        exr_bytes     INTEGER NOT NULL,
        imported_at   TEXT NOT NULL DEFAULT ()sql" MOGRA_NOW R"sql(),
        UNIQUE (sha256, source_root)
      );
      CREATE INDEX takes_by_name ON takes(name);
      CREATE INDEX takes_by_session ON takes(session, performer);
      )sql",

      // 2: clips, the unit of labelling. Frames are [first_frame, end_frame) of the take.
      R"sql(
      CREATE TABLE clips (
        id            INTEGER PRIMARY KEY AUTOINCREMENT,
        take_id       INTEGER NOT NULL REFERENCES takes(id) ON DELETE CASCADE,
        first_frame   INTEGER NOT NULL CHECK (first_frame >= 0),
        end_frame     INTEGER NOT NULL,
        symbol        TEXT NOT NULL CHECK (length(symbol) > 0),
        status        TEXT NOT NULL DEFAULT 'proposed' CHECK (status IN ('proposed', 'confirmed')),
        confidence    REAL CHECK (confidence IS NULL OR (confidence >= 0 AND confidence <= 1)),
        performer     TEXT,
        tags          TEXT NOT NULL DEFAULT '[]',  -- JSON array of strings
        origin        TEXT,                        -- segmenter or person that made it
        row_version   INTEGER NOT NULL DEFAULT 1,  -- optimistic concurrency
        created_at    TEXT NOT NULL DEFAULT ()sql" MOGRA_NOW R"sql(),
        updated_at    TEXT NOT NULL DEFAULT ()sql" MOGRA_NOW R"sql(),
        CHECK (end_frame > first_frame)
      );
      CREATE INDEX clips_by_take ON clips(take_id, first_frame);
      CREATE INDEX clips_by_symbol ON clips(symbol, status);
      CREATE TRIGGER clips_within_take_insert BEFORE INSERT ON clips
        WHEN NEW.end_frame > (SELECT frames FROM takes WHERE id = NEW.take_id)
        BEGIN SELECT RAISE(ABORT, 'clip ends after the last frame of its take'); END;
      CREATE TRIGGER clips_within_take_update BEFORE UPDATE OF end_frame, take_id ON clips
        WHEN NEW.end_frame > (SELECT frames FROM takes WHERE id = NEW.take_id)
        BEGIN SELECT RAISE(ABORT, 'clip ends after the last frame of its take'); END;
      )sql",

      // 3: a catalog revision that every change of takes or clips bumps, so that derived data
      // (the transition index) can tell whether it is stale.
      R"sql(
      CREATE TABLE catalog_state (
        key   TEXT PRIMARY KEY,
        value INTEGER NOT NULL
      );
      INSERT INTO catalog_state VALUES ('revision', 0);
      CREATE TRIGGER takes_revision_insert AFTER INSERT ON takes
        BEGIN UPDATE catalog_state SET value = value + 1 WHERE key = 'revision'; END;
      CREATE TRIGGER takes_revision_delete AFTER DELETE ON takes
        BEGIN UPDATE catalog_state SET value = value + 1 WHERE key = 'revision'; END;
      CREATE TRIGGER clips_revision_insert AFTER INSERT ON clips
        BEGIN UPDATE catalog_state SET value = value + 1 WHERE key = 'revision'; END;
      CREATE TRIGGER clips_revision_update AFTER UPDATE ON clips
        BEGIN UPDATE catalog_state SET value = value + 1 WHERE key = 'revision'; END;
      CREATE TRIGGER clips_revision_delete AFTER DELETE ON clips
        BEGIN UPDATE catalog_state SET value = value + 1 WHERE key = 'revision'; END;
      )sql",

      // 4: keyframe events, reciprocal relations, and the append-only annotation log.
      // Events belong to a take frame, so they survive clip splits, merges and trims; a clip's
      // events are those inside its range.
      R"sql(
      CREATE TABLE events (
        id            INTEGER PRIMARY KEY AUTOINCREMENT,
        take_id       INTEGER NOT NULL REFERENCES takes(id) ON DELETE CASCADE,
        frame         INTEGER NOT NULL CHECK (frame >= 0),
        kind          TEXT NOT NULL CHECK (length(kind) > 0),
        origin        TEXT,
        row_version   INTEGER NOT NULL DEFAULT 1,
        created_at    TEXT NOT NULL DEFAULT ()sql" MOGRA_NOW R"sql()
      );
      CREATE INDEX events_by_take ON events(take_id, frame);
      CREATE INDEX events_by_kind ON events(kind);
      CREATE TRIGGER events_within_take BEFORE INSERT ON events
        WHEN NEW.frame >= (SELECT frames FROM takes WHERE id = NEW.take_id)
        BEGIN SELECT RAISE(ABORT, 'event frame is past the last frame of its take'); END;

      -- B relative to A: dt = t(B's event) - t(A's event) in seconds; (rel_x, rel_z, rel_heading)
      -- is B's root position (metres) and facing (radians) in A's root frame at A's event.
      CREATE TABLE relations (
        id            INTEGER PRIMARY KEY AUTOINCREMENT,
        kind          TEXT NOT NULL CHECK (length(kind) > 0),
        clip_a        INTEGER NOT NULL REFERENCES clips(id) ON DELETE CASCADE,
        clip_b        INTEGER NOT NULL REFERENCES clips(id) ON DELETE CASCADE,
        event_a       INTEGER REFERENCES events(id) ON DELETE SET NULL,
        event_b       INTEGER REFERENCES events(id) ON DELETE SET NULL,
        dt            REAL NOT NULL,
        rel_x         REAL NOT NULL,
        rel_z         REAL NOT NULL,
        rel_heading   REAL NOT NULL,
        row_version   INTEGER NOT NULL DEFAULT 1,
        created_at    TEXT NOT NULL DEFAULT ()sql" MOGRA_NOW R"sql(),
        CHECK (clip_a != clip_b)
      );
      CREATE INDEX relations_by_clip_a ON relations(clip_a);
      CREATE INDEX relations_by_clip_b ON relations(clip_b);

      -- One command of a labeller is one batch; `mogra undo` appends a batch that reverts one.
      CREATE TABLE annotation_batches (
        id            INTEGER PRIMARY KEY AUTOINCREMENT,
        at            TEXT NOT NULL DEFAULT ()sql" MOGRA_NOW R"sql(),
        who           TEXT NOT NULL,
        command       TEXT NOT NULL,
        reverts       INTEGER REFERENCES annotation_batches(id)
      );
      CREATE TABLE annotation_log (
        id            INTEGER PRIMARY KEY AUTOINCREMENT,
        batch         INTEGER NOT NULL REFERENCES annotation_batches(id),
        entity        TEXT NOT NULL CHECK (entity IN ('clip', 'event', 'relation')),
        entity_id     INTEGER NOT NULL,
        action        TEXT NOT NULL CHECK (action IN ('insert', 'update', 'delete')),
        old_value     TEXT,   -- the row as JSON before (NULL for insert)
        new_value     TEXT    -- the row as JSON after (NULL for delete)
      );
      CREATE INDEX annotation_log_by_batch ON annotation_log(batch);
      CREATE INDEX annotation_log_by_entity ON annotation_log(entity, entity_id);
      CREATE TRIGGER annotation_log_append_only_update BEFORE UPDATE ON annotation_log
        BEGIN SELECT RAISE(ABORT, 'annotation_log is append-only'); END;
      CREATE TRIGGER annotation_log_append_only_delete BEFORE DELETE ON annotation_log
        BEGIN SELECT RAISE(ABORT, 'annotation_log is append-only'); END;
      CREATE TRIGGER annotation_batches_append_only_update BEFORE UPDATE ON annotation_batches
        BEGIN SELECT RAISE(ABORT, 'annotation_batches is append-only'); END;
      CREATE TRIGGER annotation_batches_append_only_delete BEFORE DELETE ON annotation_batches
        BEGIN SELECT RAISE(ABORT, 'annotation_batches is append-only'); END;
      CREATE TRIGGER events_revision_insert AFTER INSERT ON events
        BEGIN UPDATE catalog_state SET value = value + 1 WHERE key = 'revision'; END;
      CREATE TRIGGER events_revision_delete AFTER DELETE ON events
        BEGIN UPDATE catalog_state SET value = value + 1 WHERE key = 'revision'; END;
      CREATE TRIGGER relations_revision_change AFTER INSERT ON relations
        BEGIN UPDATE catalog_state SET value = value + 1 WHERE key = 'revision'; END;
      CREATE TRIGGER relations_revision_delete AFTER DELETE ON relations
        BEGIN UPDATE catalog_state SET value = value + 1 WHERE key = 'revision'; END;
      )sql",

      // 5: the take frames a relation was measured at (A's and B's events), so that a label track
      // can carry it and re-apply it exactly even where no event marks the frame. Rows from
      // version 4 keep NULL: their frames are their events' (rewriting them here would bypass
      // the annotation log).
      R"sql(
      ALTER TABLE relations ADD COLUMN frame_a INTEGER CHECK (frame_a IS NULL OR frame_a >= 0);
      ALTER TABLE relations ADD COLUMN frame_b INTEGER CHECK (frame_b IS NULL OR frame_b >= 0);
      CREATE INDEX events_by_take_kind ON events(take_id, kind, frame);
      )sql",

      // 6: what `mogra import --lenient` accepted in a take's source file (frame-count mismatch,
      // trailing text), one row per warning, kept with the take.
      R"sql(
      CREATE TABLE take_warnings (
        id            INTEGER PRIMARY KEY AUTOINCREMENT,
        take_id       INTEGER NOT NULL REFERENCES takes(id) ON DELETE CASCADE,
        line          INTEGER NOT NULL CHECK (line >= 0),  -- of the source file
        message       TEXT NOT NULL                        -- "file:line:column: …"
      );
      CREATE INDEX take_warnings_by_take ON take_warnings(take_id);
      )sql",

      // 7: the day a take was captured (ISO 8601 "YYYY-MM-DD"), set with the session's other
      // metadata (`mogra takes meta`); NULL until then. Clips are listed per take by status, so
      // the take browser's status counts read the clips_by_take index.
      R"sql(
      ALTER TABLE takes ADD COLUMN date TEXT CHECK (date IS NULL OR (length(date) = 10 AND
        date(date) IS date));
      CREATE INDEX takes_by_performer ON takes(performer, session);
      CREATE INDEX clips_by_take_status ON clips(take_id, status, first_frame);
      )sql",

      // 8: label tracks per annotator. A clip belongs to one track: NULL is the default track
      // (every clip before this version, and every command that names no track), a name is that
      // annotator's own track, so a second person labels the same takes without editing the
      // first person's clips. NULL rather than a name keeps the rows logged before this version
      // equal to the rows now (a missing column reads as null, db/annotation_log.h).
      R"sql(
      ALTER TABLE clips ADD COLUMN annotator TEXT CHECK (annotator IS NULL OR length(annotator) > 0);
      CREATE INDEX clips_by_annotator ON clips(annotator, take_id, first_frame);
      )sql",

      // 9: the take file's layout (db/take_store.h): 1 = one scanline per frame, what every take
      // before this version is; 2 = channel chunks. `mogra migrate` rewrites layout 1 files and
      // updates the column; `mogra check` compares it with the file's mogra.layout. A lossy take
      // (`import --precision`) records its FK error bound and the largest FK error measured on
      // the stored file, in metres; both NULL for a bit-exact take.
      R"sql(
      ALTER TABLE takes ADD COLUMN layout INTEGER NOT NULL DEFAULT 1 CHECK (layout IN (1, 2));
      ALTER TABLE takes ADD COLUMN precision_m REAL CHECK (precision_m IS NULL OR precision_m > 0);
      ALTER TABLE takes ADD COLUMN fk_error_m REAL CHECK (fk_error_m IS NULL OR fk_error_m >= 0);
      CREATE INDEX takes_by_layout ON takes(layout);
      )sql",

      // 10: the source file's format (issue 20): 'bvh', 'gltf', 'glb' or 'fbx'. Every take before
      // this version came from a BVH file, which is what the default says.
      R"sql(
      ALTER TABLE takes ADD COLUMN format TEXT NOT NULL DEFAULT 'bvh'
        CHECK (format IN ('bvh', 'gltf', 'glb', 'fbx'));
      )sql",

      // 11: the annotation log records a take's metadata (performer, session, date: `mogra takes
      // meta`), so that it can be undone and replayed like clips, events and relations. SQLite
      // cannot change a CHECK in place: the log is copied, row for row and id for id, into a
      // table whose CHECK admits 'take' (the append-only triggers are dropped for the copy and
      // created again; AUTOINCREMENT's counter moves with the rename). The index and trigger
      // statements repeat version 4's on purpose: a migration is frozen SQL, never shared text
      // that a later edit could change under a catalog it already upgraded.
      R"sql(
      DROP TRIGGER annotation_log_append_only_update;
      DROP TRIGGER annotation_log_append_only_delete;
      CREATE TABLE annotation_log_v11 (
        id            INTEGER PRIMARY KEY AUTOINCREMENT,
        batch         INTEGER NOT NULL REFERENCES annotation_batches(id),
        entity        TEXT NOT NULL CHECK (entity IN ('clip', 'event', 'relation', 'take')),
        entity_id     INTEGER NOT NULL,
        action        TEXT NOT NULL CHECK (action IN ('insert', 'update', 'delete')),
        old_value     TEXT,   -- the row as JSON before (NULL for insert)
        new_value     TEXT    -- the row as JSON after (NULL for delete)
      );
      INSERT INTO annotation_log_v11 (id, batch, entity, entity_id, action, old_value, new_value)
        SELECT id, batch, entity, entity_id, action, old_value, new_value FROM annotation_log
        ORDER BY id;
      DROP TABLE annotation_log;
      ALTER TABLE annotation_log_v11 RENAME TO annotation_log;
      CREATE INDEX annotation_log_by_batch ON annotation_log(batch);
      CREATE INDEX annotation_log_by_entity ON annotation_log(entity, entity_id);
      CREATE TRIGGER annotation_log_append_only_update BEFORE UPDATE ON annotation_log
        BEGIN SELECT RAISE(ABORT, 'annotation_log is append-only'); END;
      CREATE TRIGGER annotation_log_append_only_delete BEFORE DELETE ON annotation_log
        BEGIN SELECT RAISE(ABORT, 'annotation_log is append-only'); END;
      )sql",
  };
  return kMigrations;
}

}  // namespace

int LatestSchemaVersion() {
  return static_cast<int>(Migrations().size());
}

Result<int> ReadSchemaVersion(sql::Connection& connection) {
  auto exists = connection.Prepare(
      "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'schema_version'");
  if (!exists) return exists.error();
  auto row = exists->Step();
  if (!row) return row.error();
  if (exists->Int(0) == 0) return 0;
  auto query = connection.Prepare("SELECT max(version) FROM schema_version");
  if (!query) return query.error();
  row = query->Step();
  if (!row) return row.error();
  return static_cast<int>(query->Int(0));
}

Status Migrate(sql::Connection& connection, int target) {
  const int latest = LatestSchemaVersion();
  if (target < 0) target = latest;
  for (;;) {
    auto transaction = sql::Transaction::Begin(connection);
    if (!transaction) return transaction.error();
    // Read inside the write transaction: another process may have migrated meanwhile.
    auto version = ReadSchemaVersion(connection);
    if (!version) return version.error();
    if (*version > latest) {
      return MakeError(ErrorCode::kUnsupported, "catalog schema version " +
                                                    std::to_string(*version) +
                                                    " is newer than this mogra supports (" +
                                                    std::to_string(latest) + "): upgrade mogra");
    }
    if (*version >= target) return Status::Ok();
    if (*version == 0) {
      MOGRA_TRY(connection.Exec(
          "CREATE TABLE schema_version (version INTEGER NOT NULL, applied_at TEXT NOT NULL "
          "DEFAULT (" MOGRA_NOW "))"));
    }
    MOGRA_TRY(connection.Exec(Migrations()[*version]));
    auto record = connection.Prepare("INSERT INTO schema_version (version) VALUES (?)");
    if (!record) return record.error();
    MOGRA_TRY(record->Bind(1, static_cast<int64_t>(*version + 1)).Run());
    MOGRA_TRY(transaction->Commit());
  }
}

}  // namespace mogra
