// Reciprocal relations of ClipStore: kind, two different clips, the frames they are measured at.
#include "db/clip_edit.h"

namespace mogra {
namespace {

constexpr const char* kRelationColumns =
    "id, kind, clip_a, clip_b, event_a, event_b, frame_a, frame_b, dt, rel_x, rel_z, rel_heading";

std::string RelationRef(int64_t id) {
  return "relation:" + std::to_string(id);
}

Result<std::vector<Relation>> ReadRelations(sql::Statement& query) {
  std::vector<Relation> relations;
  for (;;) {
    auto row = query.Step();
    if (!row) return row.error();
    if (!*row) return relations;
    Relation r;
    r.id = query.Int(0);
    r.kind = query.Text(1);
    r.clip_a = query.Int(2);
    r.clip_b = query.Int(3);
    if (!query.IsNull(4)) r.event_a = query.Int(4);
    if (!query.IsNull(5)) r.event_b = query.Int(5);
    if (!query.IsNull(6)) r.frame_a = static_cast<uint32_t>(query.Int(6));
    if (!query.IsNull(7)) r.frame_b = static_cast<uint32_t>(query.Int(7));
    r.dt = query.Real(8);
    r.rel_x = query.Real(9);
    r.rel_z = query.Real(10);
    r.rel_heading = query.Real(11);
    relations.push_back(r);
  }
}

// The frame of an anchor: the one given, else its event's; the event must lie inside the clip.
Result<std::optional<uint32_t>> AnchorFrame(ClipStore& store, const Clip& clip,
                                            std::optional<int64_t> event,
                                            std::optional<uint32_t> frame) {
  if (!event) return frame;
  auto found = store.GetEvent(*event);
  if (!found) return found.error();
  if (found->take_id != clip.take_id || found->frame < clip.first || found->frame >= clip.end) {
    return MakeError(ErrorCode::kInvalidInput,
                     "event:" + std::to_string(*event) + " (frame " + std::to_string(found->frame) +
                         " of take:" + std::to_string(found->take_id) +
                         ") is not inside clip:" + std::to_string(clip.id) + " [" +
                         std::to_string(clip.first) + ", " + std::to_string(clip.end) + ")");
  }
  return frame ? frame : std::optional<uint32_t>(found->frame);
}

}  // namespace

Result<Relation> ClipStore::AddRelation(const Relation& relation) {
  MOGRA_TRY(ValidateWord(relation.kind, "a relation kind"));
  const std::string a_ref = "clip:" + std::to_string(relation.clip_a);
  if (relation.clip_a == relation.clip_b) {
    return MakeError(
        ErrorCode::kInvalidInput,
        a_ref + " cannot be related to itself: a relation links two different clips (the " +
            relation.kind + " pair: A, then its partner B)");
  }
  auto edit = ClipEdit::Begin(
      *this, "relate " + a_ref + " clip:" + std::to_string(relation.clip_b) + " " + relation.kind);
  if (!edit) return edit.error();
  // Both on this store's track: a relation links clips of one annotator.
  auto a = edit->Current(relation.clip_a, std::nullopt);
  if (!a) return a.error();
  auto b = edit->Current(relation.clip_b, std::nullopt);
  if (!b) return b.error();
  MOGRA_TRY(CheckRelationTakes(library_, *a, *b));
  Relation out = relation;
  auto frame_a = AnchorFrame(*this, *a, relation.event_a, relation.frame_a);
  if (!frame_a) return frame_a.error();
  auto frame_b = AnchorFrame(*this, *b, relation.event_b, relation.frame_b);
  if (!frame_b) return frame_b.error();
  out.frame_a = *frame_a;
  out.frame_b = *frame_b;
  auto same = edit->db().Prepare(
      "SELECT id FROM relations WHERE kind = ? AND clip_a = ? AND clip_b = ? LIMIT 1");
  if (!same) return same.error();
  same->Bind(1, relation.kind).Bind(2, relation.clip_a).Bind(3, relation.clip_b);
  auto found = same->Step();
  if (!found) return found.error();
  if (*found) {
    return MakeError(ErrorCode::kAlreadyExists, a_ref +
                                                    " and clip:" + std::to_string(relation.clip_b) +
                                                    " are already related by " + relation.kind +
                                                    " (" + RelationRef(same->Int(0)) + ")");
  }
  auto insert = edit->db().Prepare(
      "INSERT INTO relations (kind, clip_a, clip_b, event_a, event_b, frame_a, frame_b, dt, rel_x, "
      "rel_z, "
      "rel_heading) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!insert) return insert.error();
  insert->Bind(1, out.kind).Bind(2, out.clip_a).Bind(3, out.clip_b);
  out.event_a ? (void)insert->Bind(4, *out.event_a) : (void)insert->BindNull(4);
  out.event_b ? (void)insert->Bind(5, *out.event_b) : (void)insert->BindNull(5);
  out.frame_a ? (void)insert->Bind(6, static_cast<int64_t>(*out.frame_a))
              : (void)insert->BindNull(6);
  out.frame_b ? (void)insert->Bind(7, static_cast<int64_t>(*out.frame_b))
              : (void)insert->BindNull(7);
  insert->Bind(8, out.dt).Bind(9, out.rel_x).Bind(10, out.rel_z).Bind(11, out.rel_heading);
  MOGRA_TRY(insert->Run());
  out.id = edit->db().LastInsertId();
  MOGRA_TRY(edit->batch().LogInsert(Entity::kRelation, out.id));
  MOGRA_TRY(edit->Commit());
  return out;
}

Result<Relation> ClipStore::GetRelation(int64_t relation_id) {
  auto query = library_.connection().Prepare(std::string("SELECT ") + kRelationColumns +
                                             " FROM relations WHERE id = ?");
  if (!query) return query.error();
  query->Bind(1, relation_id);
  auto relations = ReadRelations(*query);
  if (!relations) return relations.error();
  if (relations->empty()) return MakeError(ErrorCode::kNotFound, "no " + RelationRef(relation_id));
  return relations->front();
}

Result<std::vector<Relation>> ClipStore::RelationsOf(int64_t clip_id) {
  auto query =
      library_.connection().Prepare(std::string("SELECT ") + kRelationColumns +
                                    " FROM relations WHERE clip_a = ?1 OR clip_b = ?1 ORDER BY id");
  if (!query) return query.error();
  query->Bind(1, clip_id);
  return ReadRelations(*query);
}

Status ClipStore::RemoveRelation(int64_t relation_id) {
  auto edit = ClipEdit::Begin(*this, "relation rm " + RelationRef(relation_id));
  if (!edit) return edit.error();
  if (auto relation = GetRelation(relation_id); !relation) return relation.error();
  MOGRA_TRY(edit->Delete(Entity::kRelation, relation_id));
  return edit->Commit();
}

Status CheckRelationTakes(Library& library, const Clip& a, const Clip& b) {
  if (a.take_id == b.take_id) return {};
  auto take_a = library.GetTake(a.take_id);
  if (!take_a) return take_a.error();
  auto take_b = library.GetTake(b.take_id);
  if (!take_b) return take_b.error();
  if (take_a->session && take_a->session == take_b->session) return {};
  auto session_of = [](const TakeRecord& take) {
    return take.session ? "session '" + *take.session + "'" : std::string("no session");
  };
  return MakeError(ErrorCode::kInvalidInput,
                   "clips of different takes must belong to one session: clip:" +
                       std::to_string(a.id) + " is in take:" + std::to_string(a.take_id) + " (" +
                       session_of(*take_a) + "), clip:" + std::to_string(b.id) +
                       " in take:" + std::to_string(b.take_id) + " (" + session_of(*take_b) + ")");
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
