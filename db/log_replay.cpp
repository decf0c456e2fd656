#include "db/log_replay.h"

#include "db/annotation_log.h"

namespace mogra {
namespace {

void Mismatch(LogReplayResult& result, size_t max_listed, std::string text) {
  ++result.mismatches;
  if (result.listed.size() < max_listed) result.listed.push_back(std::move(text));
}

}  // namespace

Result<LogReplayResult> ReplayAnnotationLog(sql::Connection& db, size_t max_listed) {
  LogReplayResult result;
  // One read transaction: a writer cannot change rows between the log and the tables.
  auto transaction = sql::Transaction::Begin(db);
  if (!transaction) return transaction.error();
  // The latest entry of every entity is its replayed state.
  auto latest = db.Prepare(
      "SELECT l.entity, l.entity_id, l.action, l.new_value FROM annotation_log l "
      "JOIN (SELECT max(id) AS id FROM annotation_log GROUP BY entity, entity_id) last "
      "ON last.id = l.id ORDER BY l.id");
  if (!latest) return latest.error();
  for (;;) {
    auto row = latest->Step();
    if (!row) return row.error();
    if (!*row) break;
    ++result.entities;
    const std::string entity = latest->Text(0), action = latest->Text(2);
    const int64_t id = latest->Int(1);
    const std::string subject = entity + ":" + std::to_string(id);
    const std::optional<Entity> kind = EntityFromName(entity);
    if (!kind) {
      Mismatch(result, max_listed, subject + ": an entity the log should not hold");
      continue;
    }
    auto now = SnapshotRow(db, *kind, id);
    if (!now && now.error().code != ErrorCode::kNotFound) return now.error();
    if (action == "delete") {
      if (now)
        Mismatch(result, max_listed, subject + ": the log deleted it, the catalog still has it");
      continue;
    }
    if (!now) {
      std::string text = subject;
      text.append(": the log's last ")
          .append(action)
          .append(" left it, the catalog has no such row");
      Mismatch(result, max_listed, std::move(text));
      continue;
    }
    const std::optional<std::string> logged = latest->OptionalText(3);
    if (!logged || !SameLoggedRow(*logged, *now)) {
      std::string text = subject;
      text.append(": the catalog row ")
          .append(*now)
          .append(" differs from the log's last ")
          .append(action);
      text.append(" ").append(logged.value_or("(none)"));
      Mismatch(result, max_listed, std::move(text));
    }
  }
  // Rows the log never saw (takes are imported, not logged, until their metadata is edited).
  for (const auto& [table, entity] : {std::pair{"clips", "clip"}, std::pair{"events", "event"},
                                      std::pair{"relations", "relation"}}) {
    auto unlogged = db.Prepare(
        std::string("SELECT id FROM ") + table +
        " WHERE id NOT IN (SELECT entity_id FROM annotation_log WHERE entity = ?) ORDER BY id");
    if (!unlogged) return unlogged.error();
    unlogged->Bind(1, std::string(entity));
    for (;;) {
      auto row = unlogged->Step();
      if (!row) return row.error();
      if (!*row) break;
      Mismatch(result, max_listed,
               std::string(entity) + ":" + std::to_string(unlogged->Int(0)) +
                   ": in the catalog but never in the annotation log");
    }
  }
  MOGRA_TRY(transaction->Commit());
  return result;
}

}  // namespace mogra
