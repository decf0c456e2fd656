// One mutating ClipStore call (internal to db/): the transaction it runs in, the annotation-log
// batch its changes go to, and the row helpers that log every change.
//
// Alone, a call is its own transaction and batch. Inside an open ClipStore::Command it is a
// savepoint of the command's transaction and writes to the command's batch. Either way a call
// that logged nothing leaves nothing: its batch is rolled back with it (no batch, no version
// bump: confirming a confirmed clip is not an edit).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "core/result.h"
#include "db/annotation_log.h"
#include "db/clips.h"
#include "db/sqlite.h"

namespace mogra {

struct ClipStore::OpenCommand {
  sql::Transaction transaction;
  EditBatch batch;
};

class ClipEdit {
 public:
  static Result<ClipEdit> Begin(ClipStore& store, const std::string& command);
  ClipEdit(ClipEdit&& other) noexcept
      : store_(other.store_),
        transaction_(std::move(other.transaction_)),
        own_batch_(other.own_batch_),
        savepoint_(std::move(other.savepoint_)),
        entries_before_(other.entries_before_),
        done_(std::exchange(other.done_, true)) {}
  ClipEdit(const ClipEdit&) = delete;
  ClipEdit& operator=(const ClipEdit&) = delete;
  ClipEdit& operator=(ClipEdit&&) = delete;
  ~ClipEdit();

  // The clip as it is now; kConflict when `expected_version` is given and is not its version.
  Result<Clip> Current(int64_t clip_id, std::optional<int64_t> expected_version);

  // UPDATE <entity's table> SET <assignments>, row_version + 1 [, updated_at] WHERE id = ?1,
  // logged; `bind` binds ?2… .
  template <class BindFn>
  Status Update(Entity entity, int64_t id, const std::string& assignments, BindFn bind) {
    auto before = batch().Snapshot(entity, id);
    if (!before) return before.error();
    auto update = db().Prepare(UpdateSql(entity, assignments));
    if (!update) return update.error();
    update->Bind(1, id);
    bind(*update);
    MOGRA_TRY(update->Run());
    return batch().LogUpdate(entity, id, *before);
  }
  template <class BindFn>
  Status Update(int64_t clip_id, const std::string& assignments, BindFn bind) {
    return Update(Entity::kClip, clip_id, assignments, bind);
  }

  Result<int64_t> Insert(const NewClip& clip);
  Status Delete(Entity entity, int64_t id) { return LoggedDelete(batch(), db(), entity, id); }

  EditBatch& batch();
  sql::Connection& db() { return store_->library_.connection(); }
  Library& library() { return store_->library_; }
  ClipStore& store() { return *store_; }

  // Makes the call's changes part of the database (or of the open command). A call that logged
  // nothing is rolled back instead, batch and all.
  Status Commit();

 private:
  ClipEdit(ClipStore& store, sql::Transaction transaction, std::optional<EditBatch> batch,
           sql::Savepoint savepoint, size_t entries_before)
      : store_(&store),
        transaction_(std::move(transaction)),
        own_batch_(batch),
        savepoint_(std::move(savepoint)),
        entries_before_(entries_before) {}
  static std::string UpdateSql(Entity entity, const std::string& assignments);

  ClipStore* store_;
  sql::Transaction transaction_;        // alone: the call's own transaction…
  std::optional<EditBatch> own_batch_;  // …and batch
  sql::Savepoint savepoint_;            // inside a Command (held)
  size_t entries_before_ = 0;           // the command batch's entries at the start
  bool done_ = false;
};

// Frame and range checks, shared by clips and events: messages name the take and its length.
Status ValidateRange(Library& library, int64_t take_id, uint32_t first, uint32_t end);
Status ValidateFrame(Library& library, int64_t take_id, uint32_t frame);
// A symbol or an event or relation kind: one word.
Status ValidateWord(const std::string& word, const char* what);
// An undecided label ("run/dash?", core/label_choice.h) stays proposed: kInvalidInput naming
// `who` (a clip ref or "the new clip") and the candidates to choose from.
Status CheckConfirmable(const std::string& symbol, const std::string& who);

}  // namespace mogra
