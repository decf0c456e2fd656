// Label tracks per annotator: two people label one take without touching each other's clips, the
// log and `mogra check`'s replay stay consistent, and CompareTracks reads the two tracks.
#include <gtest/gtest.h>

#include "db/annotation_log.h"
#include "db/clips.h"
#include "db/import.h"
#include "db/library.h"
#include "db/log_replay.h"
#include "db/schema.h"
#include "db/track_agreement.h"
#include "tests/db/old_catalog.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

class TracksTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto library = Library::Create((dir_ / "lib.mogra").string());
    ASSERT_TRUE(library.ok());
    library_.emplace(std::move(*library));
    test::WriteTextFile(dir_ / "walk.bvh", test::TinyBvh(100));
    ImportOptions options;
    options.inputs = {(dir_ / "walk.bvh").string()};
    auto report = ImportFiles(*library_, options);
    ASSERT_TRUE(report.ok() && report->imported == 1);
    take_ = report->files[0].take_ids[0];
  }
  NewClip Clip(uint32_t first, uint32_t end, const char* symbol, const char* status = kConfirmed) {
    NewClip clip;
    clip.take_id = take_;
    clip.first = first;
    clip.end = end;
    clip.symbol = symbol;
    clip.status = status;
    return clip;
  }
  void ExpectLogConsistent() {
    auto replay = ReplayAnnotationLog(library_->connection());
    ASSERT_TRUE(replay.ok()) << replay.error().message;
    EXPECT_EQ(replay->mismatches, 0u) << (replay->listed.empty() ? "" : replay->listed[0]);
  }

  test::TempDir dir_;
  std::optional<Library> library_;
  int64_t take_ = 0;
};

TEST_F(TracksTest, TrackNames) {
  EXPECT_EQ(*ParseTrack(""), std::nullopt);
  EXPECT_EQ(*ParseTrack("default"), std::nullopt);
  EXPECT_EQ(*ParseTrack("bob"), std::optional<std::string>("bob"));
  EXPECT_FALSE(ParseTrack("bob smith").ok());
  EXPECT_EQ(TrackName(std::nullopt), "default");
  EXPECT_EQ(TrackName(std::string("bob")), "bob");
}

TEST_F(TracksTest, SecondAnnotatorLabelsTheSameTakeOnTheirOwnTrack) {
  ClipStore ana(*library_, "ana");  // the default track, as every command before tracks
  ClipStore bob(*library_, "bob", std::string("bob"));
  auto walk = ana.Add(Clip(0, 50, "walk"));
  ASSERT_TRUE(walk.ok()) << walk.error().message;
  EXPECT_EQ(walk->annotator, std::nullopt);
  // Bob's clip overlaps Ana's confirmed one: on his own track that is no conflict.
  auto run = bob.Add(Clip(0, 60, "run"));
  ASSERT_TRUE(run.ok()) << run.error().message;
  EXPECT_EQ(run->annotator, std::optional<std::string>("bob"));
  auto anas = ana.Find({});
  auto bobs = bob.Find({});
  ASSERT_TRUE(anas.ok() && bobs.ok());
  ASSERT_EQ(anas->size(), 1u);
  ASSERT_EQ(bobs->size(), 1u);
  EXPECT_EQ((*anas)[0].symbol, "walk");
  EXPECT_EQ((*bobs)[0].symbol, "run");

  // Bob cannot edit Ana's clip; her clip is untouched.
  auto relabel = bob.Label(walk->id, "jog", true);
  ASSERT_FALSE(relabel.ok());
  EXPECT_EQ(relabel.error().code, ErrorCode::kInvalidInput);
  EXPECT_NE(relabel.error().message.find("is on the default track, not on the bob track"),
            std::string::npos)
      << relabel.error().message;
  EXPECT_FALSE(bob.Remove(walk->id).ok());
  EXPECT_FALSE(bob.Trim(walk->id, 0, 10).ok());
  EXPECT_FALSE(ana.Split(run->id, 30).ok());
  EXPECT_EQ(ana.Get(walk->id)->symbol, "walk");
  EXPECT_EQ(ana.Get(walk->id)->row_version, 1);

  // A segmenter on Bob's track replaces his proposals only, never Ana's confirmed clip.
  auto proposals = bob.ReplaceProposed(
      take_, {Clip(60, 80, "walk", kProposed), Clip(80, 100, "walk", kProposed)}, "segment take:1",
      SegmentMode::kReplace);
  ASSERT_TRUE(proposals.ok()) << proposals.error().message;
  EXPECT_EQ(proposals->added, 2u);
  EXPECT_EQ(proposals->kept_confirmed, 1u);  // Bob's own run
  EXPECT_EQ(ana.Find({})->size(), 1u);
  EXPECT_EQ(bob.Find({})->size(), 3u);

  // Split keeps the track. Symbols are every track's vocabulary.
  auto halves = bob.Split(run->id, 30);
  ASSERT_TRUE(halves.ok()) << halves.error().message;
  EXPECT_EQ(halves->second.annotator, std::optional<std::string>("bob"));
  auto symbols = ana.Symbols();
  ASSERT_TRUE(symbols.ok());
  ASSERT_EQ(symbols->size(), 2u);
  EXPECT_EQ((*symbols)[0].symbol, "run");
  EXPECT_EQ((*symbols)[1].symbol, "walk");

  // A relation links clips of one track.
  Relation across;
  across.kind = "pass->catch";
  across.clip_a = walk->id;
  across.clip_b = run->id;
  EXPECT_FALSE(ana.AddRelation(across).ok());

  auto tracks = ListTracks(*library_);
  ASSERT_TRUE(tracks.ok());
  ASSERT_EQ(tracks->size(), 2u);
  EXPECT_EQ((*tracks)[0].annotator, std::nullopt);
  EXPECT_EQ((*tracks)[0].clips, 1u);
  EXPECT_EQ((*tracks)[1].annotator, std::optional<std::string>("bob"));
  EXPECT_EQ((*tracks)[1].clips, 4u);
  EXPECT_EQ((*tracks)[1].confirmed, 2u);
  EXPECT_EQ((*tracks)[1].takes, 1u);
  // The transition index is built from the default track: Bob's clips do not make it expected.
  EXPECT_TRUE(*HasLabelledClips(*library_));

  // Undo is per author and restores Bob's track exactly.
  ASSERT_TRUE(UndoLastBatch(*library_, "bob").ok());  // the split
  EXPECT_EQ(bob.Find({})->size(), 3u);
  ExpectLogConsistent();
}

TEST_F(TracksTest, CompareTracksReadsTheTwoTracks) {
  ClipStore ana(*library_, "ana");
  ClipStore bob(*library_, "bob", std::string("bob"));
  ASSERT_TRUE(ana.Add(Clip(0, 60, "walk")).ok());
  ASSERT_TRUE(ana.Add(Clip(60, 100, "run")).ok());
  ASSERT_TRUE(bob.Add(Clip(0, 40, "walk")).ok());
  ASSERT_TRUE(bob.Add(Clip(40, 100, "run", kProposed)).ok());
  TrackAgreementQuery query;
  query.track_b = "bob";
  auto all = CompareTracks(*library_, query);
  ASSERT_TRUE(all.ok()) << all.error().message;
  EXPECT_EQ(all->takes, std::vector<int64_t>{take_});
  // As AgreementTest's 10-frame case, ×10: kappa 32/52.
  ASSERT_TRUE(all->report.overall.kappa);
  EXPECT_NEAR(*all->report.overall.kappa, 32.0 / 52.0, 1e-12);
  EXPECT_EQ(all->report.boundaries.matched, 0u);  // 60 and 40 are 20 apart: past 10
  // Confirmed only: Bob's run is a proposal, so his frames 40-99 are unlabelled.
  query.confirmed_only = true;
  auto confirmed = CompareTracks(*library_, query);
  ASSERT_TRUE(confirmed.ok());
  EXPECT_EQ(confirmed->report.categories[0].frames_b, 60u);
  const nlohmann::json json = TrackAgreementJson(*confirmed);
  EXPECT_EQ(json["a"], "default");
  EXPECT_EQ(json["b"], "bob");
  EXPECT_EQ(json["clips"], "confirmed");
  EXPECT_EQ(json["takes"][0], "take:" + std::to_string(take_));
  EXPECT_TRUE(json["categories"][0]["symbol"].is_null());
  EXPECT_EQ(json["disagreements"][0]["take"], "take:" + std::to_string(take_));
  // One track twice, and a take that does not exist.
  query.track_b = std::nullopt;
  EXPECT_EQ(CompareTracks(*library_, query).error().code, ErrorCode::kInvalidInput);
  query.track_b = "bob";
  query.takes = {999};
  EXPECT_EQ(CompareTracks(*library_, query).error().code, ErrorCode::kNotFound);
  // A track nobody labelled: no take in common, kappa undefined, the takes of the other listed.
  query.takes.clear();
  query.track_b = "carol";
  query.confirmed_only = false;
  auto none = CompareTracks(*library_, query);
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->takes.empty());
  EXPECT_EQ(none->only_a, std::vector<int64_t>{take_});
  EXPECT_FALSE(none->report.overall.kappa);
}

// A version-7 catalog (no tracks) with a clip the log recorded in the version-7 columns: after the
// upgrade the clip is on the default track, the replay still matches the log, and undo works.
TEST(TrackMigration, VersionSevenClipsAreOnTheDefaultTrack) {
  test::TempDir dir;
  const std::string db = (dir / "old.mogra").string();
  {
    auto connection = test::CreateCatalogAtVersion(db, 7);
    ASSERT_TRUE(connection.ok()) << connection.error().message;
    ASSERT_TRUE(
        connection
            ->Exec(
                std::string(test::kOneTakeSql) +
                "INSERT INTO clips (id, take_id, first_frame, end_frame, symbol) VALUES (1, 1, "
                "0, 60, 'walk');"
                "INSERT INTO annotation_batches (id, who, command) VALUES (1, 'ana', 'clip add');"
                "INSERT INTO annotation_log (batch, entity, entity_id, action, new_value) "
                "SELECT 1, 'clip', 1, 'insert', json_object('id', id, 'take_id', take_id, "
                "'first_frame', first_frame, 'end_frame', end_frame, 'symbol', symbol, "
                "'status', status, 'confidence', confidence, 'performer', performer, 'tags', "
                "tags, 'origin', origin, 'row_version', row_version, 'created_at', created_at, "
                "'updated_at', updated_at) FROM clips WHERE id = 1")
            .ok());
  }
  auto library = Library::Open(db);
  ASSERT_TRUE(library.ok()) << library.error().message;
  EXPECT_EQ(*ReadSchemaVersion(library->connection()), LatestSchemaVersion());
  auto replay = ReplayAnnotationLog(library->connection());
  ASSERT_TRUE(replay.ok());
  EXPECT_EQ(replay->mismatches, 0u) << (replay->listed.empty() ? "" : replay->listed[0]);
  ClipStore ana(*library, "ana");
  auto clips = ana.Find({});
  ASSERT_TRUE(clips.ok());
  ASSERT_EQ(clips->size(), 1u);
  EXPECT_EQ((*clips)[0].annotator, std::nullopt);
  EXPECT_TRUE(ClipStore(*library, "bob", std::string("bob")).Find({})->empty());
  auto undone = UndoLastBatch(*library, "ana");
  ASSERT_TRUE(undone.ok()) << undone.error().message;
  EXPECT_TRUE(ana.Find({})->empty());
}

}  // namespace
}  // namespace mogra
