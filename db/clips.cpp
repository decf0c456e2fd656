#include "db/clips.h"

#include "core/label_choice.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/json_nesting.h"
#include "db/annotation_log.h"
#include "db/clip_edit.h"

namespace mogra {
namespace {

constexpr const char* kClipColumns =
    "c.id, c.take_id, c.first_frame, c.end_frame, c.symbol, c.status, c.confidence, c.performer, "
    "c.tags, "
    "c.origin, c.row_version, c.created_at, c.updated_at, "
    "(SELECT t.performer FROM takes t WHERE t.id = c.take_id), c.annotator";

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
  clip.take_performer = row.OptionalText(13);
  clip.annotator = row.OptionalText(14);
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

Status ValidateNew(Library& library, const NewClip& clip) {
  MOGRA_TRY(ValidateWord(clip.symbol, "a symbol"));
  if (clip.status != kProposed && clip.status != kConfirmed) {
    return MakeError(ErrorCode::kInvalidInput,
                     "status is proposed or confirmed, found '" + clip.status + "'");
  }
  if (clip.confidence && !(*clip.confidence >= 0.0 && *clip.confidence <= 1.0)) {
    return MakeError(ErrorCode::kInvalidInput, "confidence must be within [0, 1]");
  }
  if (clip.status == kConfirmed) MOGRA_TRY(CheckConfirmable(clip.symbol, "the new clip"));
  return ValidateRange(library, clip.take_id, clip.first, clip.end);
}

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

Result<std::optional<std::string>> ParseTrack(const std::string& name) {
  if (name.empty() || name == kDefaultTrack) return std::optional<std::string>();
  MOGRA_TRY(ValidateWord(name, "a track (an annotator's name)"));
  return std::optional<std::string>(name);
}

std::string TrackName(const std::optional<std::string>& track) {
  return track ? *track : std::string(kDefaultTrack);
}

Result<std::vector<TrackUse>> ListTracks(Library& library) {
  auto query = library.connection().Prepare(
      "SELECT annotator, count(*), sum(status = 'confirmed'), count(DISTINCT take_id) FROM clips "
      "GROUP BY annotator ORDER BY annotator IS NOT NULL, annotator");
  if (!query) return query.error();
  std::vector<TrackUse> tracks;
  for (;;) {
    auto row = query->Step();
    if (!row) return row.error();
    if (!*row) break;
    tracks.push_back({query->OptionalText(0), static_cast<size_t>(query->Int(1)),
                      static_cast<size_t>(query->Int(2)), static_cast<size_t>(query->Int(3))});
  }
  if (tracks.empty() || tracks.front().annotator) tracks.insert(tracks.begin(), TrackUse{});
  return tracks;
}

Result<bool> HasLabelledClips(Library& library) {
  auto query = library.connection().Prepare(
      "SELECT EXISTS (SELECT 1 FROM clips WHERE symbol <> '' AND annotator IS NULL)");
  if (!query) return query.error();
  auto row = query->Step();
  if (!row) return row.error();
  return *row && query->Int(0) != 0;
}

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
  std::string sql =
      std::string("SELECT ") + kClipColumns + " FROM clips c WHERE c.annotator IS :track";
  if (q.symbol) sql += " AND c.symbol = :symbol";
  if (q.status) sql += " AND c.status = :status";
  if (q.performer) {
    sql +=
        " AND COALESCE(c.performer, (SELECT t.performer FROM takes t WHERE t.id = c.take_id)) = "
        ":performer";
  }
  if (q.take_id) sql += " AND c.take_id = :take";
  if (q.min_frames) sql += " AND c.end_frame - c.first_frame >= :min";
  if (q.max_frames) sql += " AND c.end_frame - c.first_frame <= :max";
  if (q.has_event) {
    sql +=
        " AND EXISTS (SELECT 1 FROM events e WHERE e.take_id = c.take_id AND e.kind = :event"
        " AND e.frame >= c.first_frame AND e.frame < c.end_frame)";
  }
  if (q.related) {
    sql +=
        " AND EXISTS (SELECT 1 FROM relations r WHERE r.kind = :related AND (r.clip_a = c.id OR "
        "r.clip_b = c.id))";
  }
  sql += " ORDER BY c.take_id, c.first_frame, c.id";
  auto query = library_.connection().Prepare(sql);
  if (!query) return query.error();
  int index = 1;  // parameters in the order they were added
  query->Bind(index++, track_);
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

Result<std::vector<ClipStore::SymbolUse>> ClipStore::Symbols() {
  auto query = library_.connection().Prepare(
      "SELECT symbol, count(*), sum(status = 'confirmed') FROM clips GROUP BY symbol ORDER BY "
      "symbol");
  if (!query) return query.error();
  std::vector<SymbolUse> symbols;
  for (;;) {
    auto row = query->Step();
    if (!row) return row.error();
    if (!*row) return symbols;
    symbols.push_back(
        {query->Text(0), static_cast<size_t>(query->Int(1)), static_cast<size_t>(query->Int(2))});
  }
}

Result<Clip> ClipStore::Add(const NewClip& clip) {
  MOGRA_TRY(ValidateNew(library_, clip));
  auto edit = ClipEdit::Begin(*this, "clip add take:" + std::to_string(clip.take_id) + " " +
                                         std::to_string(clip.first) + " " +
                                         std::to_string(clip.end) + " " + clip.symbol);
  if (!edit) return edit.error();
  auto id = edit->Insert(clip);
  if (!id) return id.error();
  MOGRA_TRY(edit->Commit());
  return Get(*id);
}

Result<Clip> ClipStore::Label(int64_t clip_id, const std::string& symbol, bool confirm,
                              std::optional<int64_t> expected_version) {
  MOGRA_TRY(ValidateWord(symbol, "a symbol"));
  if (confirm) MOGRA_TRY(CheckConfirmable(symbol, Ref(clip_id)));
  auto edit = ClipEdit::Begin(
      *this, "label " + Ref(clip_id) + " " + symbol + (confirm ? " --confirm" : ""));
  if (!edit) return edit.error();
  auto clip = edit->Current(clip_id, expected_version);
  if (!clip) return clip.error();
  const std::string status = confirm ? kConfirmed : clip->status;
  if (clip->symbol == symbol && clip->status == status && !clip->confidence)
    return clip;  // nothing to change
  MOGRA_TRY(edit->Update(clip_id, "symbol = ?2, status = ?3, confidence = NULL",
                         [&](sql::Statement& s) { s.Bind(2, symbol).Bind(3, status); }));
  MOGRA_TRY(edit->Commit());
  return Get(clip_id);
}

Result<ConfirmResult> ClipStore::Confirm(const std::vector<ClipAtVersion>& clips) {
  auto edit = ClipEdit::Begin(*this, clips.size() == 1
                                         ? "confirm " + Ref(clips[0].id)
                                         : "confirm " + std::to_string(clips.size()) + " clips");
  if (!edit) return edit.error();
  ConfirmResult result;
  for (const ClipAtVersion& wanted : clips) {
    auto clip = edit->Current(wanted.id, wanted.version);
    if (!clip) return clip.error();
    if (clip->status == kConfirmed) continue;
    MOGRA_TRY(CheckConfirmable(clip->symbol, Ref(wanted.id)));
    MOGRA_TRY(edit->Update(wanted.id, "status = 'confirmed'", [](sql::Statement&) {}));
    ++result.newly_confirmed;
  }
  MOGRA_TRY(edit->Commit());
  for (const ClipAtVersion& wanted : clips) {
    auto clip = Get(wanted.id);
    if (!clip) return clip.error();
    result.clips.push_back(std::move(*clip));
  }
  return result;
}

Result<size_t> ClipStore::ApplyProposals(const std::vector<Proposal>& proposals,
                                         const std::string& command) {
  for (const Proposal& p : proposals) MOGRA_TRY(ValidateWord(p.symbol, "a symbol"));
  auto edit = ClipEdit::Begin(*this, command);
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

Result<ConfirmResult> ClipStore::ConfirmAbove(double confidence) {
  auto query = library_.connection().Prepare(
      "SELECT id, symbol FROM clips WHERE status = 'proposed' AND confidence IS NOT NULL AND "
      "confidence >= ? AND annotator IS ? ORDER BY id");
  if (!query) return query.error();
  query->Bind(1, confidence).Bind(2, track_);
  std::vector<ClipAtVersion> ids;
  for (;;) {
    auto row = query->Step();
    if (!row) return row.error();
    if (!*row) break;
    // An undecided label stays proposed whatever its confidence (CheckConfirmable).
    if (IsUndecidedLabel(query->Text(1))) continue;
    ids.push_back({query->Int(0), std::nullopt});
  }
  return Confirm(ids);
}

Result<std::pair<Clip, Clip>> ClipStore::Split(int64_t clip_id, uint32_t frame,
                                               std::optional<int64_t> expected_version) {
  auto edit = ClipEdit::Begin(*this, "clip split " + Ref(clip_id) + " " + std::to_string(frame));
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
  auto edit = ClipEdit::Begin(*this, "clip merge " + Ref(clip_a) + " " + Ref(clip_b));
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
      *this, "clip trim " + Ref(clip_id) + " " + std::to_string(first) + " " + std::to_string(end));
  if (!edit) return edit.error();
  auto clip = edit->Current(clip_id, expected_version);
  if (!clip) return clip.error();
  MOGRA_TRY(ValidateRange(library_, clip->take_id, first, end));
  if (clip->first == first && clip->end == end) return clip;  // nothing to change
  MOGRA_TRY(edit->Update(clip_id, "first_frame = ?2, end_frame = ?3", [&](sql::Statement& s) {
    s.Bind(2, static_cast<int64_t>(first)).Bind(3, static_cast<int64_t>(end));
  }));
  MOGRA_TRY(edit->Commit());
  return Get(clip_id);
}

Status ClipStore::Remove(int64_t clip_id, std::optional<int64_t> expected_version) {
  auto edit = ClipEdit::Begin(*this, "clip rm " + Ref(clip_id));
  if (!edit) return edit.error();
  auto clip = edit->Current(clip_id, expected_version);
  if (!clip) return clip.error();
  MOGRA_TRY(edit->Delete(Entity::kClip, clip_id));
  return edit->Commit();
}

namespace {

// Whether [first, end) lies inside the union of `ranges` (sorted by first).
bool Covered(uint32_t first, uint32_t end,
             const std::vector<std::pair<uint32_t, uint32_t>>& ranges) {
  uint32_t reached = first;
  for (const auto& [a, b] : ranges) {
    if (a > reached) break;
    reached = std::max(reached, b);
    if (reached >= end) return true;
  }
  return reached >= end;
}

// What a restated clip may change. Not the origin: who first made a clip stays on it.
bool SameFields(const Clip& clip, const NewClip& row) {
  return clip.status == row.status && clip.confidence == row.confidence &&
         clip.performer == row.performer && clip.tags == row.tags;
}

}  // namespace

Result<SegmentResult> ClipStore::ReplaceProposed(int64_t take_id, const std::vector<NewClip>& clips,
                                                 const std::string& command, SegmentMode mode) {
  for (const NewClip& clip : clips) {
    MOGRA_TRY(ValidateNew(library_, clip));
    if (clip.take_id != take_id) {
      return MakeError(ErrorCode::kInvalidInput,
                       "a clip of take:" + std::to_string(clip.take_id) +
                           " among the clips for take:" + std::to_string(take_id));
    }
  }
  auto edit = ClipEdit::Begin(*this, command);
  if (!edit) return edit.error();
  ClipQuery query;
  query.take_id = take_id;
  auto existing = Find(query);
  if (!existing) return existing.error();
  SegmentResult result;
  std::vector<const Clip*> confirmed;
  for (const Clip& clip : *existing) {
    if (clip.status == kConfirmed) confirmed.push_back(&clip);
  }
  result.kept_confirmed = confirmed.size();
  std::vector<bool> matched(existing->size(), false);  // an earlier clip that a new one restates
  std::vector<const NewClip*> to_add;
  std::vector<std::pair<uint32_t, uint32_t>> covered;  // frames the new clips now hold
  for (const NewClip& clip : clips) {
    auto same = std::find_if(existing->begin(), existing->end(), [&](const Clip& c) {
      return c.first == clip.first && c.end == clip.end && c.symbol == clip.symbol;
    });
    if (same != existing->end()) {
      matched[static_cast<size_t>(same - existing->begin())] = true;
      covered.emplace_back(clip.first, clip.end);
      if (same->status == kConfirmed || SameFields(*same, clip)) {
        ++result.unchanged;
        continue;
      }
      MOGRA_TRY(edit->Update(same->id, "status = ?2, confidence = ?3, performer = ?4, tags = ?5",
                             [&](sql::Statement& s) {
                               s.Bind(2, clip.status);
                               clip.confidence ? (void)s.Bind(3, *clip.confidence)
                                               : (void)s.BindNull(3);
                               s.Bind(4, clip.performer).Bind(5, nlohmann::json(clip.tags).dump());
                             }));
      ++result.updated;
      continue;
    }
    const bool overlaps = std::any_of(confirmed.begin(), confirmed.end(), [&](const Clip* c) {
      return clip.first < c->end && c->first < clip.end;
    });
    if (overlaps) {
      ++result.skipped_overlapping;
      continue;
    }
    to_add.push_back(&clip);
    covered.emplace_back(clip.first, clip.end);
  }
  std::sort(covered.begin(), covered.end());
  for (size_t i = 0; i < existing->size(); ++i) {
    const Clip& clip = (*existing)[i];
    if (clip.status == kConfirmed || matched[i]) continue;
    if (mode == SegmentMode::kKeepUncovered && !Covered(clip.first, clip.end, covered)) {
      ++result.kept_proposed;
      continue;
    }
    MOGRA_TRY(edit->Delete(Entity::kClip, clip.id));
    ++result.removed_proposed;
  }
  for (const NewClip* clip : to_add) {
    auto id = edit->Insert(*clip);
    if (!id) return id.error();
    ++result.added;
  }
  MOGRA_TRY(edit->Commit());
  return result;
}

}  // namespace mogra
