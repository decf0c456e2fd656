#include "db/clip_edit.h"

#include "core/label_choice.h"

#include <nlohmann/json.hpp>

namespace mogra {
namespace {

Result<int64_t> InsertClip(sql::Connection& db, const NewClip& clip,
                           const std::optional<std::string>& track) {
  auto insert = db.Prepare(
      "INSERT INTO clips (take_id, first_frame, end_frame, symbol, status, confidence, performer, "
      "tags, origin, annotator) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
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
  insert->Bind(10, track);
  MOGRA_TRY(insert->Run());
  return db.LastInsertId();
}

}  // namespace

ClipStore::ClipStore(Library& library, std::string who, std::optional<std::string> track)
    : library_(library), who_(std::move(who)), track_(std::move(track)) {}
ClipStore::~ClipStore() = default;
ClipStore::ClipStore(ClipStore&&) noexcept = default;

Result<ClipStore::Command> ClipStore::BeginCommand(const std::string& command) {
  if (command_)
    return MakeError(ErrorCode::kInternal, "a command is already open on this ClipStore");
  auto transaction = sql::Transaction::Begin(library_.connection());
  if (!transaction) return transaction.error();
  auto batch = EditBatch::Begin(library_.connection(), who_, command);
  if (!batch) return batch.error();
  command_ = std::make_unique<OpenCommand>(OpenCommand{std::move(*transaction), *batch});
  return Command(this);
}

ClipStore::Command::Command(Command&& other) noexcept
    : store_(std::exchange(other.store_, nullptr)) {}

ClipStore::Command::~Command() {
  if (store_) store_->command_.reset();  // the transaction rolls back
}

Status ClipStore::Command::Commit() {
  if (!store_ || !store_->command_)
    return MakeError(ErrorCode::kInternal, "the command is not open");
  std::unique_ptr<OpenCommand> open = std::move(store_->command_);
  store_ = nullptr;
  if (open->batch.entries() == 0) return Status::Ok();  // nothing changed: no batch is left
  return open->transaction.Commit();
}

Result<ClipEdit> ClipEdit::Begin(ClipStore& store, const std::string& command) {
  sql::Connection& db = store.library_.connection();
  if (store.command_) {
    auto savepoint = sql::Savepoint::Begin(db);
    if (!savepoint) return savepoint.error();
    return ClipEdit(store, sql::Transaction(), std::nullopt, std::move(*savepoint),
                    store.command_->batch.entries());
  }
  auto transaction = sql::Transaction::Begin(db);
  if (!transaction) return transaction.error();
  auto batch = EditBatch::Begin(db, store.who_, command);
  if (!batch) return batch.error();
  return ClipEdit(store, std::move(*transaction), *batch, sql::Savepoint(), 0);
}

ClipEdit::~ClipEdit() {
  if (done_) return;
  // Rolled back (the savepoint's or transaction's destructor does it): what it logged is gone.
  if (savepoint_.held() && store_->command_)
    store_->command_->batch.ForgetEntriesAfter(entries_before_);
}

EditBatch& ClipEdit::batch() {
  return own_batch_ ? *own_batch_ : store_->command_->batch;
}

Status ClipEdit::Commit() {
  done_ = true;
  if (savepoint_.held()) {
    if (batch().entries() == entries_before_) return Status::Ok();  // nothing: rolled back with it
    return savepoint_.Release();
  }
  if (own_batch_->entries() == 0) return Status::Ok();  // nothing changed: no batch is left
  return transaction_.Commit();
}

std::string ClipEdit::UpdateSql(Entity entity, const std::string& assignments) {
  std::string sql = std::string("UPDATE ") + (entity == Entity::kClip    ? "clips"
                                              : entity == Entity::kEvent ? "events"
                                                                         : "relations");
  sql += " SET " + assignments + ", row_version = row_version + 1";
  if (entity == Entity::kClip) sql += ", updated_at = strftime('%Y-%m-%dT%H:%M:%fZ','now')";
  return sql + " WHERE id = ?1";
}

Result<Clip> ClipEdit::Current(int64_t clip_id, std::optional<int64_t> expected_version) {
  auto clip = store_->Get(clip_id);
  if (!clip) return clip.error();
  if (clip->annotator != store_->track_) {
    // Another annotator's clip: editing it would overwrite their labels.
    return MakeError(ErrorCode::kInvalidInput,
                     "clip:" + std::to_string(clip_id) + " is on the " +
                         TrackName(clip->annotator) + " track, not on the " +
                         TrackName(store_->track_) + " track you edit (--track " +
                         TrackName(clip->annotator) + " edits it)");
  }
  if (expected_version && *expected_version != clip->row_version) {
    return MakeError(ErrorCode::kConflict,
                     "clip:" + std::to_string(clip_id) +
                         " was changed by someone else (it is at version " +
                         std::to_string(clip->row_version) + ", you edited version " +
                         std::to_string(*expected_version) + "): reload it and retry");
  }
  return clip;
}

Result<int64_t> ClipEdit::Insert(const NewClip& clip) {
  auto id = InsertClip(db(), clip, store_->track_);
  if (!id) return id.error();
  MOGRA_TRY(batch().LogInsert(Entity::kClip, *id));
  return id;
}

Status ValidateWord(const std::string& word, const char* what) {
  if (word.empty() || word.find_first_of(" \t\r\n") != std::string::npos) {
    return MakeError(ErrorCode::kInvalidInput,
                     std::string(what) + " is one word, found '" + word + "'");
  }
  return Status::Ok();
}

Status CheckConfirmable(const std::string& symbol, const std::string& who) {
  if (!IsUndecidedLabel(symbol)) return Status::Ok();
  std::string choices;
  const std::vector<std::string> candidates = LabelCandidates(symbol);
  for (size_t i = 0; i < candidates.size(); ++i) {
    choices += (i == 0 ? "" : i + 1 == candidates.size() ? " or " : ", ") + candidates[i];
  }
  return MakeError(ErrorCode::kInvalidInput, who + " has the undecided label '" + symbol +
                                                 "': label it " + choices +
                                                 " to confirm it (an undecided label stays "
                                                 "proposed)");
}

Status ValidateRange(Library& library, int64_t take_id, uint32_t first, uint32_t end) {
  auto take = library.GetTake(take_id);
  if (!take) return take.error();
  const std::string ref = "take:" + std::to_string(take_id);
  const std::string frames = std::to_string(take->frames) + " frames";
  if (first >= end) {
    return MakeError(ErrorCode::kInvalidInput,
                     "frames [" + std::to_string(first) + ", " + std::to_string(end) +
                         ") are empty: the end must be after the first frame");
  }
  if (first >= take->frames) {
    return MakeError(
        ErrorCode::kInvalidInput,
        "frame " + std::to_string(first) + " is past the end of " + ref + " (" + frames + ")");
  }
  if (end > take->frames) {
    return MakeError(ErrorCode::kInvalidInput, "frames [" + std::to_string(first) + ", " +
                                                   std::to_string(end) + ") run past the end of " +
                                                   ref + " (" + frames + ": the last end is " +
                                                   std::to_string(take->frames) + ")");
  }
  return Status::Ok();
}

Status ValidateFrame(Library& library, int64_t take_id, uint32_t frame) {
  auto take = library.GetTake(take_id);
  if (!take) return take.error();
  if (frame >= take->frames) {
    return MakeError(ErrorCode::kInvalidInput,
                     "frame " + std::to_string(frame) +
                         " is past the end of take:" + std::to_string(take_id) + " (" +
                         std::to_string(take->frames) + " frames)");
  }
  return Status::Ok();
}

}  // namespace mogra
