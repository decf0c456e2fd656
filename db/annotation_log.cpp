#include "db/annotation_log.h"

#include <pwd.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <vector>

#include "db/library.h"

namespace mogra {

std::string DefaultAuthor() {
  for (const char* name : {"MOGRA_USER", "USER"}) {
    if (const char* env = std::getenv(name); env && *env) return env;
  }
  if (const passwd* account = ::getpwuid(::geteuid());
      account && account->pw_name && *account->pw_name) {
    return account->pw_name;
  }
  return "uid " + std::to_string(::geteuid());
}
namespace {

struct TableInfo {
  const char* table;
  std::vector<const char*> columns;  // "id" first
};

const TableInfo& Info(Entity entity) {
  static const TableInfo kClips{
      "clips",
      {"id", "take_id", "first_frame", "end_frame", "symbol", "status", "confidence", "performer",
       "tags", "origin", "row_version", "created_at", "updated_at", "annotator"}};
  static const TableInfo kEvents{
      "events", {"id", "take_id", "frame", "kind", "origin", "row_version", "created_at"}};
  static const TableInfo kRelations{
      "relations",
      {"id", "kind", "clip_a", "clip_b", "event_a", "event_b", "frame_a", "frame_b", "dt", "rel_x",
       "rel_z", "rel_heading", "row_version", "created_at"}};
  static const TableInfo kTakes{"takes", {"id", "performer", "session", "date"}};
  switch (entity) {
    case Entity::kClip:
      return kClips;
    case Entity::kEvent:
      return kEvents;
    case Entity::kRelation:
      return kRelations;
    case Entity::kTake:
      return kTakes;
  }
  return kClips;
}

// SELECT json_object('id', id, …) FROM table WHERE id = ?
std::string SnapshotSql(const TableInfo& info) {
  std::string sql = "SELECT json_object(";
  for (size_t i = 0; i < info.columns.size(); ++i) {
    if (i) sql += ", ";
    sql += "'";
    sql += info.columns[i];
    sql += "', ";
    sql += info.columns[i];
  }
  sql += ") FROM ";
  sql += info.table;
  sql += " WHERE id = ?";
  return sql;
}

// INSERT INTO table (cols) VALUES (json_extract(?1, '$.col'), …)
std::string RestoreInsertSql(const TableInfo& info) {
  std::string columns, values;
  for (size_t i = 0; i < info.columns.size(); ++i) {
    if (i) columns += ", ", values += ", ";
    columns += info.columns[i];
    values += "json_extract(?1, '$.";
    values += info.columns[i];
    values += "')";
  }
  return std::string("INSERT INTO ") + info.table + " (" + columns + ") VALUES (" + values + ")";
}

// UPDATE table SET col = json_extract(?1, '$.col'), … WHERE id = ?2
std::string RestoreUpdateSql(const TableInfo& info) {
  std::string sql = std::string("UPDATE ") + info.table + " SET ";
  for (size_t i = 1; i < info.columns.size(); ++i) {
    if (i > 1) sql += ", ";
    sql += info.columns[i];
    sql += " = json_extract(?1, '$.";
    sql += info.columns[i];
    sql += "')";
  }
  return sql + " WHERE id = ?2";
}

Status RunWithJson(sql::Connection& db, const std::string& sql, const std::string& json,
                   std::optional<int64_t> id) {
  auto statement = db.Prepare(sql);
  if (!statement) return statement.error();
  statement->Bind(1, json);
  if (id) statement->Bind(2, *id);
  return statement->Run();
}

struct BatchRow {
  int64_t id = 0;
  std::string command, who, at;
};

Result<std::optional<BatchRow>> LatestRevertibleBatch(sql::Connection& db, const std::string& who,
                                                      UndoScope scope) {
  auto query = db.Prepare(
      "SELECT b.id, b.command, b.who, b.at FROM annotation_batches b WHERE b.reverts IS NULL AND "
      "NOT EXISTS "
      "(SELECT 1 FROM annotation_batches u WHERE u.reverts = b.id) AND (?1 OR b.who = ?2) ORDER BY "
      "b.id DESC "
      "LIMIT 1");
  if (!query) return query.error();
  query->Bind(1, static_cast<int64_t>(scope == UndoScope::kAnyone)).Bind(2, who);
  auto row = query->Step();
  if (!row) return row.error();
  if (!*row) return std::optional<BatchRow>();
  return std::optional<BatchRow>(
      BatchRow{query->Int(0), query->Text(1), query->Text(2), query->Text(3)});
}

struct Change {
  Entity entity;
  int64_t id;
  std::string action;
  std::optional<std::string> old_value, new_value;
};

Result<std::vector<Change>> ChangesOf(sql::Connection& db, int64_t batch) {
  auto query = db.Prepare(
      "SELECT entity, entity_id, action, old_value, new_value FROM annotation_log WHERE batch = ? "
      "ORDER BY id DESC");
  if (!query) return query.error();
  query->Bind(1, batch);
  std::vector<Change> changes;
  for (;;) {
    auto row = query->Step();
    if (!row) return row.error();
    if (!*row) return changes;
    const std::string name = query->Text(0);
    const std::optional<Entity> entity = EntityFromName(name);
    if (!entity) {
      return MakeError(ErrorCode::kCorrupt, "annotation log batch " + std::to_string(batch) +
                                                ": unknown entity '" + name + "'");
    }
    changes.push_back(
        {*entity, query->Int(1), query->Text(2), query->OptionalText(3), query->OptionalText(4)});
  }
}

// "by bob ('label clip:5 run', 2026-01-02T10:00:00.000Z)": the last logged change of a row after
// batch `since`, or "outside the annotation log" when none was logged.
Result<std::string> ChangedBy(sql::Connection& db, const std::string& entity, int64_t id,
                              int64_t since) {
  auto query = db.Prepare(
      "SELECT b.who, b.command, b.at FROM annotation_log l JOIN annotation_batches b ON b.id = "
      "l.batch "
      "WHERE l.entity = ? AND l.entity_id = ? AND l.batch > ? ORDER BY l.id DESC LIMIT 1");
  if (!query) return query.error();
  query->Bind(1, entity).Bind(2, id).Bind(3, since);
  auto row = query->Step();
  if (!row) return row.error();
  if (!*row) return std::string("outside the annotation log");
  return "by " + query->Text(0) + " ('" + query->Text(1) + "', " + query->Text(2) + ")";
}

// The row must still be exactly as the batch left it.
Status CheckUnchanged(EditBatch& batch, sql::Connection& db, int64_t undone, const Change& change) {
  auto now = batch.Snapshot(change.entity, change.id);
  const std::string subject =
      std::string(EntityName(change.entity)) + ":" + std::to_string(change.id);
  const bool gone = !now.ok(), expected_gone = !change.new_value;
  if (gone == expected_gone && (gone || SameLoggedRow(*now, *change.new_value)))
    return Status::Ok();
  auto by = ChangedBy(db, EntityName(change.entity), change.id, undone);
  if (!by) return by.error();
  const char* what = expected_gone ? "was re-created" : gone ? "was deleted" : "was changed";
  return MakeError(ErrorCode::kConflict, subject + " " + what + " since, " + *by +
                                             "; undo refused (nothing was reverted)");
}

// A relation can come back only while both its clips and its events are there (or come back with
// it: rows the batch deleted are restored first, as the log holds them in order).
Status CheckRestorable(sql::Connection& db, int64_t undone, const std::vector<Change>& changes,
                       const Change& change) {
  if (change.entity != Entity::kRelation || !change.old_value) return Status::Ok();
  const auto row = nlohmann::json::parse(*change.old_value, nullptr, false);
  if (!row.is_object()) return Status::Ok();
  for (const auto& [column, entity] :
       {std::pair{"clip_a", "clip"}, std::pair{"clip_b", "clip"}, std::pair{"event_a", "event"},
        std::pair{"event_b", "event"}}) {
    if (!row.contains(column) || !row[column].is_number_integer()) continue;
    const int64_t id = row[column].get<int64_t>();
    const Entity kind = entity[0] == 'c' ? Entity::kClip : Entity::kEvent;
    const bool restored = std::any_of(changes.begin(), changes.end(), [&](const Change& c) {
      return c.entity == kind && c.id == id && c.action == "delete";
    });
    if (restored) continue;
    auto exists = db.Prepare(std::string("SELECT 1 FROM ") + entity + "s WHERE id = ?");
    if (!exists) return exists.error();
    auto found = exists->Bind(1, id).Step();
    if (!found) return found.error();
    if (*found) continue;
    auto by = ChangedBy(db, entity, id, undone);
    if (!by) return by.error();
    return MakeError(ErrorCode::kConflict, "relation:" + std::to_string(change.id) +
                                               " cannot come back: " + entity + ":" +
                                               std::to_string(id) + " was removed since, " + *by +
                                               "; undo refused (nothing was reverted)");
  }
  return Status::Ok();
}

Status Revert(EditBatch& batch, sql::Connection& db, const Change& change) {
  const TableInfo& info = Info(change.entity);
  if (change.action == "insert") return LoggedDelete(batch, db, change.entity, change.id);
  if (change.action == "update") {
    auto before = batch.Snapshot(change.entity, change.id);
    if (!before) return before.error();
    MOGRA_TRY(RunWithJson(db, RestoreUpdateSql(info), *change.old_value, change.id));
    return batch.LogUpdate(change.entity, change.id, *before);
  }
  MOGRA_TRY(RunWithJson(db, RestoreInsertSql(info), *change.old_value, std::nullopt));
  return batch.LogInsert(change.entity, change.id);
}

}  // namespace

const char* EntityName(Entity entity) {
  switch (entity) {
    case Entity::kClip:
      return "clip";
    case Entity::kEvent:
      return "event";
    case Entity::kRelation:
      return "relation";
    case Entity::kTake:
      return "take";
  }
  return "?";
}

std::optional<Entity> EntityFromName(const std::string& name) {
  for (Entity entity : {Entity::kClip, Entity::kEvent, Entity::kRelation, Entity::kTake}) {
    if (name == EntityName(entity)) return entity;
  }
  return std::nullopt;
}

bool SameLoggedRow(const std::string& a, const std::string& b) {
  if (a == b) return true;
  const auto x = nlohmann::json::parse(a, nullptr, false),
             y = nlohmann::json::parse(b, nullptr, false);
  if (!x.is_object() || !y.is_object()) return false;
  for (const auto* one : {&x, &y}) {
    const auto& other = one == &x ? y : x;
    for (const auto& [key, value] : one->items()) {
      if (other.value(key, nlohmann::json()) != value) return false;
    }
  }
  return true;
}

Result<EditBatch> EditBatch::Begin(sql::Connection& db, const std::string& who,
                                   const std::string& command, std::optional<int64_t> reverts) {
  auto insert =
      db.Prepare("INSERT INTO annotation_batches (who, command, reverts) VALUES (?, ?, ?)");
  if (!insert) return insert.error();
  insert->Bind(1, who).Bind(2, command);
  if (reverts) {
    insert->Bind(3, *reverts);
  } else {
    insert->BindNull(3);
  }
  MOGRA_TRY(insert->Run());
  return EditBatch(db, db.LastInsertId());
}

Result<std::string> EditBatch::Snapshot(Entity entity, int64_t row_id) {
  return SnapshotRow(*db_, entity, row_id);
}

Result<std::string> SnapshotRow(sql::Connection& db, Entity entity, int64_t row_id) {
  auto query = db.Prepare(SnapshotSql(Info(entity)));
  if (!query) return query.error();
  query->Bind(1, row_id);
  auto row = query->Step();
  if (!row) return row.error();
  if (!*row) {
    return MakeError(ErrorCode::kNotFound,
                     std::string("no ") + EntityName(entity) + ":" + std::to_string(row_id));
  }
  return query->Text(0);
}

Status EditBatch::Append(Entity entity, int64_t row_id, const char* action,
                         const std::optional<std::string>& before,
                         const std::optional<std::string>& after) {
  auto insert = db_->Prepare(
      "INSERT INTO annotation_log (batch, entity, entity_id, action, old_value, new_value) VALUES "
      "(?, ?, ?, ?, ?, ?)");
  if (!insert) return insert.error();
  insert->Bind(1, id_)
      .Bind(2, EntityName(entity))
      .Bind(3, row_id)
      .Bind(4, action)
      .Bind(5, before)
      .Bind(6, after);
  MOGRA_TRY(insert->Run());
  ++entries_;
  return Status::Ok();
}

Status EditBatch::LogInsert(Entity entity, int64_t row_id) {
  auto after = Snapshot(entity, row_id);
  if (!after) return after.error();
  return Append(entity, row_id, "insert", std::nullopt, *after);
}

Status EditBatch::LogUpdate(Entity entity, int64_t row_id, const std::string& before) {
  auto after = Snapshot(entity, row_id);
  if (!after) return after.error();
  return Append(entity, row_id, "update", before, *after);
}

Status EditBatch::LogDelete(Entity entity, int64_t row_id, const std::string& before) {
  return Append(entity, row_id, "delete", before, std::nullopt);
}

Status LoggedDelete(EditBatch& batch, sql::Connection& db, Entity entity, int64_t row_id) {
  auto before = batch.Snapshot(entity, row_id);
  if (!before) return before.error();
  if (entity == Entity::kClip) {
    // Relations would go by ON DELETE CASCADE, unlogged: delete them first, with their entries.
    auto related = db.Prepare("SELECT id FROM relations WHERE clip_a = ?1 OR clip_b = ?1");
    if (!related) return related.error();
    auto ids = related->Bind(1, row_id).IntColumn();
    if (!ids) return ids.error();
    for (int64_t id : *ids) MOGRA_TRY(LoggedDelete(batch, db, Entity::kRelation, id));
  }
  auto remove = db.Prepare(std::string("DELETE FROM ") + Info(entity).table + " WHERE id = ?");
  if (!remove) return remove.error();
  MOGRA_TRY(remove->Bind(1, row_id).Run());
  return batch.LogDelete(entity, row_id, *before);
}

Result<UndoReport> UndoLastBatch(sql::Connection& db, const std::string& who, UndoScope scope) {
  auto transaction = sql::Transaction::Begin(db);
  if (!transaction) return transaction.error();
  auto target = LatestRevertibleBatch(db, who, scope);
  if (!target) return target.error();
  if (!*target) {
    if (scope == UndoScope::kAnyone) return MakeError(ErrorCode::kNotFound, "nothing to undo");
    return MakeError(
        ErrorCode::kNotFound,
        "nothing of " + who + "'s to undo (--anyone undoes the latest change by anyone)");
  }
  const int64_t undone = (*target)->id;
  auto changes = ChangesOf(db, undone);
  if (!changes) return changes.error();
  auto batch = EditBatch::Begin(db, who, "undo " + (*target)->command, undone);
  if (!batch) return batch.error();
  for (const Change& change : *changes) MOGRA_TRY(CheckUnchanged(*batch, db, undone, change));
  for (const Change& change : *changes) MOGRA_TRY(CheckRestorable(db, undone, *changes, change));
  for (const Change& change : *changes) MOGRA_TRY(Revert(*batch, db, change));
  MOGRA_TRY(transaction->Commit());
  return UndoReport{undone, (*target)->command, (*target)->who, (*target)->at, changes->size()};
}

Result<std::vector<LogEntry>> ReadAnnotationLog(sql::Connection& db, size_t limit) {
  auto query = db.Prepare(
      "SELECT b.id, b.at, b.who, b.command, b.reverts, l.entity, l.action, l.entity_id, "
      "l.old_value, l.new_value "
      "FROM annotation_log l JOIN annotation_batches b ON b.id = l.batch ORDER BY l.id DESC LIMIT "
      "?");
  if (!query) return query.error();
  query->Bind(1, static_cast<int64_t>(limit));
  std::vector<LogEntry> entries;
  for (;;) {
    auto row = query->Step();
    if (!row) return row.error();
    if (!*row) return entries;
    LogEntry entry;
    entry.batch = query->Int(0);
    entry.at = query->Text(1);
    entry.who = query->Text(2);
    entry.command = query->Text(3);
    if (!query->IsNull(4)) entry.reverts = query->Int(4);
    entry.entity = query->Text(5);
    entry.action = query->Text(6);
    entry.entity_id = query->Int(7);
    entry.old_value = query->OptionalText(8);
    entry.new_value = query->OptionalText(9);
    entries.push_back(std::move(entry));
  }
}

Result<UndoReport> UndoLastBatch(Library& library, const std::string& who, UndoScope scope) {
  return UndoLastBatch(library.connection(), who, scope);
}

Result<std::vector<LogEntry>> ReadAnnotationLog(Library& library, size_t limit) {
  return ReadAnnotationLog(library.connection(), limit);
}

}  // namespace mogra
