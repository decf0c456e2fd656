// The take browser's listing (db/take_listing.h) and `takes meta`'s CSV (db/take_metadata.h):
// statuses, the grammar's verdict, search, groups, counts, paging, next / previous, positions;
// metadata rows by take and by file, their errors (file:line:column), all or nothing.
#include <gtest/gtest.h>

#include "db/annotation_log.h"
#include "db/clips.h"
#include "db/import.h"
#include "db/library.h"
#include "db/log_replay.h"
#include "db/schema.h"
#include "db/take_listing.h"
#include "db/take_metadata.h"
#include "grammars/mg_reader.h"
#include "tests/db/old_catalog.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

// Eight takes t1…t8: sessions A (t1–t4, performer Ana) and B (t5–t8, Bo; t8 none), statuses:
// t1, t5 unlabelled; t2, t6 proposed; t3, t7 confirmed and valid (catch dribble shoot);
// t4, t8 confirmed and invalid (shoot catch).
class TakeListingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto library = Library::Create((dir_ / "l.mogra").string());
    ASSERT_TRUE(library.ok()) << library.error().message;
    library_.emplace(std::move(*library));
    ImportOptions options;
    for (int i = 1; i <= 8; ++i) {
      const auto path = dir_ / ("walk_" + std::to_string(i) + ".bvh");
      test::WriteTextFile(path, test::TinyBvh(40 + i));
      options.inputs.push_back(path.string());
    }
    options.jobs = 1;
    auto report = ImportFiles(*library_, options);
    ASSERT_TRUE(report.ok());
    ASSERT_EQ(report->imported, 8u);
    std::string csv = "take,session,performer\n";
    for (int i = 1; i <= 8; ++i) {
      csv += "take:" + std::to_string(i) + "," + (i <= 4 ? "A" : "B") + "," +
             (i <= 4  ? "Ana"
              : i < 8 ? "Bo"
                      : "") +
             "\n";
    }
    auto edits = ReadTakeMetadataCsv(*library_, csv, "s.csv");
    ASSERT_TRUE(edits.ok()) << edits.error().message;
    ASSERT_TRUE(ApplyTakeMetadata(*library_, *edits, false, "tester", "takes meta").ok());
    ClipStore store(*library_, "test");
    auto add = [&](int64_t take, uint32_t first, const char* symbol, bool confirmed) {
      NewClip clip;
      clip.take_id = take;
      clip.first = first;
      clip.end = first + 10;
      clip.symbol = symbol;
      clip.status = confirmed ? kConfirmed : kProposed;
      ASSERT_TRUE(store.Add(clip).ok());
    };
    for (int64_t t : {2, 6}) add(t, 0, "walk", false);
    for (int64_t t : {3, 7}) {
      add(t, 0, "catch", true);
      add(t, 10, "dribble", true);
      add(t, 20, "shoot", true);
    }
    for (int64_t t : {4, 8}) {
      add(t, 10, "catch", true);  // in time order: shoot catch
      add(t, 0, "shoot", true);
    }
    auto grammar = LoadGrammar(std::string(MOGRA_SOURCE_DIR) + "/grammars/basketball.mg");
    ASSERT_TRUE(grammar.ok());
    grammar_.emplace(std::move(*grammar));
    parser_ = std::make_unique<EarleyParser>(*grammar_);
  }

  std::vector<int64_t> Ids(const TakeListPage& page) {
    std::vector<int64_t> ids;
    for (const TakeListRow& r : page.rows) ids.push_back(r.take.id);
    return ids;
  }
  TakeListPage List(const TakeListQuery& query, bool grammar = true) {
    auto page = ListTakePage(*library_, query, grammar ? parser_.get() : nullptr);
    EXPECT_TRUE(page.ok()) << page.error().message;
    return page.ok() ? *page : TakeListPage{};
  }

  test::TempDir dir_;
  std::optional<Library> library_;
  std::optional<Grammar> grammar_;
  std::unique_ptr<EarleyParser> parser_;
};

TEST_F(TakeListingTest, StatusPerTakeAndTheGrammarsVerdict) {
  const TakeListPage page = List({});
  ASSERT_EQ(page.total, 8u);
  ASSERT_EQ(page.rows.size(), 8u);
  const TakeStatus expected[] = {TakeStatus::kUnlabelled, TakeStatus::kToReview,
                                 TakeStatus::kAllConfirmed, TakeStatus::kAllConfirmed};
  for (size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(page.rows[i].status, expected[i % 4]) << "take:" << i + 1;
  }
  EXPECT_FALSE(page.rows[0].parses.has_value());  // nothing confirmed
  EXPECT_FALSE(page.rows[1].parses.has_value());
  EXPECT_EQ(page.rows[2].parses, true);   // catch dribble shoot
  EXPECT_EQ(page.rows[3].parses, false);  // shoot catch
  EXPECT_EQ(page.rows[2].clips, 3u);
  EXPECT_EQ(page.rows[2].confirmed, 3u);
  EXPECT_EQ(page.counts.unlabelled, 2u);
  EXPECT_EQ(page.counts.proposed, 2u);
  EXPECT_EQ(page.counts.confirmed, 4u);
  EXPECT_EQ(page.counts.invalid, 2u);
  // Without a grammar: no verdict, no invalid count.
  const TakeListPage plain = List({}, false);
  EXPECT_FALSE(plain.rows[3].parses.has_value());
  EXPECT_EQ(plain.counts.invalid, 0u);
}

TEST_F(TakeListingTest, StatusFilterSearchAndGroups) {
  TakeListQuery query;
  query.status = *ParseTakeStatusFilter("invalid");
  EXPECT_EQ(Ids(List(query)), (std::vector<int64_t>{4, 8}));
  query.status = *ParseTakeStatusFilter("todo");
  EXPECT_EQ(Ids(List(query)), (std::vector<int64_t>{1, 2, 5, 6}));
  // The status counts ignore the status filter; the groups and the total follow it.
  const TakeListPage todo = List(query);
  EXPECT_EQ(todo.total, 4u);
  EXPECT_EQ(todo.counts.total(), 8u);
  ASSERT_EQ(todo.groups.size(), 2u);  // (A, Ana), (B, Bo): t8 has no performer but is confirmed
  EXPECT_EQ(todo.groups[0].session, "A");
  EXPECT_EQ(todo.groups[0].counts.total(), 2u);

  TakeListQuery search;
  search.search = "WALK_7";  // case-insensitive, in the name
  EXPECT_EQ(Ids(List(search)), (std::vector<int64_t>{7}));
  search.search = "take:3";
  EXPECT_EQ(Ids(List(search)), (std::vector<int64_t>{3}));
  search.search = "bo walk";  // every word: performer Bo and a name with walk
  EXPECT_EQ(Ids(List(search)), (std::vector<int64_t>{5, 6, 7}));

  TakeListQuery group;
  group.session = "B";
  group.performer = "";  // no performer
  const TakeListPage none = List(group);
  EXPECT_EQ(Ids(none), (std::vector<int64_t>{8}));
  EXPECT_EQ(none.counts.total(), 1u);
  ASSERT_EQ(none.groups.size(), 3u);  // the groups ignore the group filter
  EXPECT_EQ(none.groups[2].session, "B");
  EXPECT_FALSE(none.groups[2].performer.has_value());

  EXPECT_FALSE(ParseTakeStatusFilter("labelled").ok());
  EXPECT_FALSE(ParseTakeOrder("colour").has_value());
}

TEST_F(TakeListingTest, OrderAndPaging) {
  TakeListQuery query;
  query.order = *ParseTakeOrder("-frames");
  EXPECT_EQ(Ids(List(query)), (std::vector<int64_t>{8, 7, 6, 5, 4, 3, 2, 1}));
  query.offset = 3;
  query.limit = 2;
  const TakeListPage page = List(query);
  EXPECT_EQ(Ids(page), (std::vector<int64_t>{5, 4}));
  EXPECT_EQ(page.total, 8u);
  query.offset = 50;  // past the end: no rows, the total still counts
  const TakeListPage past = List(query);
  EXPECT_TRUE(past.rows.empty());
  EXPECT_EQ(past.total, 8u);
}

TEST_F(TakeListingTest, NextTakeToLabelWrapsAroundAndPositionsFollowTheFilters) {
  TakeListQuery list;
  const TakeStatusFilter todo = *ParseTakeStatusFilter("todo");
  auto next = FindNextTake(*library_, list, todo, 2, 1, parser_.get());
  ASSERT_TRUE(next.ok());
  EXPECT_EQ((*next)->take.id, 5);
  next = FindNextTake(*library_, list, todo, 6, 1, parser_.get());  // wraps to the start
  EXPECT_EQ((*next)->take.id, 1);
  next = FindNextTake(*library_, list, todo, 1, -1, parser_.get());  // previous, wrapping
  EXPECT_EQ((*next)->take.id, 6);
  list.session = "A";
  next = FindNextTake(*library_, list, todo, 1, 1, parser_.get());
  EXPECT_EQ((*next)->take.id, 2);
  next = FindNextTake(*library_, list, *ParseTakeStatusFilter("invalid"), 4, 1, parser_.get());
  EXPECT_EQ((*next)->take.id, 4);  // the only match: itself
  list.session = "nobody";
  next = FindNextTake(*library_, list, todo, 1, 1, parser_.get());
  ASSERT_TRUE(next.ok());
  EXPECT_FALSE(next->has_value());

  TakeListQuery sorted;
  sorted.order = *ParseTakeOrder("-frames");
  auto at = TakeListPosition(*library_, sorted, 6, parser_.get());
  ASSERT_TRUE(at.ok());
  EXPECT_EQ(*at, std::optional<size_t>(2));
  sorted.status = todo;  // 6, 5, 2, 1
  EXPECT_EQ(*TakeListPosition(*library_, sorted, 2, parser_.get()), std::optional<size_t>(2));
  EXPECT_FALSE(TakeListPosition(*library_, sorted, 3, parser_.get())->has_value());
}

TEST_F(TakeListingTest, MetadataByFileWithDatesAndADryRun) {
  const std::string csv =
      "\xEF\xBB\xBF# a session's sheet\nFile,Date,Performer\nwalk_1.bvh,2026-02-29,\n"
      "\"walk_2.bvh\",,\"Ana, Jr.\"\n";
  auto leap = ReadTakeMetadataCsv(*library_, csv, "s.csv");
  ASSERT_FALSE(leap.ok());  // 2026 is no leap year
  EXPECT_EQ(leap.error().message,
            "s.csv:3:12: expected a date YYYY-MM-DD (a calendar day), found '2026-02-29'\n"
            "s.csv: 1 problem(s) in 2 row(s); nothing was written");
  auto edits = ReadTakeMetadataCsv(*library_,
                                   "file,date,performer\nwalk_1.bvh,2028-02-29,\n"
                                   "\"walk_2.bvh\",,\"Ana, Jr.\"\n",
                                   "s.csv");
  ASSERT_TRUE(edits.ok()) << edits.error().message;
  auto dry = ApplyTakeMetadata(*library_, *edits, true, "tester", "takes meta");
  ASSERT_TRUE(dry.ok());
  EXPECT_FALSE(dry->written);
  ASSERT_EQ(dry->changes.size(), 2u);
  EXPECT_FALSE(library_->GetTake(1)->date.has_value());
  auto applied = ApplyTakeMetadata(*library_, *edits, false, "tester", "takes meta");
  ASSERT_TRUE(applied.ok());
  EXPECT_TRUE(applied->written);
  EXPECT_EQ(library_->GetTake(1)->date, "2028-02-29");
  EXPECT_EQ(library_->GetTake(1)->performer, "Ana");  // the empty cell left it
  EXPECT_EQ(library_->GetTake(2)->performer, "Ana, Jr.");
  ASSERT_EQ(applied->changes.size(), 2u);
  EXPECT_EQ(applied->changes[1].before, "Ana");
  // Again: nothing changes, nothing is written.
  auto again = ApplyTakeMetadata(*library_, *edits, false, "tester", "takes meta");
  EXPECT_TRUE(again->changes.empty());
  EXPECT_FALSE(again->written);
  // The date sorts and searches.
  TakeListQuery by_date;
  by_date.order = *ParseTakeOrder("date");
  EXPECT_EQ(List(by_date).rows.front().take.id, 1);
}

// `takes meta` is one batch of the annotation log: undo restores every field it set (a field
// that was empty becomes empty again), the replay matches the catalog before and after, and an
// undo is refused, with nothing reverted, when someone changed one of those takes since.
TEST_F(TakeListingTest, MetadataIsLoggedAndUndone) {
  auto first =
      ReadTakeMetadataCsv(*library_, "take,session,date\n1,S1,2026-03-01\n2,S1,\n", "a.csv");
  ASSERT_TRUE(first.ok()) << first.error().message;
  const std::optional<std::string> session_before = library_->GetTake(2)->session;
  auto applied = ApplyTakeMetadata(*library_, *first, false, "ana", "takes meta a.csv");
  ASSERT_TRUE(applied.ok()) << applied.error().message;
  ASSERT_EQ(applied->takes_changed, 2u);
  auto log = ReadAnnotationLog(*library_, 2);  // the fixture logged its own edits before
  ASSERT_TRUE(log.ok());
  ASSERT_EQ(log->size(), 2u);
  EXPECT_EQ((*log)[0].batch, (*log)[1].batch);
  for (const LogEntry& entry : *log) {
    EXPECT_EQ(entry.entity, "take");
    EXPECT_EQ(entry.action, "update");
    EXPECT_EQ(entry.who, "ana");
    EXPECT_EQ(entry.command, "takes meta a.csv");
  }
  auto replay = ReplayAnnotationLog(library_->connection());
  ASSERT_TRUE(replay.ok());
  EXPECT_EQ(replay->mismatches, 0u) << (replay->listed.empty() ? "" : replay->listed[0]);

  auto undone = UndoLastBatch(*library_, "ana");
  ASSERT_TRUE(undone.ok()) << undone.error().message;
  EXPECT_EQ(undone->command, "takes meta a.csv");
  EXPECT_FALSE(library_->GetTake(1)->date.has_value());
  EXPECT_EQ(library_->GetTake(2)->session, session_before);
  replay = ReplayAnnotationLog(library_->connection());
  ASSERT_TRUE(replay.ok());
  EXPECT_EQ(replay->mismatches, 0u) << (replay->listed.empty() ? "" : replay->listed[0]);

  // ana sets it again; bob changes take 1 after her; ana's undo is refused, nothing reverted.
  ASSERT_TRUE(ApplyTakeMetadata(*library_, *first, false, "ana", "takes meta a.csv").ok());
  auto second = ReadTakeMetadataCsv(*library_, "take,performer\n1,Bob\n", "b.csv");
  ASSERT_TRUE(second.ok());
  ASSERT_TRUE(ApplyTakeMetadata(*library_, *second, false, "bob", "takes meta b.csv").ok());
  auto refused = UndoLastBatch(*library_, "ana");
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::kConflict);
  EXPECT_NE(refused.error().message.find("take:1 was changed since, by bob ('takes meta b.csv'"),
            std::string::npos)
      << refused.error().message;
  EXPECT_EQ(library_->GetTake(2)->session, "S1");
  EXPECT_EQ(library_->GetTake(1)->performer, "Bob");
}

// A version-10 catalog's log (whose CHECK allowed no 'take') is copied into version 11's row for
// row: the same ids, and the next entry numbered after them.
TEST(TakeMetadataMigration, VersionTenLogIsKept) {
  test::TempDir dir;
  const std::string db = (dir / "old.mogra").string();
  {
    auto connection = test::CreateCatalogAtVersion(db, 10);
    ASSERT_TRUE(connection.ok()) << connection.error().message;
    ASSERT_TRUE(connection
                    ->Exec(std::string(test::kOneTakeSql) +
                           "INSERT INTO annotation_batches (id, who, command) VALUES "
                           "(1, 'ana', 'clip add');"
                           "INSERT INTO annotation_log (id, batch, entity, entity_id, action, "
                           "new_value) VALUES (41, 1, 'event', 7, 'insert', '{}');")
                    .ok());
  }
  auto library = Library::Open(db);
  ASSERT_TRUE(library.ok()) << library.error().message;
  EXPECT_EQ(*ReadSchemaVersion(library->connection()), LatestSchemaVersion());
  auto edits = ReadTakeMetadataCsv(*library, "take,session\n1,S\n", "m.csv");
  ASSERT_TRUE(edits.ok());
  ASSERT_TRUE(ApplyTakeMetadata(*library, *edits, false, "ana", "takes meta m.csv").ok());
  auto log = ReadAnnotationLog(*library, 10);
  ASSERT_TRUE(log.ok());
  ASSERT_EQ(log->size(), 2u);
  EXPECT_EQ((*log)[1].entity, "event");  // newest first
  EXPECT_EQ((*log)[1].entity_id, 7);
  EXPECT_EQ((*log)[0].entity, "take");
  auto ids = library->connection().Prepare("SELECT id FROM annotation_log ORDER BY id");
  ASSERT_TRUE(ids.ok());
  EXPECT_EQ(*ids->IntColumn(), (std::vector<int64_t>{41, 42}));
  // Still append-only.
  EXPECT_FALSE(library->connection().Exec("DELETE FROM annotation_log").ok());
}

TEST_F(TakeListingTest, MetadataErrorsNameEveryRowAndWriteNothing) {
  const std::string csv =
      "take,session,performer\n"
      "take:99,X,\n"             // no such take
      "walk_3,\"bad\nline\",\n"  // a line break in a name
      "take:1,X,\n"
      "1,Y,\n"     // disagrees with line 4 about take:1
      "walk_2\n";  // fine: sets nothing
  auto edits = ReadTakeMetadataCsv(*library_, csv, "m.csv");
  ASSERT_FALSE(edits.ok());
  const std::string& m = edits.error().message;
  EXPECT_NE(m.find("m.csv:2:1: expected an existing take, found 'take:99'"), std::string::npos)
      << m;
  EXPECT_NE(m.find("m.csv:3:8: expected a session: text without control characters"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("m.csv:6:3: expected the session of take:1 set by line 5 ('X'), found 'Y'"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("3 problem(s) in 5 row(s); nothing was written"), std::string::npos) << m;
  EXPECT_EQ(library_->GetTake(1)->session, "A");

  auto header = ReadTakeMetadataCsv(*library_, "take,sesion\n1,X\n", "h.csv");
  ASSERT_FALSE(header.ok());
  EXPECT_EQ(header.error().message,
            "h.csv:1:6: expected a column take, file, performer, session or date, found 'sesion'");
  auto both = ReadTakeMetadataCsv(*library_, "take,file,session\n", "b.csv");
  EXPECT_NE(both.error().message.find("b.csv:1:1: expected one of the columns take and file"),
            std::string::npos);
  auto nothing = ReadTakeMetadataCsv(*library_, "take\n1\n", "n.csv");
  EXPECT_NE(nothing.error().message.find("found no performer, session or date column"),
            std::string::npos);
  auto quote = ReadTakeMetadataCsv(*library_, "take,session\n1,\"open\n", "q.csv");
  EXPECT_NE(quote.error().message.find("q.csv:2:3: expected '\"' to close the quoted field"),
            std::string::npos)
      << quote.error().message;
}

TEST_F(TakeListingTest, SchemaSevenAddsTheDateToAnOlderCatalog) {
  // A version-6 catalog (before the date column) keeps its takes and gains the column.
  const std::string path = (dir_ / "old.mogra").string();
  {
    auto connection = test::CreateCatalogAtVersion(path, 6);
    ASSERT_TRUE(connection.ok()) << connection.error().message;
    ASSERT_EQ(*ReadSchemaVersion(*connection), 6);
  }
  auto library = Library::Open(path);
  ASSERT_TRUE(library.ok()) << library.error().message;
  EXPECT_EQ(*ReadSchemaVersion(library->connection()), LatestSchemaVersion());
  EXPECT_GE(LatestSchemaVersion(), 7);
  // The catalog refuses a date that is no calendar day even past the CSV reader.
  EXPECT_FALSE(
      library_->connection().Exec("UPDATE takes SET date = '2026-13-01' WHERE id = 1").ok());
  EXPECT_TRUE(
      library_->connection().Exec("UPDATE takes SET date = '2026-12-01' WHERE id = 1").ok());
}

}  // namespace
}  // namespace mogra
