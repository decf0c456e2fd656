#include "db/clips.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/json_nesting.h"
#include "db/annotation_log.h"

namespace mogra {
namespace {

constexpr const char* kClipColumns =
    "c.id, c.take_id, c.first_frame, c.end_frame, c.symbol, c.status, c.confidence, c.performer, "
    "c.tags, "
    "c.origin, c.row_version, c.created_at, c.updated_at";

std::string Ref(int64_t id) {
  return "clip:" + std::to_string(id);
}

Clip ReadClip(const sql::Statement& row) {
  Clip clip;
  clip.id = row.Int(0);
  clip.take_id = row.Int(1);
  clip.first = static_cast<uint32_t>(row.Int(2));
  clip.end = static_cast<uint32_t>(row.Int(3));
  clip.symbol = row.Text(4);
  clip.status = row.Text(5);
  if (!row.IsNull(6)) clip.confidence = row.Real(6);
  clip.performer = row.OptionalText(7);
  const std::string tag_text = row.Text(8);
  const auto tags = CheckJsonNesting(tag_text, "clip tags").ok()
                        ? nlohmann::json::parse(tag_text, nullptr, false)
                        : nlohmann::json();
  if (tags.is_array()) {
    for (const auto& tag : tags) {
      if (tag.is_string()) clip.tags.push_back(tag.get<std::string>());
    }
  }
  clip.origin = row.OptionalText(9);
  clip.row_version = row.Int(10);
  clip.created_at = row.Text(11);
  clip.updated_at = row.Text(12);
  return clip;
}

Result<std::vector<Clip>> ReadClips(sql::Statement& query) {
  std::vector<Clip> clips;
  for (;;) {
    auto row = query.Step();
    if (!row) return row.error();
    if (!*row) return clips;
    clips.push_back(ReadClip(query));
  }
}

Status ValidateSymbol(const std::string& symbol) {
  if (symbol.empty() || symbol.find_first_of(" \t\r\n") != std::string::npos) {
    return MakeError(ErrorCode::kInvalidInput, "a symbol is one word, found '" + symbol + "'");
  }
  return Status::Ok();
}

Status ValidateRange(Library& library, int64_t take_id, uint32_t first, uint32_t end) {
  auto take = library.GetTake(take_id);
  if (!take) return take.error();
  if (first >= end || end > take->frames) {
    return MakeError(ErrorCode::kInvalidInput,
                     "frames [" + std::to_string(first) + ", " + std::to_string(end) +
                         ") are not a range inside take:" + std::to_string(take_id) + "'s " +
                         std::to_string(take->frames) + " frames");
  }
  return Status::Ok();
}

Status ValidateNew(Library& library, const NewClip& clip) {
  MOGRA_TRY(ValidateSymbol(clip.symbol));
  if (clip.status != kProposed && clip.status != kConfirmed) {
    return MakeError(ErrorCode::kInvalidInput,
                     "status is proposed or confirmed, found '" + clip.status + "'");
  }
  if (clip.confidence && !(*clip.confidence >= 0.0 && *clip.confidence <= 1.0)) {
    return MakeError(ErrorCode::kInvalidInput, "confidence must be within [0, 1]");
  }
  return ValidateRange(library, clip.take_id, clip.first, clip.end);
}

Result<int64_t> InsertClip(sql::Connection& db, const NewClip& clip) {
  auto insert = db.Prepare(
      "INSERT INTO clips (take_id, first_frame, end_frame, symbol, status, confidence, performer, "
      "tags, origin) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!insert) return insert.error();
  insert->Bind(1, clip.take_id)
      .Bind(2, static_cast<int64_t>(clip.first))
      .Bind(3, static_cast<int64_t>(clip.end));
  insert->Bind(4, clip.symbol).Bind(5, clip.status);
  if (clip.confidence) {
    insert->Bind(6, *clip.confidence);
  } else {
    insert->BindNull(6);
  }
  insert->Bind(7, clip.performer).Bind(8, nlohmann::json(clip.tags).dump()).Bind(9, clip.origin);
  MOGRA_TRY(insert->Run());
  return db.LastInsertId();
}

// One edit: a transaction, a log batch, and the clip as it is now (checked against the version).
class ClipEdit {
 public:
  static Result<ClipEdit> Begin(ClipStore& store, Library& library, const std::string& who,
                                const std::string& command) {
    auto transaction = sql::Transaction::Begin(library.connection());
    if (!transaction) return transaction.error();
    auto batch = EditBatch::Begin(library.connection(), who, command);
    if (!batch) return batch.error();
    return ClipEdit(store, library, std::move(*transaction), std::move(*batch));
  }

  Result<Clip> Current(int64_t clip_id, std::optional<int64_t> expected_version) {
    auto clip = store_.Get(clip_id);
    if (!clip) return clip.error();
    if (expected_version && *expected_version != clip->row_version) {
      return MakeError(ErrorCode::kConflict,
                       Ref(clip_id) + " was changed by someone else (it is at version " +
                           std::to_string(clip->row_version) + ", you edited version " +
                           std::to_string(*expected_version) + "): reload it and retry");
    }
    return clip;
  }

  // UPDATE clips SET <assignments>, row_version + 1 WHERE id; binds from `bind`.
  template <class BindFn>
  Status Update(int64_t clip_id, const std::string& assignments, BindFn bind) {
    auto before = batch_.Snapshot(Entity::kClip, clip_id);
    if (!before) return before.error();
    auto update =
        library_.connection().Prepare("UPDATE clips SET " + assignments +
                                      ", row_version = row_version + 1, updated_at = "
                                      "strftime('%Y-%m-%dT%H:%M:%fZ','now') WHERE id = ?1");
    if (!update) return update.error();
    update->Bind(1, clip_id);
    bind(*update);
    MOGRA_TRY(update->Run());
    return batch_.LogUpdate(Entity::kClip, clip_id, *before);
  }

  Result<int64_t> Insert(const NewClip& clip) {
    auto id = InsertClip(library_.connection(), clip);
    if (!id) return id.error();
    MOGRA_TRY(batch_.LogInsert(Entity::kClip, *id));
    return id;
  }
  Status Delete(Entity entity, int64_t id) {
    return LoggedDelete(batch_, library_.connection(), entity, id);
  }
  EditBatch& batch() { return batch_; }
  Status Commit() { return transaction_.Commit(); }

 private:
  ClipEdit(ClipStore& store, Library& library, sql::Transaction transaction, EditBatch batch)
      : store_(store),
        library_(library),
        transaction_(std::move(transaction)),
        batch_(std::move(batch)) {}
  ClipStore& store_;
  Library& library_;
  sql::Transaction transaction_;
  EditBatch batch_;
};

NewClip CopyLabels(const Clip& clip, uint32_t first, uint32_t end) {
  NewClip copy;
  copy.take_id = clip.take_id;
  copy.first = first;
  copy.end = end;
  copy.symbol = clip.symbol;
  copy.status = clip.status;
  copy.confidence = clip.confidence;
  copy.performer = clip.performer;
  copy.tags = clip.tags;
  copy.origin = clip.origin;
  return copy;
}

}  // namespace

std::optional<int64_t> ParseClipRef(const std::string& text) {
  std::string_view digits = text;
  if (digits.rfind("clip:", 0) == 0) digits.remove_prefix(5);
  int64_t id = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), id);
  if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size() || id <= 0)
    return std::nullopt;
  return id;
}

Result<Clip> ClipStore::Get(int64_t clip_id) {
  auto query = library_.connection().Prepare(std::string("SELECT ") + kClipColumns +
                                             " FROM clips c WHERE c.id = ?");
  if (!query) return query.error();
  query->Bind(1, clip_id);
  auto clips = ReadClips(*query);
  if (!clips) return clips.error();
  if (clips->empty()) return MakeError(ErrorCode::kNotFound, "no " + Ref(clip_id));
  return clips->front();
}

Result<std::vector<Clip>> ClipStore::Find(const ClipQuery& q) {
  std::string sql = std::string("SELECT ") + kClipColumns + " FROM clips c WHERE 1";
  if (q.symbol) sql += " AND c.symbol = :symbol";
  if (q.status) sql += " AND c.status = :status";
  if (q.performer) sql += " AND c.performer = :performer";
  if (q.take_id) sql += " AND c.take_id = :take";
  if (q.min_frames) sql += " AND c.end_frame - c.first_frame >= :min";
  if (q.max_frames) sql += " AND c.end_frame - c.first_frame <= :max";
  if (q.has_event) {
    sql +=
        " AND EXISTS (SELECT 1 FROM events e WHERE e.take_id = c.take_id AND e.kind = :event"
        " AND e.frame >= c.first_frame AND e.frame < c.end_frame)";
  }
  if (q.related)
    sql +=
        " AND EXISTS (SELECT 1 FROM relations r WHERE r.kind = :related AND (r.clip_a = c.id OR "
        "r.clip_b = c.id))";
  sql += " ORDER BY c.take_id, c.first_frame, c.id";
  auto query = library_.connection().Prepare(sql);
  if (!query) return query.error();
  int index = 1;  // parameters in the order they were added
  if (q.symbol) query->Bind(index++, *q.symbol);
  if (q.status) query->Bind(index++, *q.status);
  if (q.performer) query->Bind(index++, *q.performer);
  if (q.take_id) query->Bind(index++, *q.take_id);
  if (q.min_frames) query->Bind(index++, static_cast<int64_t>(*q.min_frames));
  if (q.max_frames) query->Bind(index++, static_cast<int64_t>(*q.max_frames));
  if (q.has_event) query->Bind(index++, *q.has_event);
  if (q.related) query->Bind(index++, *q.related);
  return ReadClips(*query);
}

Result<Clip> ClipStore::Add(const NewClip& clip) {
  MOGRA_TRY(ValidateNew(library_, clip));
  auto edit = ClipEdit::Begin(*this, library_, who_, "clip add");
  if (!edit) return edit.error();
  auto id = edit->Insert(clip);
  if (!id) return id.error();
  MOGRA_TRY(edit->Commit());
  return Get(*id);
}

Result<Clip> ClipStore::Label(int64_t clip_id, const std::string& symbol, bool confirm,
                              std::optional<int64_t> expected_version) {
  MOGRA_TRY(ValidateSymbol(symbol));
  auto edit = ClipEdit::Begin(*this, library_, who_, "label " + Ref(clip_id) + " " + symbol);
  if (!edit) return edit.error();
  auto clip = edit->Current(clip_id, expected_version);
  if (!clip) return clip.error();
  const std::string status = confirm ? kConfirmed : clip->status;
  MOGRA_TRY(edit->Update(clip_id, "symbol = ?2, status = ?3, confidence = NULL",
                         [&](sql::Statement& s) { s.Bind(2, symbol).Bind(3, status); }));
  MOGRA_TRY(edit->Commit());
  return Get(clip_id);
}

Result<std::vector<Clip>> ClipStore::Confirm(const std::vector<int64_t>& clip_ids) {
  auto edit = ClipEdit::Begin(*this, library_, who_,
                              "confirm " + std::to_string(clip_ids.size()) + " clip(s)");
  if (!edit) return edit.error();
  for (int64_t id : clip_ids) {
    auto clip = edit->Current(id, std::nullopt);
    if (!clip) return clip.error();
    if (clip->status == kConfirmed) continue;
    MOGRA_TRY(edit->Update(id, "status = 'confirmed'", [](sql::Statement&) {}));
  }
  MOGRA_TRY(edit->Commit());
  std::vector<Clip> clips;
  for (int64_t id : clip_ids) {
    auto clip = Get(id);
    if (!clip) return clip.error();
    clips.push_back(std::move(*clip));
  }
  return clips;
}

Result<size_t> ClipStore::ApplyProposals(const std::vector<Proposal>& proposals,
                                         const std::string& command) {
  for (const Proposal& p : proposals) MOGRA_TRY(ValidateSymbol(p.symbol));
  auto edit = ClipEdit::Begin(*this, library_, who_, command);
  if (!edit) return edit.error();
  size_t changed = 0;
  for (const Proposal& p : proposals) {
    auto clip = edit->Current(p.clip_id, std::nullopt);
    if (!clip) return clip.error();
    if (clip->status == kConfirmed) continue;
    if (clip->symbol == p.symbol && clip->confidence &&
        std::abs(*clip->confidence - p.confidence) < 1e-9)
      continue;
    MOGRA_TRY(edit->Update(p.clip_id, "symbol = ?2, confidence = ?3", [&](sql::Statement& s) {
      s.Bind(2, p.symbol).Bind(3, std::clamp(p.confidence, 0.0, 1.0));
    }));
    ++changed;
  }
  MOGRA_TRY(edit->Commit());
  return changed;
}

Result<std::vector<Clip>> ClipStore::ConfirmAbove(double confidence) {
  auto query = library_.connection().Prepare(
      "SELECT id FROM clips WHERE status = 'proposed' AND confidence IS NOT NULL AND confidence >= "
      "? ORDER BY id");
  if (!query) return query.error();
  query->Bind(1, confidence);
  std::vector<int64_t> ids;
  for (;;) {
    auto row = query->Step();
    if (!row) return row.error();
    if (!*row) break;
    ids.push_back(query->Int(0));
  }
  return Confirm(ids);
}

Result<std::pair<Clip, Clip>> ClipStore::Split(int64_t clip_id, uint32_t frame,
                                               std::optional<int64_t> expected_version) {
  auto edit = ClipEdit::Begin(*this, library_, who_,
                              "clip split " + Ref(clip_id) + " " + std::to_string(frame));
  if (!edit) return edit.error();
  auto clip = edit->Current(clip_id, expected_version);
  if (!clip) return clip.error();
  if (frame <= clip->first || frame >= clip->end) {
    return MakeError(ErrorCode::kInvalidInput, "split frame " + std::to_string(frame) +
                                                   " must be inside " + Ref(clip_id) + " (" +
                                                   std::to_string(clip->first) + ", " +
                                                   std::to_string(clip->end) + ")");
  }
  MOGRA_TRY(edit->Update(clip_id, "end_frame = ?2",
                         [&](sql::Statement& s) { s.Bind(2, static_cast<int64_t>(frame)); }));
  auto second = edit->Insert(CopyLabels(*clip, frame, clip->end));
  if (!second) return second.error();
  MOGRA_TRY(edit->Commit());
  auto a = Get(clip_id);
  auto b = Get(*second);
  if (!a) return a.error();
  if (!b) return b.error();
  return std::make_pair(std::move(*a), std::move(*b));
}

Result<Clip> ClipStore::Merge(int64_t clip_a, int64_t clip_b) {
  auto edit =
      ClipEdit::Begin(*this, library_, who_, "clip merge " + Ref(clip_a) + " " + Ref(clip_b));
  if (!edit) return edit.error();
  auto a = edit->Current(clip_a, std::nullopt);
  auto b = edit->Current(clip_b, std::nullopt);
  if (!a) return a.error();
  if (!b) return b.error();
  if (clip_a == clip_b || a->take_id != b->take_id || a->symbol != b->symbol ||
      std::max(a->first, b->first) > std::min(a->end, b->end)) {
    return MakeError(ErrorCode::kInvalidInput,
                     "only two adjacent or overlapping clips of one take and one symbol "
                     "can merge: " +
                         Ref(clip_a) + " is " + a->symbol + " [" + std::to_string(a->first) + ", " +
                         std::to_string(a->end) + "), " + Ref(clip_b) + " is " + b->symbol + " [" +
                         std::to_string(b->first) + ", " + std::to_string(b->end) + ")");
  }
  const uint32_t first = std::min(a->first, b->first), end = std::max(a->end, b->end);
  MOGRA_TRY(edit->Delete(Entity::kClip, clip_b));
  MOGRA_TRY(edit->Update(clip_a, "first_frame = ?2, end_frame = ?3", [&](sql::Statement& s) {
    s.Bind(2, static_cast<int64_t>(first)).Bind(3, static_cast<int64_t>(end));
  }));
  MOGRA_TRY(edit->Commit());
  return Get(clip_a);
}

Result<Clip> ClipStore::Trim(int64_t clip_id, uint32_t first, uint32_t end,
                             std::optional<int64_t> expected_version) {
  auto edit = ClipEdit::Begin(
      *this, library_, who_,
      "clip trim " + Ref(clip_id) + " " + std::to_string(first) + " " + std::to_string(end));
  if (!edit) return edit.error();
  auto clip = edit->Current(clip_id, expected_version);
  if (!clip) return clip.error();
  MOGRA_TRY(ValidateRange(library_, clip->take_id, first, end));
  MOGRA_TRY(edit->Update(clip_id, "first_frame = ?2, end_frame = ?3", [&](sql::Statement& s) {
    s.Bind(2, static_cast<int64_t>(first)).Bind(3, static_cast<int64_t>(end));
  }));
  MOGRA_TRY(edit->Commit());
  return Get(clip_id);
}

Status ClipStore::Remove(int64_t clip_id, std::optional<int64_t> expected_version) {
  auto edit = ClipEdit::Begin(*this, library_, who_, "clip rm " + Ref(clip_id));
  if (!edit) return edit.error();
  auto clip = edit->Current(clip_id, expected_version);
  if (!clip) return clip.error();
  MOGRA_TRY(edit->Delete(Entity::kClip, clip_id));
  return edit->Commit();
}

Result<SegmentResult> ClipStore::ReplaceProposed(int64_t take_id, const std::vector<NewClip>& clips,
                                                 const std::string& command) {
  for (const NewClip& clip : clips) MOGRA_TRY(ValidateNew(library_, clip));
  auto edit = ClipEdit::Begin(*this, library_, who_, command);
  if (!edit) return edit.error();
  ClipQuery query;
  query.take_id = take_id;
  auto existing = Find(query);
  if (!existing) return existing.error();
  SegmentResult result;
  std::vector<const Clip*> confirmed;
  for (const Clip& clip : *existing) {
    if (clip.status == kConfirmed) {
      confirmed.push_back(&clip);
      continue;
    }
    MOGRA_TRY(edit->Delete(Entity::kClip, clip.id));
    ++result.removed_proposed;
  }
  result.kept_confirmed = confirmed.size();
  for (const NewClip& clip : clips) {
    const bool overlaps = std::any_of(confirmed.begin(), confirmed.end(), [&](const Clip* c) {
      return clip.first < c->end && c->first < clip.end;
    });
    if (overlaps) {
      ++result.skipped_overlapping;
      continue;
    }
    auto id = edit->Insert(clip);
    if (!id) return id.error();
    ++result.added;
  }
  MOGRA_TRY(edit->Commit());
  return result;
}

Result<Event> ClipStore::AddEvent(int64_t take_id, uint32_t frame, const std::string& kind,
                                  const std::optional<std::string>& origin) {
  MOGRA_TRY(ValidateSymbol(kind));
  MOGRA_TRY(ValidateRange(library_, take_id, frame, frame + 1));
  auto edit = ClipEdit::Begin(*this, library_, who_, "event add " + kind);
  if (!edit) return edit.error();
  auto insert = library_.connection().Prepare(
      "INSERT INTO events (take_id, frame, kind, origin) VALUES (?, ?, ?, ?)");
  if (!insert) return insert.error();
  MOGRA_TRY(insert->Bind(1, take_id)
                .Bind(2, static_cast<int64_t>(frame))
                .Bind(3, kind)
                .Bind(4, origin)
                .Run());
  const int64_t id = library_.connection().LastInsertId();
  MOGRA_TRY(edit->batch().LogInsert(Entity::kEvent, id));
  MOGRA_TRY(edit->Commit());
  return Event{id, take_id, frame, kind, origin};
}

Result<size_t> ClipStore::ReplaceEvents(int64_t take_id, const std::vector<std::string>& kinds,
                                        const std::vector<Event>& events,
                                        const std::string& command) {
  auto edit = ClipEdit::Begin(*this, library_, who_, command);
  if (!edit) return edit.error();
  auto old = EventsOf(take_id);
  if (!old) return old.error();
  for (const Event& event : *old) {
    if (std::find(kinds.begin(), kinds.end(), event.kind) != kinds.end()) {
      MOGRA_TRY(edit->Delete(Entity::kEvent, event.id));
    }
  }
  auto insert = library_.connection().Prepare(
      "INSERT INTO events (take_id, frame, kind, origin) VALUES (?, ?, ?, ?)");
  if (!insert) return insert.error();
  for (const Event& event : events) {
    insert->Reset();
    MOGRA_TRY(insert->Bind(1, take_id)
                  .Bind(2, static_cast<int64_t>(event.frame))
                  .Bind(3, event.kind)
                  .Bind(4, event.origin)
                  .Run());
    MOGRA_TRY(edit->batch().LogInsert(Entity::kEvent, library_.connection().LastInsertId()));
  }
  MOGRA_TRY(edit->Commit());
  return events.size();
}

Result<std::vector<Event>> ClipStore::EventsOf(int64_t take_id, uint32_t first, uint32_t end) {
  auto query = library_.connection().Prepare(
      "SELECT id, take_id, frame, kind, origin FROM events WHERE take_id = ? AND frame >= ? AND "
      "frame < ? "
      "ORDER BY frame, id");
  if (!query) return query.error();
  query->Bind(1, take_id).Bind(2, static_cast<int64_t>(first)).Bind(3, static_cast<int64_t>(end));
  std::vector<Event> events;
  for (;;) {
    auto row = query->Step();
    if (!row) return row.error();
    if (!*row) return events;
    events.push_back({query->Int(0), query->Int(1), static_cast<uint32_t>(query->Int(2)),
                      query->Text(3), query->OptionalText(4)});
  }
}

Result<Relation> ClipStore::AddRelation(const Relation& relation) {
  MOGRA_TRY(ValidateSymbol(relation.kind));
  auto edit = ClipEdit::Begin(*this, library_, who_, "relate " + relation.kind);
  if (!edit) return edit.error();
  auto insert = library_.connection().Prepare(
      "INSERT INTO relations (kind, clip_a, clip_b, event_a, event_b, dt, rel_x, rel_z, "
      "rel_heading) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!insert) return insert.error();
  insert->Bind(1, relation.kind).Bind(2, relation.clip_a).Bind(3, relation.clip_b);
  relation.event_a ? (void)insert->Bind(4, *relation.event_a) : (void)insert->BindNull(4);
  relation.event_b ? (void)insert->Bind(5, *relation.event_b) : (void)insert->BindNull(5);
  insert->Bind(6, relation.dt)
      .Bind(7, relation.rel_x)
      .Bind(8, relation.rel_z)
      .Bind(9, relation.rel_heading);
  MOGRA_TRY(insert->Run());
  Relation out = relation;
  out.id = library_.connection().LastInsertId();
  MOGRA_TRY(edit->batch().LogInsert(Entity::kRelation, out.id));
  MOGRA_TRY(edit->Commit());
  return out;
}

Result<std::vector<Relation>> ClipStore::RelationsOf(int64_t clip_id) {
  auto query = library_.connection().Prepare(
      "SELECT id, kind, clip_a, clip_b, event_a, event_b, dt, rel_x, rel_z, rel_heading FROM "
      "relations "
      "WHERE clip_a = ?1 OR clip_b = ?1 ORDER BY id");
  if (!query) return query.error();
  query->Bind(1, clip_id);
  std::vector<Relation> relations;
  for (;;) {
    auto row = query->Step();
    if (!row) return row.error();
    if (!*row) return relations;
    Relation r;
    r.id = query->Int(0);
    r.kind = query->Text(1);
    r.clip_a = query->Int(2);
    r.clip_b = query->Int(3);
    if (!query->IsNull(4)) r.event_a = query->Int(4);
    if (!query->IsNull(5)) r.event_b = query->Int(5);
    r.dt = query->Real(6);
    r.rel_x = query->Real(7);
    r.rel_z = query->Real(8);
    r.rel_heading = query->Real(9);
    relations.push_back(r);
  }
}

Result<std::pair<uint32_t, std::optional<int64_t>>> RelationEventFrame(ClipStore& store,
                                                                       const Clip& clip,
                                                                       int64_t given) {
  auto events = store.EventsOf(clip.take_id, clip.first, clip.end);
  if (!events) return events.error();
  if (given >= 0) {
    if (given < clip.first || given >= clip.end) {
      return MakeError(ErrorCode::kInvalidInput, "frame " + std::to_string(given) +
                                                     " is outside clip:" + std::to_string(clip.id) +
                                                     " [" + std::to_string(clip.first) + ", " +
                                                     std::to_string(clip.end) + ")");
    }
    for (const Event& e : *events) {
      if (e.frame == given) return std::make_pair(e.frame, std::optional<int64_t>(e.id));
    }
    return std::make_pair(static_cast<uint32_t>(given), std::optional<int64_t>());
  }
  for (const Event& e : *events) {
    if (e.kind.rfind("contact_", 0) != 0 && e.kind.rfind("lift_", 0) != 0) {
      return std::make_pair(e.frame, std::optional<int64_t>(e.id));
    }
  }
  return std::make_pair(clip.first, std::optional<int64_t>());
}

}  // namespace mogra
