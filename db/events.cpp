// Keyframe events of ClipStore: (take, frame, kind), one of each at most.
#include <algorithm>
#include <set>
#include <tuple>

#include "db/clip_edit.h"

namespace mogra {
namespace {

constexpr const char* kEventColumns = "id, take_id, frame, kind, origin, row_version";

std::string EventRef(int64_t id) {
  return "event:" + std::to_string(id);
}

Result<std::vector<Event>> ReadEvents(sql::Statement& query) {
  std::vector<Event> events;
  for (;;) {
    auto row = query.Step();
    if (!row) return row.error();
    if (!*row) return events;
    events.push_back({query.Int(0), query.Int(1), static_cast<uint32_t>(query.Int(2)),
                      query.Text(3), query.OptionalText(4), query.Int(5)});
  }
}

// The event of `kind` at `frame` of the take, if there is one.
Result<std::optional<int64_t>> FindSame(sql::Connection& db, int64_t take_id, uint32_t frame,
                                        const std::string& kind) {
  auto query = db.Prepare(
      "SELECT id FROM events WHERE take_id = ? AND kind = ? AND frame = ? ORDER BY id LIMIT 1");
  if (!query) return query.error();
  query->Bind(1, take_id).Bind(2, kind).Bind(3, static_cast<int64_t>(frame));
  auto row = query->Step();
  if (!row) return row.error();
  if (!*row) return std::optional<int64_t>();
  return std::optional<int64_t>(query->Int(0));
}

Status RefuseDuplicate(sql::Connection& db, int64_t take_id, uint32_t frame,
                       const std::string& kind) {
  auto same = FindSame(db, take_id, frame, kind);
  if (!same) return same.error();
  if (!*same) return Status::Ok();
  return MakeError(ErrorCode::kAlreadyExists,
                   "take:" + std::to_string(take_id) + " already has a " + kind +
                       " event at frame " + std::to_string(frame) + " (" + EventRef(**same) + ")");
}

Result<int64_t> InsertEvent(ClipEdit& edit, int64_t take_id, uint32_t frame,
                            const std::string& kind, const std::optional<std::string>& origin) {
  auto insert =
      edit.db().Prepare("INSERT INTO events (take_id, frame, kind, origin) VALUES (?, ?, ?, ?)");
  if (!insert) return insert.error();
  MOGRA_TRY(insert->Bind(1, take_id)
                .Bind(2, static_cast<int64_t>(frame))
                .Bind(3, kind)
                .Bind(4, origin)
                .Run());
  const int64_t id = edit.db().LastInsertId();
  MOGRA_TRY(edit.batch().LogInsert(Entity::kEvent, id));
  return id;
}

Status CheckVersion(const Event& event, std::optional<int64_t> expected_version) {
  if (!expected_version || *expected_version == event.row_version) return Status::Ok();
  return MakeError(ErrorCode::kConflict,
                   EventRef(event.id) + " was changed by someone else (it is at version " +
                       std::to_string(event.row_version) + ", you edited version " +
                       std::to_string(*expected_version) + "): reload it and retry");
}

Result<std::vector<int64_t>> RelationsAnchoredAt(sql::Connection& db, int64_t event_id) {
  auto query =
      db.Prepare("SELECT id FROM relations WHERE event_a = ?1 OR event_b = ?1 ORDER BY id");
  if (!query) return query.error();
  return query->Bind(1, event_id).IntColumn();
}

}  // namespace

Result<Event> ClipStore::AddEvent(int64_t take_id, uint32_t frame, const std::string& kind,
                                  const std::optional<std::string>& origin) {
  MOGRA_TRY(ValidateWord(kind, "an event kind"));
  MOGRA_TRY(ValidateFrame(library_, take_id, frame));
  auto edit = ClipEdit::Begin(*this, "event add take:" + std::to_string(take_id) + " " +
                                         std::to_string(frame) + " " + kind);
  if (!edit) return edit.error();
  MOGRA_TRY(RefuseDuplicate(edit->db(), take_id, frame, kind));
  auto id = InsertEvent(*edit, take_id, frame, kind, origin);
  if (!id) return id.error();
  MOGRA_TRY(edit->Commit());
  return GetEvent(*id);
}

Result<Event> ClipStore::GetEvent(int64_t event_id) {
  auto query = library_.connection().Prepare(std::string("SELECT ") + kEventColumns +
                                             " FROM events WHERE id = ?");
  if (!query) return query.error();
  query->Bind(1, event_id);
  auto events = ReadEvents(*query);
  if (!events) return events.error();
  if (events->empty()) return MakeError(ErrorCode::kNotFound, "no " + EventRef(event_id));
  return events->front();
}

Result<std::vector<Event>> ClipStore::FindEvents(const EventQuery& q) {
  std::string sql =
      std::string("SELECT ") + kEventColumns + " FROM events WHERE frame >= ? AND frame < ?";
  if (q.take_id) sql += " AND take_id = ?";
  if (q.kind) sql += " AND kind = ?";
  sql += " ORDER BY take_id, frame, id";
  auto query = library_.connection().Prepare(sql);
  if (!query) return query.error();
  query->Bind(1, static_cast<int64_t>(q.first)).Bind(2, static_cast<int64_t>(q.end));
  int index = 3;
  if (q.take_id) query->Bind(index++, *q.take_id);
  if (q.kind) query->Bind(index++, *q.kind);
  return ReadEvents(*query);
}

Result<std::vector<Event>> ClipStore::EventsOf(int64_t take_id, uint32_t first, uint32_t end) {
  EventQuery query;
  query.take_id = take_id;
  query.first = first;
  query.end = end;
  return FindEvents(query);
}

Result<Event> ClipStore::EditEvent(int64_t event_id, const EventEdit& change,
                                   std::optional<int64_t> expected_version) {
  if (change.kind) MOGRA_TRY(ValidateWord(*change.kind, "an event kind"));
  auto edit = ClipEdit::Begin(*this, "event edit " + EventRef(event_id));
  if (!edit) return edit.error();
  auto event = GetEvent(event_id);
  if (!event) return event.error();
  MOGRA_TRY(CheckVersion(*event, expected_version));
  const std::string kind = change.kind.value_or(event->kind);
  const uint32_t frame = change.frame.value_or(event->frame);
  if (kind == event->kind && frame == event->frame) return event;  // nothing to change
  if (frame != event->frame) {
    MOGRA_TRY(ValidateFrame(library_, event->take_id, frame));
    auto anchored = RelationsAnchoredAt(edit->db(), event_id);
    if (!anchored) return anchored.error();
    if (!anchored->empty()) {
      return MakeError(
          ErrorCode::kInvalidInput,
          EventRef(event_id) + " anchors relation:" + std::to_string(anchored->front()) +
              ", measured at frame " + std::to_string(event->frame) +
              ": remove the relation first, or add a new event at frame " + std::to_string(frame));
    }
  }
  MOGRA_TRY(RefuseDuplicate(edit->db(), event->take_id, frame, kind));
  MOGRA_TRY(edit->Update(Entity::kEvent, event_id, "kind = ?2, frame = ?3", [&](sql::Statement& s) {
    s.Bind(2, kind).Bind(3, static_cast<int64_t>(frame));
  }));
  MOGRA_TRY(edit->Commit());
  return GetEvent(event_id);
}

Status ClipStore::RemoveEvent(int64_t event_id, std::optional<int64_t> expected_version) {
  auto edit = ClipEdit::Begin(*this, "event rm " + EventRef(event_id));
  if (!edit) return edit.error();
  auto event = GetEvent(event_id);
  if (!event) return event.error();
  MOGRA_TRY(CheckVersion(*event, expected_version));
  // The foreign key would set the relations' links to NULL behind the log's back: do it logged,
  // keeping the frame the relation was measured at.
  auto anchored = RelationsAnchoredAt(edit->db(), event_id);
  if (!anchored) return anchored.error();
  for (int64_t relation : *anchored) {
    MOGRA_TRY(edit->Update(
        Entity::kRelation, relation,
        "frame_a = CASE WHEN event_a = ?2 THEN COALESCE(frame_a, ?3) ELSE frame_a END, "
        "frame_b = CASE WHEN event_b = ?2 THEN COALESCE(frame_b, ?3) ELSE frame_b END, "
        "event_a = CASE WHEN event_a = ?2 THEN NULL ELSE event_a END, "
        "event_b = CASE WHEN event_b = ?2 THEN NULL ELSE event_b END",
        [&](sql::Statement& s) {
          s.Bind(2, event_id).Bind(3, static_cast<int64_t>(event->frame));
        }));
  }
  MOGRA_TRY(edit->Delete(Entity::kEvent, event_id));
  return edit->Commit();
}

Result<size_t> ClipStore::ReplaceEvents(int64_t take_id, const std::vector<std::string>& kinds,
                                        const std::vector<Event>& events,
                                        const std::string& command) {
  for (const Event& event : events) {
    MOGRA_TRY(ValidateWord(event.kind, "an event kind"));
    MOGRA_TRY(ValidateFrame(library_, take_id, event.frame));
    if (std::find(kinds.begin(), kinds.end(), event.kind) == kinds.end()) {
      return MakeError(ErrorCode::kInvalidInput,
                       "event kind '" + event.kind + "' is not among the kinds replaced");
    }
  }
  std::set<std::pair<uint32_t, std::string>> wanted;
  for (const Event& event : events) wanted.emplace(event.frame, event.kind);
  auto edit = ClipEdit::Begin(*this, command);
  if (!edit) return edit.error();
  auto old = EventsOf(take_id);
  if (!old) return old.error();
  std::set<std::pair<uint32_t, std::string>> kept;
  for (const Event& event : *old) {
    if (std::find(kinds.begin(), kinds.end(), event.kind) == kinds.end()) continue;
    if (wanted.count({event.frame, event.kind}) && kept.emplace(event.frame, event.kind).second)
      continue;
    MOGRA_TRY(edit->Delete(Entity::kEvent, event.id));
  }
  for (const auto& [frame, kind] : wanted) {
    if (kept.count({frame, kind})) continue;
    const auto origin =
        std::find_if(events.begin(), events.end(), [&, &f = frame, &k = kind](const Event& e) {
          return e.frame == f && e.kind == k;
        })->origin;
    auto id = InsertEvent(*edit, take_id, frame, kind, origin);
    if (!id) return id.error();
  }
  MOGRA_TRY(edit->Commit());
  return wanted.size();
}

}  // namespace mogra
