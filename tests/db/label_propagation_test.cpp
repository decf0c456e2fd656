// The learning loop over the catalog (db/label_propagation.h) on real takes: each edit's Sync
// writes the proposals it changed as one batch of the annotation log; the catalog it leaves is
// exactly what a full propagation (a fresh Load, then Sync) makes of the same confirmed clips;
// clips added, re-cut and removed are followed; the log replays (CheckLibrary).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "db/annotation_log.h"
#include "db/check.h"
#include "db/clips.h"
#include "db/import.h"
#include "db/label_propagation.h"
#include "db/library.h"
#include "tests/support/sample_takes.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

const char* kFiles[] = {"walk_normal_001",   "run_normal_001",      "dash_normal_001",
                        "walk_happy_001",    "run_happy_001",       "dash_happy_001",
                        "walk-back_sad_001", "walk-back_normal_001"};

class LabelPropagationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ImportOptions options;
    for (const char* f : kFiles) {
      const auto path = test::SamplePath(std::string("bandai1/dataset-1_") + f + ".bvh");
      if (!std::filesystem::exists(path)) GTEST_SKIP() << "sample missing: " << path;
      options.inputs.push_back(path.string());
    }
    auto library = Library::Create((dir_ / "lib.mogra").string());
    ASSERT_TRUE(library.ok());
    library_.emplace(std::move(*library));
    auto report = ImportFiles(*library_, options);
    ASSERT_TRUE(report.ok()) << report.error().message;
    store_.emplace(*library_, "ana");
    auto takes = library_->ListTakes();
    ASSERT_TRUE(takes.ok());
    for (const TakeRecord& take : *takes) {
      const std::string content = take.name.substr(take.name.find('_') + 1);
      const std::string symbol = content.substr(0, content.find('_'));
      for (uint32_t first = 0; first + 12 <= take.frames; first += 12) {
        NewClip clip;
        clip.take_id = take.id;
        clip.first = first;
        clip.end = first + 12;
        clip.symbol = "walk";
        clip.confidence = 0.5;
        auto added = store_->Add(clip);
        ASSERT_TRUE(added.ok());
        truth_[added->id] = symbol;
      }
    }
    ASSERT_GT(truth_.size(), 60u);
  }

  // Every proposed clip's symbol and confidence.
  std::map<int64_t, std::pair<std::string, double>> Proposals() {
    std::map<int64_t, std::pair<std::string, double>> out;
    ClipQuery query;
    query.status = kProposed;
    auto found = store_->Find(query);
    EXPECT_TRUE(found.ok());
    if (!found.ok()) return out;
    for (const Clip& c : *found) out[c.id] = {c.symbol, c.confidence.value_or(-1)};
    return out;
  }
  int64_t Batches() {
    auto q = library_->connection().Prepare("SELECT count(*) FROM annotation_batches");
    EXPECT_TRUE(q.ok());
    EXPECT_TRUE(q->Step().ok());
    return q->Int(0);
  }
  // What a full propagation makes of the catalog now: a fresh loop writes nothing.
  void ExpectFullPropagationAgrees(const std::string& what) {
    auto fresh = LiveLabels::Load(*store_);
    ASSERT_TRUE(fresh.ok()) << fresh.error().message;
    auto again = fresh->Sync(*store_, "full");
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(again->changed, 0u) << what << ": the incremental proposals differ from a full run";
  }

  test::TempDir dir_;
  std::optional<Library> library_;
  std::optional<ClipStore> store_;
  std::map<int64_t, std::string> truth_;
};

TEST_F(LabelPropagationTest, EachEditWritesOneBatchAndEqualsAFullPropagation) {
  auto live = LiveLabels::Load(*store_);
  ASSERT_TRUE(live.ok()) << live.error().message;
  EXPECT_EQ(live->loop().rows(), truth_.size());
  auto nothing = live->Sync(*store_, "nothing confirmed");
  ASSERT_TRUE(nothing.ok());
  EXPECT_EQ(nothing->changed, 0u);  // no confirmed clip: proposals stay as they were

  // Confirm every 9th clip with its truth, one edit at a time.
  size_t i = 0, total_changed = 0;
  for (const auto& [id, symbol] : truth_) {
    if (i++ % 9 != 0) continue;
    ASSERT_TRUE(store_->Label(id, symbol, true).ok());
    const int64_t before = Batches();
    auto report = live->Sync(*store_, "confirm clip:" + std::to_string(id));
    ASSERT_TRUE(report.ok()) << report.error().message;
    EXPECT_EQ(Batches(), before + (report->changed ? 1 : 0));
    EXPECT_EQ(report->changed, report->changed_clips.size());
    total_changed += report->changed;
  }
  EXPECT_GT(total_changed, truth_.size() / 2);
  ExpectFullPropagationAgrees("after confirms");
  size_t right = 0, proposed = 0;
  for (const auto& [id, p] : Proposals()) {
    ++proposed;
    right += p.first == truth_[id];
  }
  EXPECT_GE(double(right) / double(proposed), 0.75);  // 12-frame windows, not half cycles

  // A correction of a confirmed clip, an un-confirm (undo), a removal and a new clip.
  const int64_t first_confirmed = truth_.begin()->first;
  ASSERT_TRUE(store_->Label(first_confirmed, "dash", true).ok());
  ASSERT_TRUE(live->Sync(*store_, "correct").ok());
  ExpectFullPropagationAgrees("after a correction");
  const auto before_undo = Proposals();
  const int64_t batches = Batches();
  ASSERT_TRUE(store_->Label(first_confirmed, "walk", true).ok());
  auto relabel = live->Sync(*store_, "relabel");
  ASSERT_TRUE(relabel.ok());
  EXPECT_EQ(Batches(), batches + 1 + (relabel->changed ? 1 : 0));
  if (relabel->changed) {
    ASSERT_TRUE(UndoLastBatch(*library_, "ana").ok());  // the propagation
  }
  ASSERT_TRUE(UndoLastBatch(*library_, "ana").ok());  // the relabel
  auto followed = live->Sync(*store_, "undo", false);
  ASSERT_TRUE(followed.ok());
  for (const auto& [id, p] : Proposals()) {
    EXPECT_EQ(p.first, before_undo.at(id).first) << "clip:" << id;
    EXPECT_NEAR(p.second, before_undo.at(id).second, 1e-12) << "clip:" << id;  // the log's digits
  }
  ExpectFullPropagationAgrees("after undo");

  const int64_t second = std::next(truth_.begin(), 9)->first;
  ASSERT_TRUE(store_->Remove(second).ok());
  ASSERT_TRUE(live->Sync(*store_, "remove").ok());
  NewClip clip;
  auto sample = store_->Get(std::next(truth_.begin(), 18)->first);
  ASSERT_TRUE(sample.ok());
  clip.take_id = sample->take_id;
  clip.first = sample->first + 5;
  clip.end = sample->end + 5;
  clip.symbol = "run";
  clip.status = kConfirmed;
  ASSERT_TRUE(store_->Add(clip).ok());
  auto added = live->Sync(*store_, "add");
  ASSERT_TRUE(added.ok());
  EXPECT_EQ(added->featured, 1u);

  auto check = CheckLibrary(*library_, false);
  ASSERT_TRUE(check.ok());
  EXPECT_TRUE(check->consistent());
}

}  // namespace
}  // namespace mogra
