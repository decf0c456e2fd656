// Clips, events, relations: edits, the annotation log, undo and optimistic concurrency.
#include <gtest/gtest.h>

#include "db/annotation_log.h"
#include "db/clips.h"
#include "db/import.h"
#include "db/library.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

// Every annotation row, as text: two equal dumps are two equal states.
std::string DumpAnnotations(Library& library) {
  std::string dump;
  for (const char* sql :
       {"SELECT json_group_array(json_object('id', id, 'take', take_id, 'first', first_frame, "
        "'end', "
        "end_frame, 'symbol', symbol, 'status', status, 'confidence', confidence, 'performer', "
        "performer, 'tags', tags, 'origin', origin, 'version', row_version, 'created', created_at, "
        "'updated', updated_at)) FROM (SELECT * FROM clips ORDER BY id)",
        "SELECT json_group_array(json_object('id', id, 'take', take_id, 'frame', frame, 'kind', "
        "kind,"
        " 'version', row_version)) FROM (SELECT * FROM events ORDER BY id)",
        "SELECT json_group_array(json_object('id', id, 'kind', kind, 'a', clip_a, 'b', clip_b, "
        "'dt', "
        "dt, 'x', rel_x, 'z', rel_z, 'h', rel_heading)) FROM (SELECT * FROM relations ORDER BY "
        "id)"}) {
    auto query = library.connection().Prepare(sql);
    EXPECT_TRUE(query.ok());
    EXPECT_TRUE(query->Step().ok());
    dump += query->Text(0) + "\n";
  }
  return dump;
}

class ClipsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (dir_ / "lib.mogra").string();
    auto library = Library::Create(path_);
    ASSERT_TRUE(library.ok());
    library_.emplace(std::move(*library));
    test::WriteTextFile(dir_ / "walk.bvh", test::TinyBvh(100));
    ImportOptions options;
    options.inputs = {(dir_ / "walk.bvh").string()};
    auto report = ImportFiles(*library_, options);
    ASSERT_TRUE(report.ok() && report->imported == 1);
    take_ = report->files[0].take_ids[0];
    store_.emplace(*library_, "ana");
  }
  NewClip Walk(uint32_t first, uint32_t end, const char* status = kProposed) {
    NewClip clip;
    clip.take_id = take_;
    clip.first = first;
    clip.end = end;
    clip.symbol = "walk";
    clip.status = status;
    clip.confidence = 0.75;
    clip.tags = {"session-1", "with, comma"};
    return clip;
  }

  test::TempDir dir_;
  std::string path_;
  std::optional<Library> library_;
  std::optional<ClipStore> store_;
  int64_t take_ = 0;
};

TEST_F(ClipsTest, AddValidatesAndStores) {
  auto clip = store_->Add(Walk(10, 40));
  ASSERT_TRUE(clip.ok()) << clip.error().message;
  EXPECT_EQ(clip->frames(), 30u);
  EXPECT_EQ(clip->status, "proposed");
  EXPECT_EQ(clip->tags, (std::vector<std::string>{"session-1", "with, comma"}));
  EXPECT_EQ(clip->row_version, 1);
  auto past_end = store_->Add(Walk(90, 101));
  ASSERT_FALSE(past_end.ok());
  EXPECT_NE(past_end.error().message.find("run past the end of take:1 (100 frames"),
            std::string::npos)
      << past_end.error().message;
  NewClip bad = Walk(0, 5);
  bad.symbol = "two words";
  EXPECT_FALSE(store_->Add(bad).ok());
  bad = Walk(0, 5);
  bad.take_id = 99;
  EXPECT_EQ(store_->Add(bad).error().code, ErrorCode::kNotFound);
}

TEST_F(ClipsTest, SplitMergeTrimKeepLabels) {
  auto clip = store_->Add(Walk(10, 40));
  auto halves = store_->Split(clip->id, 25);
  ASSERT_TRUE(halves.ok()) << halves.error().message;
  EXPECT_EQ(halves->first.end, 25u);
  EXPECT_EQ(halves->second.first, 25u);
  EXPECT_EQ(halves->second.end, 40u);
  EXPECT_EQ(halves->second.tags, clip->tags);
  EXPECT_FALSE(store_->Split(clip->id, 10).ok());  // not strictly inside
  auto merged = store_->Merge(halves->first.id, halves->second.id);
  ASSERT_TRUE(merged.ok()) << merged.error().message;
  EXPECT_EQ(merged->first, 10u);
  EXPECT_EQ(merged->end, 40u);
  EXPECT_EQ(store_->Get(halves->second.id).error().code, ErrorCode::kNotFound);
  auto trimmed = store_->Trim(merged->id, 12, 38);
  ASSERT_TRUE(trimmed.ok());
  EXPECT_EQ(trimmed->frames(), 26u);
  auto other = store_->Add([&] {
    NewClip c = Walk(50, 60);
    c.symbol = "run";
    return c;
  }());
  EXPECT_FALSE(store_->Merge(trimmed->id, other->id).ok());  // not adjacent, other symbol
}

TEST_F(ClipsTest, QueryFilters) {
  auto a = store_->Add(Walk(0, 30));
  auto b = store_->Add(Walk(30, 50, kConfirmed));
  ASSERT_TRUE(store_->AddEvent(take_, 35, "contact_left").ok());
  ClipQuery query;
  query.status = kConfirmed;
  EXPECT_EQ(store_->Find(query)->size(), 1u);
  query = {};
  query.min_frames = 25;
  EXPECT_EQ(store_->Find(query)->size(), 1u);
  query = {};
  query.has_event = "contact_left";
  ASSERT_EQ(store_->Find(query)->size(), 1u);
  EXPECT_EQ(store_->Find(query)->front().id, b->id);
  Relation relation;
  relation.kind = "pass->catch";
  relation.clip_a = a->id;
  relation.clip_b = b->id;
  relation.dt = 0.4;
  ASSERT_TRUE(store_->AddRelation(relation).ok());
  query = {};
  query.related = "pass->catch";
  EXPECT_EQ(store_->Find(query)->size(), 2u);
}

TEST_F(ClipsTest, EveryChangeIsLoggedAndTheLogIsAppendOnly) {
  auto clip = store_->Add(Walk(0, 30));
  ASSERT_TRUE(store_->Label(clip->id, "run", true).ok());
  auto log = ReadAnnotationLog(library_->connection(), 10);
  ASSERT_TRUE(log.ok());
  ASSERT_EQ(log->size(), 2u);
  EXPECT_EQ((*log)[0].action, "update");
  EXPECT_EQ((*log)[0].who, "ana");
  EXPECT_NE((*log)[0].old_value->find("\"symbol\":\"walk\""), std::string::npos);
  EXPECT_NE((*log)[0].new_value->find("\"symbol\":\"run\""), std::string::npos);
  EXPECT_EQ((*log)[1].action, "insert");
  EXPECT_FALSE(library_->connection().Exec("DELETE FROM annotation_log").ok());
  EXPECT_FALSE(library_->connection().Exec("UPDATE annotation_log SET who = 'x'").ok());
}

TEST_F(ClipsTest, UndoRestoresTheExactPreviousState) {
  auto a = store_->Add(Walk(0, 30));
  auto b = store_->Add(Walk(30, 60));
  Relation relation;
  relation.kind = "screen->push";
  relation.clip_a = a->id;
  relation.clip_b = b->id;
  relation.dt = 0.125;
  relation.rel_x = 0.6;
  relation.rel_z = -1.25;
  relation.rel_heading = 3.0;
  ASSERT_TRUE(store_->AddRelation(relation).ok());
  const std::string before = DumpAnnotations(*library_);
  // A merge deletes b and its relation, and updates a: undo must bring all three back as they were.
  ASSERT_TRUE(store_->Merge(a->id, b->id).ok());
  EXPECT_NE(DumpAnnotations(*library_), before);
  auto undone = UndoLastBatch(library_->connection(), "ana");
  ASSERT_TRUE(undone.ok()) << undone.error().message;
  EXPECT_EQ(undone->rows, 3u);
  EXPECT_EQ(undone->command, "clip merge clip:1 clip:2");
  EXPECT_EQ(DumpAnnotations(*library_), before);

  // Undo again reverts the relation, then the clips, then nothing is left.
  ASSERT_TRUE(UndoLastBatch(library_->connection(), "ana").ok());
  ASSERT_TRUE(UndoLastBatch(library_->connection(), "ana").ok());
  ASSERT_TRUE(UndoLastBatch(library_->connection(), "ana").ok());
  EXPECT_EQ(store_->Find({})->size(), 0u);
  auto nothing = UndoLastBatch(library_->connection(), "ana", UndoScope::kAnyone);
  ASSERT_FALSE(nothing.ok());
  EXPECT_EQ(nothing.error().message, "nothing to undo");
}

TEST_F(ClipsTest, UndoAnyoneTakesTheNewestBatchWhoeverMadeIt) {
  auto clip = store_->Add(Walk(0, 30));
  ASSERT_TRUE(store_->Label(clip->id, "run", false).ok());
  auto other = Library::Open(path_);
  ASSERT_TRUE(other.ok());
  ClipStore bob(*other, "bob");
  ASSERT_TRUE(bob.Trim(clip->id, 2, 28).ok());
  auto undone = UndoLastBatch(library_->connection(), "ana", UndoScope::kAnyone);
  ASSERT_TRUE(undone.ok());
  EXPECT_EQ(undone->who, "bob");
  EXPECT_EQ(store_->Get(clip->id)->first, 0u);
  EXPECT_EQ(store_->Get(clip->id)->symbol, "run");
}

TEST_F(ClipsTest, UndoRefusesWhenARowChangedOutsideTheLog) {
  auto clip = store_->Add(Walk(0, 30));
  ASSERT_TRUE(store_->Label(clip->id, "run", false).ok());
  // A tool writing SQL directly, bypassing the log: undoing the label would lose its change.
  ASSERT_TRUE(library_->connection().Exec("UPDATE clips SET tags = '[\"external\"]'").ok());
  const std::string before = DumpAnnotations(*library_);
  auto undone = UndoLastBatch(library_->connection(), "ana");
  ASSERT_FALSE(undone.ok());
  EXPECT_EQ(undone.error().code, ErrorCode::kConflict);
  EXPECT_NE(undone.error().message.find(
                "clip:1 was changed since, outside the annotation log; undo refused"),
            std::string::npos)
      << undone.error().message;
  EXPECT_EQ(DumpAnnotations(*library_), before);  // nothing reverted
}

TEST_F(ClipsTest, TwoWritersOneLosesWithAClearConflict) {
  auto clip = store_->Add(Walk(0, 30));
  const int64_t seen = clip->row_version;
  auto other = Library::Open(path_);
  ASSERT_TRUE(other.ok());
  ClipStore bob(*other, "bob");
  ASSERT_TRUE(bob.Label(clip->id, "run", false, seen).ok());  // Bob saves first
  auto late = store_->Label(clip->id, "dash", false, seen);   // Ana edited the same version
  ASSERT_FALSE(late.ok());
  EXPECT_EQ(late.error().code, ErrorCode::kConflict);
  EXPECT_NE(late.error().message.find(
                "clip:1 was changed by someone else (it is at version 2, you edited version 1)"),
            std::string::npos)
      << late.error().message;
  // Nothing lost: Bob's label stands, and the failed edit left no trace in the log.
  EXPECT_EQ(store_->Get(clip->id)->symbol, "run");
  EXPECT_EQ(ReadAnnotationLog(library_->connection(), 10)->size(), 2u);
}

TEST_F(ClipsTest, SegmenterRunsReplaceOnlyProposedClips) {
  auto confirmed = store_->Add(Walk(20, 40, kConfirmed));
  ASSERT_TRUE(store_->Add(Walk(0, 20)).ok());
  ASSERT_TRUE(store_->Add(Walk(40, 70)).ok());
  std::vector<NewClip> proposal = {Walk(0, 15), Walk(15, 30), Walk(45, 60), Walk(60, 100)};
  auto result = store_->ReplaceProposed(take_, proposal, "segment take:1 --method test --replace",
                                        SegmentMode::kReplace);
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_EQ(result->removed_proposed, 2u);
  EXPECT_EQ(result->kept_confirmed, 1u);
  EXPECT_EQ(result->skipped_overlapping, 1u);  // [15, 30) overlaps the confirmed [20, 40)
  EXPECT_EQ(result->added, 3u);
  auto kept = store_->Get(confirmed->id);
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(kept->row_version, 1);  // untouched
  EXPECT_EQ(store_->Find({})->size(), 4u);
  // Undo of the run brings the earlier proposals back.
  ASSERT_TRUE(UndoLastBatch(library_->connection(), "ana").ok());
  EXPECT_EQ(store_->Find({})->size(), 3u);
}

TEST_F(ClipsTest, ConfirmAboveAConfidence) {
  NewClip low = Walk(0, 10);
  low.confidence = 0.4;
  ASSERT_TRUE(store_->Add(low).ok());
  ASSERT_TRUE(store_->Add(Walk(10, 20)).ok());  // 0.75
  auto confirmed = store_->ConfirmAbove(0.7);
  ASSERT_TRUE(confirmed.ok());
  ASSERT_EQ(confirmed->clips.size(), 1u);
  EXPECT_EQ(confirmed->newly_confirmed, 1u);
  EXPECT_EQ(confirmed->clips.front().first, 10u);
  EXPECT_EQ(confirmed->clips.front().status, "confirmed");
}

// An undecided rule label ("run/dash?", core/label_choice.h) stays proposed: confirming it is
// refused with the candidates named, --above passes it by, labelling it one of them confirms.
TEST_F(ClipsTest, AnUndecidedLabelStaysProposed) {
  NewClip undecided = Walk(0, 10);
  undecided.symbol = "run/dash?";
  undecided.confidence = 0.25;
  auto added = store_->Add(undecided);
  ASSERT_TRUE(added.ok()) << added.error().message;
  NewClip confirmed = undecided;
  confirmed.first = 20, confirmed.end = 30, confirmed.status = kConfirmed;
  auto refused_new = store_->Add(confirmed);
  ASSERT_FALSE(refused_new.ok());
  EXPECT_NE(refused_new.error().message.find("label it run or dash"), std::string::npos)
      << refused_new.error().message;
  auto refused = store_->Confirm({ClipAtVersion{added->id, std::nullopt}});
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("clip:" + std::to_string(added->id) +
                                         " has the undecided label 'run/dash?'"),
            std::string::npos)
      << refused.error().message;
  EXPECT_EQ(store_->Get(added->id)->status, kProposed);
  auto above = store_->ConfirmAbove(0.1);
  ASSERT_TRUE(above.ok()) << above.error().message;
  EXPECT_EQ(above->newly_confirmed, 0u);
  EXPECT_FALSE(store_->Label(added->id, "run/dash?", true, std::nullopt).ok());
  auto labelled = store_->Label(added->id, "dash", true, std::nullopt);
  ASSERT_TRUE(labelled.ok()) << labelled.error().message;
  EXPECT_EQ(labelled->status, kConfirmed);
  EXPECT_EQ(labelled->symbol, "dash");
}

TEST_F(ClipsTest, ContactEventsAreReplacedPerKind) {
  ASSERT_TRUE(store_->AddEvent(take_, 5, "release").ok());
  std::vector<Event> contacts = {{0, take_, 3, "contact_left", "contacts"},
                                 {0, take_, 9, "contact_right", "contacts"}};
  ASSERT_TRUE(
      store_->ReplaceEvents(take_, {"contact_left", "contact_right"}, contacts, "contacts").ok());
  ASSERT_TRUE(
      store_->ReplaceEvents(take_, {"contact_left", "contact_right"}, contacts, "contacts").ok());
  auto events = store_->EventsOf(take_);
  ASSERT_TRUE(events.ok());
  EXPECT_EQ(events->size(), 3u);  // the release stays, contacts are not duplicated
  EXPECT_FALSE(store_->AddEvent(take_, 100, "release").ok());  // past the last frame
}

TEST_F(ClipsTest, ProposalsChangeOnlyProposedClips) {
  auto proposed = store_->Add(Walk(0, 10));
  auto confirmed = store_->Add(Walk(10, 20, kConfirmed));
  auto changed = store_->ApplyProposals({{proposed->id, "run", 0.8}, {confirmed->id, "run", 0.9}},
                                        "label --propagate");
  ASSERT_TRUE(changed.ok()) << changed.error().message;
  EXPECT_EQ(*changed, 1u);
  EXPECT_EQ(store_->Get(proposed->id)->symbol, "run");
  EXPECT_DOUBLE_EQ(*store_->Get(proposed->id)->confidence, 0.8);
  EXPECT_EQ(store_->Get(proposed->id)->status, "proposed");
  EXPECT_EQ(store_->Get(confirmed->id)->symbol, "walk");
  ASSERT_TRUE(UndoLastBatch(library_->connection(), "ana").ok());
  EXPECT_EQ(store_->Get(proposed->id)->symbol, "walk");
}

TEST(ClipRef, Parses) {
  EXPECT_EQ(ParseClipRef("clip:4"), 4);
  EXPECT_EQ(ParseClipRef("4"), 4);
  EXPECT_FALSE(ParseClipRef("take:4"));
  EXPECT_FALSE(ParseClipRef("clip:-1"));
}

}  // namespace
}  // namespace mogra
