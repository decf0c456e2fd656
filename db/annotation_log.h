// The annotation log: every change to clips, events, relations and take metadata, append-only,
// with undo.
//
// One labeller command is one batch (annotation_batches: who, when, which command). Each row
// it touches is logged with its full state before and after, as JSON (annotation_log). The log
// is never edited: SQLite triggers refuse UPDATE and DELETE. `UndoLastBatch` appends a batch
// that reverts the most recent batch not yet reverted, restoring every row exactly (row
// versions included), after checking that nobody changed those rows since.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/result.h"
#include "db/sqlite.h"

namespace mogra {

class Library;

// Who edits when nobody says: $MOGRA_USER, else $USER, else the account's login name (cron jobs,
// containers and `env -i` have no $USER), else "uid N". The CLI's --who and the Python module's
// `who=` override it.
std::string DefaultAuthor();

// What the log records. A take's entry holds only its metadata (id, performer, session, date):
// takes are imported, never created or deleted by an annotation command.
enum class Entity { kClip, kEvent, kRelation, kTake };
const char* EntityName(Entity entity);  // "clip", "event", "relation", "take"
// The entity of a logged name (EntityName's inverse), or nullopt.
std::optional<Entity> EntityFromName(const std::string& name);

// Records the changes of one command. Use inside an open sql::Transaction.
class EditBatch {
 public:
  static Result<EditBatch> Begin(sql::Connection& db, const std::string& who,
                                 const std::string& command,
                                 std::optional<int64_t> reverts = std::nullopt);
  int64_t id() const { return id_; }
  // Rows logged so far. A batch with none is not committed (a command that changed nothing).
  size_t entries() const { return entries_; }
  // After a rolled-back step: the entries it logged are gone.
  void ForgetEntriesAfter(size_t entries) { entries_ = entries; }

  // The row as JSON, or kNotFound.
  Result<std::string> Snapshot(Entity entity, int64_t row_id);
  Status LogInsert(Entity entity, int64_t row_id);
  Status LogUpdate(Entity entity, int64_t row_id, const std::string& before);
  Status LogDelete(Entity entity, int64_t row_id, const std::string& before);

 private:
  EditBatch(sql::Connection& db, int64_t id) : db_(&db), id_(id) {}
  Status Append(Entity entity, int64_t row_id, const char* action,
                const std::optional<std::string>& before, const std::optional<std::string>& after);
  sql::Connection* db_;
  int64_t id_;
  size_t entries_ = 0;
};

// A row as the log records it (JSON of every column), or kNotFound.
Result<std::string> SnapshotRow(sql::Connection& db, Entity entity, int64_t row_id);

// Whether two logged states of a row (SnapshotRow's JSON) are the same row. Rows logged before a
// migration added a column lack it: a missing member reads as null, as the column does for the
// rows that existed then (clips' `annotator`, relations' `frame_a`/`frame_b`).
bool SameLoggedRow(const std::string& a, const std::string& b);

// Deletes a row with its log entry (the snapshot is taken first).
Status LoggedDelete(EditBatch& batch, sql::Connection& db, Entity entity, int64_t row_id);

struct UndoReport {
  int64_t undone_batch = 0;
  std::string command;  // what was undone
  std::string who;      // who did it
  std::string at;
  size_t rows = 0;  // rows restored
};

// Whose change an undo reverts: the author's own latest by default (several people label one
// database: Ctrl+Z in the annotator must not revert a colleague's CLI edit), or whoever's is
// latest.
enum class UndoScope { kOwn, kAnyone };

// Reverts `who`'s latest batch that has not been reverted (kAnyone: anyone's), as a new batch by
// `who`. Undo batches themselves are not undone. kNotFound when there is nothing to undo;
// kConflict when a row it touched has changed since, naming who changed it and with which
// command (nothing is reverted then).
Result<UndoReport> UndoLastBatch(sql::Connection& db, const std::string& who,
                                 UndoScope scope = UndoScope::kOwn);
// The same on a library's catalog (front ends: `mogra undo`, the annotator's POST /api/undo).
Result<UndoReport> UndoLastBatch(Library& library, const std::string& who,
                                 UndoScope scope = UndoScope::kOwn);

struct LogEntry {
  int64_t batch = 0;
  std::string at, who, command;
  std::optional<int64_t> reverts;
  std::string entity, action;
  int64_t entity_id = 0;
  std::optional<std::string> old_value, new_value;
};

// The last `limit` entries, newest first.
Result<std::vector<LogEntry>> ReadAnnotationLog(sql::Connection& db, size_t limit);
Result<std::vector<LogEntry>> ReadAnnotationLog(Library& library, size_t limit);

}  // namespace mogra
