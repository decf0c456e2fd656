// Issue 22's library rules: confirm is one no-op-aware rule, duplicates are refused, events can be
// listed, edited and removed, undo is per author, one command is one batch, re-segmenting keeps
// what the new clips do not cover, constraint failures read as sentences, a clip's performer
// comes from its take, and a label track round-trips the whole labelling.
#include <gtest/gtest.h>

#include "annotate/label_track.h"
#include "db/annotation_log.h"
#include "db/clips.h"
#include "db/import.h"
#include "db/label_tracks.h"
#include "db/library.h"
#include "db/relate.h"
#include "db/take_actions.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

int64_t Count(Library& library, const std::string& sql) {
  auto query = library.connection().Prepare(sql);
  EXPECT_TRUE(query.ok()) << sql;
  EXPECT_TRUE(query->Step().ok());
  return query->Int(0);
}

// The labelling of a database without ids and times: what a label track must carry.
std::string Labelling(Library& library) {
  std::string dump;
  for (const char* sql :
       {"SELECT json_group_array(json_array(take_id, first_frame, end_frame, symbol, status, "
        "confidence, performer, "
        "tags, origin)) FROM (SELECT * FROM clips ORDER BY take_id, first_frame, symbol)",
        "SELECT json_group_array(json_array(take_id, frame, kind)) FROM (SELECT * FROM events "
        "ORDER BY take_id, "
        "frame, kind)",
        "SELECT json_group_array(json_array(r.kind, a.take_id, a.first_frame, a.symbol, b.take_id, "
        "b.first_frame, "
        "b.symbol, r.frame_a, r.frame_b, ea.frame, eb.frame, r.dt, r.rel_x, r.rel_z, "
        "r.rel_heading)) FROM (SELECT * "
        "FROM relations ORDER BY kind, clip_a, clip_b) r JOIN clips a ON a.id = r.clip_a JOIN "
        "clips b ON b.id = "
        "r.clip_b LEFT JOIN events ea ON ea.id = r.event_a LEFT JOIN events eb ON eb.id = "
        "r.event_b"}) {
    auto query = library.connection().Prepare(sql);
    EXPECT_TRUE(query.ok()) << sql;
    EXPECT_TRUE(query->Step().ok());
    dump += query->Text(0) + "\n";
  }
  return dump;
}

class AnnotationRules : public ::testing::Test {
 protected:
  void SetUp() override { library_.emplace(MakeLibrary("lib.mogra", "Ana")); }

  Library MakeLibrary(const std::string& name, const char* performer) {
    auto library = Library::Create((dir_ / name).string());
    EXPECT_TRUE(library.ok());
    test::WriteTextFile(dir_ / "walk.bvh", test::TinyBvh(100));
    ImportOptions options;
    options.inputs = {(dir_ / "walk.bvh").string()};
    if (performer) options.performer = performer;
    auto report = ImportFiles(*library, options);
    EXPECT_TRUE(report.ok() && report->imported == 1);
    take_ = report->files[0].take_ids[0];
    return std::move(*library);
  }

  NewClip Clip(uint32_t first, uint32_t end, const char* symbol = "walk",
               const char* status = kProposed) {
    NewClip clip;
    clip.take_id = take_;
    clip.first = first;
    clip.end = end;
    clip.symbol = symbol;
    clip.status = status;
    return clip;
  }
  int64_t Batches() { return Count(*library_, "SELECT count(*) FROM annotation_batches"); }

  test::TempDir dir_;
  std::optional<Library> library_;
  int64_t take_ = 0;
};

// Item 6: confirming a confirmed clip is no edit: same version, no batch, and it says so.
TEST_F(AnnotationRules, ConfirmingAConfirmedClipChangesNothing) {
  ClipStore store(*library_, "ana");
  auto clip = store.Add(Clip(0, 10));
  auto first = store.Confirm({{clip->id, clip->row_version}});
  ASSERT_TRUE(first.ok()) << first.error().message;
  EXPECT_EQ(first->newly_confirmed, 1u);
  EXPECT_EQ(first->clips[0].row_version, 2);
  const int64_t batches = Batches();
  auto again = store.Confirm({{clip->id, 2}});
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again->newly_confirmed, 0u);
  EXPECT_EQ(again->already_confirmed(), 1u);
  EXPECT_EQ(again->clips[0].row_version, 2);
  EXPECT_EQ(Batches(), batches);
  // Labelling with what is there is no edit either (the annotator's confirm went through Label).
  auto label = store.Label(clip->id, "walk", true, 2);
  ASSERT_TRUE(label.ok());
  EXPECT_EQ(label->row_version, 2);
  EXPECT_EQ(Batches(), batches);
  // A stale version is still a conflict, confirmed or not.
  auto stale = store.Confirm({{clip->id, 1}});
  ASSERT_FALSE(stale.ok());
  EXPECT_EQ(stale.error().code, ErrorCode::kConflict);
  // Undo then reverts the real confirm, not a no-op.
  auto undone = UndoLastBatch(library_->connection(), "ana");
  ASSERT_TRUE(undone.ok());
  EXPECT_EQ(undone->command, "confirm clip:1");
  EXPECT_EQ(store.Get(clip->id)->status, kProposed);
}

// Item 9: the same event twice and the same relation twice are refused, with the one there named.
TEST_F(AnnotationRules, DuplicateEventsAndRelationsAreRefused) {
  ClipStore store(*library_, "ana");
  auto event = store.AddEvent(take_, 50, "release");
  ASSERT_TRUE(event.ok());
  auto twice = store.AddEvent(take_, 50, "release");
  ASSERT_FALSE(twice.ok());
  EXPECT_EQ(twice.error().code, ErrorCode::kAlreadyExists);
  EXPECT_EQ(twice.error().message, "take:1 already has a release event at frame 50 (event:1)");
  EXPECT_TRUE(store.AddEvent(take_, 50, "catch").ok());  // another kind at that frame is fine
  auto a = store.Add(Clip(40, 60));
  auto b = store.Add(Clip(60, 80));
  Relation relation;
  relation.kind = "pass->catch";
  relation.clip_a = a->id;
  relation.clip_b = b->id;
  ASSERT_TRUE(store.AddRelation(relation).ok());
  auto again = store.AddRelation(relation);
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.error().code, ErrorCode::kAlreadyExists);
  EXPECT_EQ(again.error().message,
            "clip:1 and clip:2 are already related by pass->catch (relation:1)");
  EXPECT_EQ(Count(*library_, "SELECT count(*) FROM relations"), 1);
  EXPECT_EQ(Count(*library_, "SELECT count(*) FROM events"), 2);
}

// Issue 12: the session rule is the library's, so `mogra relate`, label tracks and the annotator
// all refuse a relation between clips of two takes that were not captured together.
TEST_F(AnnotationRules, RelationsAcrossTakesNeedOneSession) {
  auto import = [&](const char* name, int frames, std::optional<std::string> session) {
    test::WriteTextFile(dir_ / name, test::TinyBvh(frames));
    ImportOptions options;
    options.inputs = {(dir_ / name).string()};
    options.session = std::move(session);
    auto report = ImportFiles(*library_, options);
    EXPECT_TRUE(report.ok() && report->imported == 1);
    return report->files[0].take_ids[0];
  };
  const int64_t court_1 = import("court1.bvh", 101, "court");
  const int64_t court_2 = import("court2.bvh", 102, "court");
  const int64_t other = import("other.bvh", 103, "gym");
  ClipStore store(*library_, "ana");
  auto clip_in = [&](int64_t take) {
    NewClip clip = Clip(10, 40, "pass");
    clip.take_id = take;
    return store.Add(clip)->id;
  };
  const int64_t lone = clip_in(take_), a = clip_in(court_1), b = clip_in(court_2),
                c = clip_in(other);
  // Two takes of one session: measured and stored.
  auto same = RelateClips(store, {a, b, "pass->catch", std::nullopt, std::nullopt});
  ASSERT_TRUE(same.ok()) << same.error().message;
  // A take without a session, and two sessions: refused, nothing stored, no batch.
  const int64_t batches = Batches();
  auto no_session = RelateClips(store, {lone, a, "pass->catch", std::nullopt, std::nullopt});
  ASSERT_FALSE(no_session.ok());
  EXPECT_EQ(no_session.error().code, ErrorCode::kInvalidInput);
  EXPECT_EQ(no_session.error().message,
            "clips of different takes must belong to one session: clip:1 is in take:1 (no "
            "session), clip:2 in "
            "take:2 (session 'court')");
  Relation direct;  // the store's own entry point keeps the rule too
  direct.kind = "pass->catch";
  direct.clip_a = b;
  direct.clip_b = c;
  auto two_sessions = store.AddRelation(direct);
  ASSERT_FALSE(two_sessions.ok());
  EXPECT_EQ(two_sessions.error().message,
            "clips of different takes must belong to one session: clip:3 is in take:3 (session "
            "'court'), clip:4 "
            "in take:4 (session 'gym')");
  EXPECT_EQ(Count(*library_, "SELECT count(*) FROM relations"), 1);
  EXPECT_EQ(Batches(), batches);
  // A label track relating rows of takes without a common session fails at the row, and the
  // whole apply leaves nothing behind.
  LabelRow pass{take_, 50, 70, "pass", {{"id", "p"}, {"relations", "pass->catch>c"}}, 2};
  LabelRow catch_row{other, 50, 70, "catch", {{"id", "c"}}, 3};
  auto applied = ApplyLabelRows(store, {pass, catch_row}, "track.csv", SegmentMode::kKeepUncovered,
                                "labels apply");
  ASSERT_FALSE(applied.ok());
  EXPECT_NE(applied.error().message.find(
                "track.csv:2: relation pass->catch: clips of different takes must belong to "
                "one session"),
            std::string::npos)
      << applied.error().message;
  EXPECT_EQ(Count(*library_, "SELECT count(*) FROM clips"), 4);
  EXPECT_EQ(Batches(), batches);
}

// Issue 12: a take's action string is one function (TakeActions) for `mogra validate`, `mogra
// suggest` and the annotator: confirmed clips by first frame, then by id; proposals left out;
// each with the kinds of the events inside it and of its relations.
TEST_F(AnnotationRules, TakeActionsAreConfirmedClipsByFirstFrameThenId) {
  ClipStore store(*library_, "ana");
  const int64_t late = store.Add(Clip(50, 80, "shoot", kConfirmed))->id;
  const int64_t tie_1 = store.Add(Clip(10, 30, "pass", kConfirmed))->id;
  const int64_t tie_2 = store.Add(Clip(10, 40, "dribble", kConfirmed))->id;
  ASSERT_TRUE(store.Add(Clip(0, 10, "walk")).ok());  // a proposal: not an action
  ASSERT_TRUE(store.AddEvent(take_, 20, "release").ok());
  ASSERT_TRUE(store.AddEvent(take_, 60, "impact").ok());
  ASSERT_TRUE(RelateClips(store, {tie_1, late, "pass->catch", std::nullopt, std::nullopt}).ok());
  auto actions = TakeActions(store, take_);
  ASSERT_TRUE(actions.ok()) << actions.error().message;
  ASSERT_EQ(actions->size(), 3u);
  EXPECT_EQ((*actions)[0].clip_id, tie_1);
  EXPECT_EQ((*actions)[1].clip_id, tie_2);
  EXPECT_EQ((*actions)[2].clip_id, late);
  EXPECT_EQ((*actions)[0].events, std::vector<std::string>{"release"});
  EXPECT_EQ((*actions)[1].events, std::vector<std::string>{"release"});
  EXPECT_EQ((*actions)[2].events, std::vector<std::string>{"impact"});
  EXPECT_EQ((*actions)[0].relations, std::vector<std::string>{"pass->catch"});
  EXPECT_EQ((*actions)[2].relations, std::vector<std::string>{"pass->catch"});
  EXPECT_TRUE((*actions)[1].relations.empty());
  EXPECT_EQ(TakeActions(store, 99).error().code, ErrorCode::kNotFound);
}

// Item 5: every catalog rule a labeller can break is a sentence, not "CHECK constraint failed".
TEST_F(AnnotationRules, BrokenRulesReadAsSentences) {
  ClipStore store(*library_, "ana");
  auto a = store.Add(Clip(0, 10));
  Relation self;
  self.kind = "pass->catch";
  self.clip_a = self.clip_b = a->id;
  auto refused = store.AddRelation(self);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::kInvalidInput);
  EXPECT_NE(refused.error().message.find("clip:1 cannot be related to itself"), std::string::npos)
      << refused.error().message;
  Relation missing = self;
  missing.clip_b = 99;
  EXPECT_EQ(store.AddRelation(missing).error().message, "no clip:99");
  Relation bad_event = self;
  bad_event.clip_b = store.Add(Clip(10, 20))->id;
  bad_event.event_a = 42;
  EXPECT_EQ(store.AddRelation(bad_event).error().message, "no event:42");
  EXPECT_EQ(store.AddEvent(take_, 9999, "release").error().message,
            "frame 9999 is past the end of take:1 (100 frames)");
  EXPECT_EQ(store.AddEvent(99, 1, "release").error().code, ErrorCode::kNotFound);
  EXPECT_EQ(store.Add(Clip(90, 120)).error().message,
            "frames [90, 120) run past the end of take:1 (100 frames: the last end is 100)");
  EXPECT_EQ(store.Add(Clip(30, 30)).error().message,
            "frames [30, 30) are empty: the end must be after the first frame");
  EXPECT_NE(
      store.ReplaceEvents(take_, {"contact_left"}, {{0, take_, 500, "contact_left", {}, 1}}, "x")
          .error()
          .message.find("frame 500 is past the end of take:1"),
      std::string::npos);
  for (const auto* result : {&refused}) {
    EXPECT_EQ(result->error().message.find("constraint"), std::string::npos);
  }
}

// Item 13: events are listed, renamed, moved and removed, logged and undoable.
TEST_F(AnnotationRules, EventsAreListedEditedAndRemoved) {
  ClipStore store(*library_, "ana");
  auto release = store.AddEvent(take_, 30, "release");
  auto contact = store.AddEvent(take_, 10, "contact_left");
  ASSERT_TRUE(release.ok() && contact.ok());
  EventQuery all;
  auto listed = store.FindEvents(all);
  ASSERT_EQ(listed->size(), 2u);
  EXPECT_EQ((*listed)[0].kind, "contact_left");  // by frame
  EventQuery kind;
  kind.kind = "release";
  EXPECT_EQ(store.FindEvents(kind)->size(), 1u);

  auto renamed =
      store.EditEvent(release->id, {std::string("catch"), std::nullopt}, release->row_version);
  ASSERT_TRUE(renamed.ok()) << renamed.error().message;
  EXPECT_EQ(renamed->kind, "catch");
  EXPECT_EQ(renamed->row_version, 2);
  auto stale = store.EditEvent(release->id, {std::nullopt, 31u}, 1);
  EXPECT_EQ(stale.error().code, ErrorCode::kConflict);
  auto moved = store.EditEvent(release->id, {std::nullopt, 31u}, 2);
  ASSERT_TRUE(moved.ok());
  EXPECT_EQ(moved->frame, 31u);
  EXPECT_EQ(store.EditEvent(release->id, {std::nullopt, 500u}).error().message,
            "frame 500 is past the end of take:1 (100 frames)");
  // Moving onto an event of the same kind would make a duplicate.
  ASSERT_TRUE(store.AddEvent(take_, 40, "catch").ok());
  EXPECT_EQ(store.EditEvent(release->id, {std::nullopt, 40u}).error().code,
            ErrorCode::kAlreadyExists);

  ASSERT_TRUE(store.RemoveEvent(contact->id).ok());
  EXPECT_EQ(store.GetEvent(contact->id).error().code, ErrorCode::kNotFound);
  ASSERT_TRUE(UndoLastBatch(library_->connection(), "ana").ok());
  EXPECT_EQ(store.GetEvent(contact->id)->frame, 10u);
}

// Item 13: removing an event a relation is measured at keeps the relation's frame, logged, so
// undo brings both back exactly; moving such an event is refused.
TEST_F(AnnotationRules, RemovingAnAnchorEventKeepsTheRelationFrame) {
  ClipStore store(*library_, "ana");
  auto a = store.Add(Clip(20, 40));
  auto b = store.Add(Clip(40, 60));
  auto release = store.AddEvent(take_, 25, "release");
  Relation relation;
  relation.kind = "pass->catch";
  relation.clip_a = a->id;
  relation.clip_b = b->id;
  relation.event_a = release->id;
  auto stored = store.AddRelation(relation);
  ASSERT_TRUE(stored.ok()) << stored.error().message;
  EXPECT_EQ(stored->frame_a, 25u);
  auto moved = store.EditEvent(release->id, {std::nullopt, 26u});
  ASSERT_FALSE(moved.ok());
  EXPECT_NE(moved.error().message.find("event:1 anchors relation:1"), std::string::npos)
      << moved.error().message;
  ASSERT_TRUE(store.RemoveEvent(release->id).ok());
  auto kept = store.GetRelation(stored->id);
  ASSERT_TRUE(kept.ok());
  EXPECT_FALSE(kept->event_a);
  EXPECT_EQ(kept->frame_a, 25u);
  ASSERT_TRUE(UndoLastBatch(library_->connection(), "ana").ok());
  EXPECT_EQ(store.GetRelation(stored->id)->event_a, release->id);
}

// Item 21: undo takes the author's own latest batch; --anyone takes whoever's is latest.
TEST_F(AnnotationRules, UndoIsPerAuthor) {
  ClipStore ana(*library_, "ana");
  auto other = Library::Open(library_->path());
  ASSERT_TRUE(other.ok());
  ClipStore bob(*other, "bob");
  auto mine = ana.Add(Clip(0, 10));
  auto theirs = bob.Add(Clip(20, 30));
  ASSERT_TRUE(mine.ok() && theirs.ok());
  auto undone = UndoLastBatch(library_->connection(), "ana");
  ASSERT_TRUE(undone.ok()) << undone.error().message;
  EXPECT_EQ(undone->who, "ana");
  EXPECT_EQ(ana.Get(mine->id).error().code, ErrorCode::kNotFound);
  EXPECT_TRUE(ana.Get(theirs->id).ok());  // Bob's clip stays
  auto nothing = UndoLastBatch(library_->connection(), "ana");
  ASSERT_FALSE(nothing.ok());
  EXPECT_EQ(nothing.error().code, ErrorCode::kNotFound);
  EXPECT_NE(nothing.error().message.find("nothing of ana's to undo"), std::string::npos);
  auto anyone = UndoLastBatch(library_->connection(), "ana", UndoScope::kAnyone);
  ASSERT_TRUE(anyone.ok());
  EXPECT_EQ(anyone->who, "bob");
  EXPECT_EQ(ana.Get(theirs->id).error().code, ErrorCode::kNotFound);
}

// Item 21: an own undo over a colleague's later edit of the same clip is refused, naming them.
TEST_F(AnnotationRules, UndoNamesWhoChangedTheRowSince) {
  ClipStore ana(*library_, "ana");
  auto other = Library::Open(library_->path());
  ClipStore bob(*other, "bob");
  auto clip = ana.Add(Clip(0, 10));
  ASSERT_TRUE(ana.Label(clip->id, "run", false).ok());
  ASSERT_TRUE(bob.Trim(clip->id, 2, 8).ok());
  auto undone = UndoLastBatch(library_->connection(), "ana");
  ASSERT_FALSE(undone.ok());
  EXPECT_EQ(undone.error().code, ErrorCode::kConflict);
  EXPECT_NE(undone.error().message.find("clip:1 was changed since, by bob ('clip trim clip:1 2 8'"),
            std::string::npos)
      << undone.error().message;
  EXPECT_EQ(ana.Get(clip->id)->symbol, "run");
}

// Item 12: a command of many calls is one batch, and one undo reverts all of it.
TEST_F(AnnotationRules, OneCommandIsOneBatch) {
  ClipStore store(*library_, "ana");
  ASSERT_TRUE(store.Add(Clip(0, 10)).ok());
  const int64_t before = Batches();
  {
    auto command = store.BeginCommand("segment --all --method test");
    ASSERT_TRUE(command.ok());
    ASSERT_TRUE(
        store.ReplaceEvents(take_, {"contact_left"}, {{0, take_, 5, "contact_left", {}, 1}}, "x")
            .ok());
    ASSERT_TRUE(store.ReplaceProposed(take_, {Clip(0, 10), Clip(10, 20)}, "x").ok());
    // A failing call inside leaves nothing and the command goes on.
    EXPECT_FALSE(store.AddEvent(take_, 5, "contact_left").ok());
    ASSERT_TRUE(store.AddEvent(take_, 6, "release").ok());
    ASSERT_TRUE(command->Commit().ok());
  }
  EXPECT_EQ(Batches(), before + 1);
  EXPECT_EQ(store.Find({})->size(), 2u);
  auto undone = UndoLastBatch(library_->connection(), "ana");
  ASSERT_TRUE(undone.ok()) << undone.error().message;
  EXPECT_EQ(undone->command, "segment --all --method test");
  EXPECT_EQ(store.Find({})->size(), 1u);
  EXPECT_EQ(Count(*library_, "SELECT count(*) FROM events"), 0);
  // An uncommitted command leaves nothing; an empty one leaves no batch.
  {
    auto command = store.BeginCommand("abandoned");
    ASSERT_TRUE(store.Add(Clip(50, 60)).ok());
  }
  EXPECT_EQ(store.Find({})->size(), 1u);
  const int64_t now = Batches();
  {
    auto command = store.BeginCommand("empty");
    ASSERT_TRUE(command->Commit().ok());
  }
  EXPECT_EQ(Batches(), now);
}

// Item 7: re-segmenting keeps the proposals the new clips do not cover; --replace removes them.
TEST_F(AnnotationRules, ResegmentingKeepsUncoveredProposals) {
  ClipStore store(*library_, "ana");
  ASSERT_TRUE(store.Add(Clip(0, 20, "walk", kConfirmed)).ok());
  for (auto [first, end] : {std::pair{20u, 40u}, {40u, 60u}, {60u, 80u}, {80u, 100u}}) {
    ASSERT_TRUE(store.Add(Clip(first, end)).ok());
  }
  // The new method: one clip over the confirmed one (skipped) and one over [20, 60).
  auto result =
      store.ReplaceProposed(take_, {Clip(10, 30, "run"), Clip(20, 60, "run")}, "segment take:1");
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_EQ(result->skipped_overlapping, 1u);
  EXPECT_EQ(result->added, 1u);
  EXPECT_EQ(result->removed_proposed, 2u);  // [20, 40) and [40, 60) are covered
  EXPECT_EQ(result->kept_proposed, 2u);     // [60, 80) and [80, 100) are not
  ClipQuery late;
  late.min_frames = 1;
  auto clips = store.Find(late);
  ASSERT_EQ(clips->size(), 4u);
  EXPECT_EQ(clips->back().first, 80u);
  // The same clips again: nothing to do.
  auto again = store.ReplaceProposed(take_, {Clip(20, 60, "run")}, "segment take:1");
  EXPECT_EQ(again->unchanged, 1u);
  EXPECT_EQ(again->added + again->removed_proposed, 0u);
  auto replace = store.ReplaceProposed(take_, {Clip(20, 60, "run")}, "segment take:1 --replace",
                                       SegmentMode::kReplace);
  EXPECT_EQ(replace->removed_proposed, 2u);
  EXPECT_EQ(store.Find({})->size(), 2u);
}

// Item 4: a clip's performer is its take's unless it has its own; queries match that.
TEST_F(AnnotationRules, ClipsTakeTheirTakesPerformer) {
  ClipStore store(*library_, "ana");
  auto clip = store.Add(Clip(0, 10));
  EXPECT_FALSE(clip->performer);
  EXPECT_EQ(clip->Performer(), "Ana");
  NewClip own = Clip(10, 20);
  own.performer = "Bo";
  ASSERT_TRUE(store.Add(own).ok());
  ClipQuery query;
  query.performer = "Ana";
  ASSERT_EQ(store.Find(query)->size(), 1u);
  query.performer = "Bo";
  ASSERT_EQ(store.Find(query)->size(), 1u);
}

// Item 8: export → apply changes nothing on the same database, and rebuilds the labelling on a
// fresh one holding the same take: clips with status, confidence, performer, tags and origin,
// events and relations measured at the same frames.
TEST_F(AnnotationRules, LabelTrackRoundTripsTheLabelling) {
  ClipStore store(*library_, "ana");
  NewClip a = Clip(10, 40, "pass", kConfirmed);
  a.tags = {"drill", "with, comma"};
  a.performer = "Bo";
  a.origin = "manual";
  NewClip b = Clip(40, 70, "catch");
  b.confidence = 0.3;
  b.origin = "segment:contacts";
  auto clip_a = store.Add(a);
  auto clip_b = store.Add(b);
  NewClip walk = Clip(70, 90, "walk");
  walk.origin = "manual";
  ASSERT_TRUE(store.Add(walk).ok());
  ASSERT_TRUE(store.AddEvent(take_, 20, "release").ok());
  ASSERT_TRUE(store.AddEvent(take_, 50, "catch").ok());
  ASSERT_TRUE(store.AddEvent(take_, 95, "impact").ok());  // outside every clip
  auto related = RelateClips(store, {clip_a->id, clip_b->id, "pass->catch", std::nullopt, 45u});
  ASSERT_TRUE(related.ok()) << related.error().message;
  EXPECT_EQ(related->frame_a, 20u);  // the release, not the first frame
  EXPECT_EQ(related->frame_b, 45u);
  const std::string labelling = Labelling(*library_);

  auto exported = ExportLabelRows(store, {});
  ASSERT_TRUE(exported.ok()) << exported.error().message;
  EXPECT_EQ(exported->rows.size(), 3u);
  EXPECT_EQ(exported->events_outside_clips, 1u);
  EXPECT_EQ(exported->relations_written, 1u);
  auto infos = std::vector<TakeInfo>{{take_, "walk", 100, 1.0 / 30}};
  for (LabelFormat format : {LabelFormat::kCsv, LabelFormat::kJson, LabelFormat::kBabel}) {
    SCOPED_TRACE(std::string(LabelFormatName(format)));
    auto text = WriteLabelTrack(exported->rows, format, infos);
    ASSERT_TRUE(text.ok()) << text.error().message;
    auto rows = ParseLabelTrack(*text, "track", format, infos);
    ASSERT_TRUE(rows.ok()) << rows.error().message;
    // The same database: nothing changes, not even a batch.
    const int64_t batches = Batches();
    auto same = ApplyLabelRows(store, *rows, "track", SegmentMode::kKeepUncovered, "labels apply");
    ASSERT_TRUE(same.ok()) << same.error().message;
    EXPECT_EQ(same->clips.unchanged, 3u);
    EXPECT_EQ(same->events_present, 2u);
    EXPECT_EQ(same->relations_present, 1u);
    EXPECT_EQ(Labelling(*library_), labelling);
    EXPECT_EQ(Batches(), batches);
  }
  // A fresh database with the same take gets the same labelling (but the event outside clips).
  auto text = WriteLabelTrack(exported->rows, LabelFormat::kCsv, infos);
  Library fresh = MakeLibrary("fresh.mogra", "Ana");
  ClipStore other(fresh, "bob");
  auto rows = ParseLabelTrack(*text, "track", LabelFormat::kCsv, infos);
  ASSERT_TRUE(rows.ok()) << rows.error().message;
  auto applied = ApplyLabelRows(other, *rows, "track", SegmentMode::kKeepUncovered, "labels apply");
  ASSERT_TRUE(applied.ok()) << applied.error().message;
  EXPECT_EQ(applied->clips.added, 3u);
  EXPECT_EQ(applied->relations_added, 1u);
  ASSERT_TRUE(other.AddEvent(take_, 95, "impact").ok());
  EXPECT_EQ(Labelling(fresh), labelling);
}

// Item 8: the extra columns are checked, all rows at once, before anything is applied.
TEST_F(AnnotationRules, LabelTrackExtrasAreValidated) {
  ClipStore store(*library_, "ana");
  auto infos = std::vector<TakeInfo>{{take_, "walk", 100, 1.0 / 30}};
  const std::string text =
      "take,first,end,symbol,status,confidence,id,events,relations\n"
      "walk,0,10,walk,done,2,r1,release@500,pass->catch>r9\n"
      "walk,10,20,walk,confirmed,0.5,r2,release,\n";
  auto rows = ParseLabelTrack(text, "t.csv", LabelFormat::kCsv, infos);
  ASSERT_TRUE(rows.ok()) << rows.error().message;
  auto applied = ApplyLabelRows(store, *rows, "t.csv", SegmentMode::kKeepUncovered, "labels apply");
  ASSERT_FALSE(applied.ok());
  const std::string& message = applied.error().message;
  for (const char* expected :
       {"t.csv:2: status is proposed or confirmed, found 'done'",
        "t.csv:2: confidence is a number in [0, 1], found '2'",
        "t.csv:2: event release@500: frame 500 is past the end of take:1 (100 frames)",
        "t.csv:3: an event is kind@frame (release@150), found 'release'",
        "t.csv:2: relation pass->catch: no row has id 'r9'", "no row was applied"}) {
    EXPECT_NE(message.find(expected), std::string::npos) << expected << "\n" << message;
  }
  EXPECT_EQ(store.Find({})->size(), 0u);
}

}  // namespace
}  // namespace mogra
