// The saved index: round trip without loading a take, staleness, missing and corrupt files,
// clips without a symbol.
#include "synth/index_store.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "db/clips.h"
#include "db/import.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;

class IndexStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto library = Library::Create((dir_ / "lib.mogra").string());
    ASSERT_TRUE(library.ok()) << library.error().message;
    library_.emplace(std::move(*library));
    test::WriteTextFile(dir_ / "walk.bvh", test::TinyBvh(80));
    ImportOptions options;
    options.inputs = {(dir_ / "walk.bvh").string()};
    auto report = ImportFiles(*library_, options);
    ASSERT_TRUE(report.ok() && report->imported == 1);
  }
  void AddClips() {
    ClipStore store(*library_, "test");
    for (auto [first, end, symbol] : {std::tuple{0u, 20u, "walk"}, std::tuple{20u, 40u, "walk"},
                                      std::tuple{40u, 60u, "run"}, std::tuple{60u, 80u, "walk"}}) {
      NewClip clip;
      clip.take_id = 1;
      clip.first = first;
      clip.end = end;
      clip.symbol = symbol;
      ASSERT_TRUE(store.Add(clip).ok());
    }
  }
  IndexState State() {
    auto status = CheckTransitionIndex(*library_);
    EXPECT_TRUE(status.ok());
    return status.ok() ? status->state : IndexState::kCorrupt;
  }
  std::string IndexFile(const std::string& prefix) {
    for (const auto& entry : fs::directory_iterator(IndexDirectory(*library_))) {
      if (entry.path().filename().string().rfind(prefix, 0) == 0) return entry.path().string();
    }
    return {};
  }
  test::TempDir dir_;
  std::optional<Library> library_;
};

TEST_F(IndexStoreTest, MissingThenFreshThenStale) {
  auto empty = CheckTransitionIndex(*library_);
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(empty->state, IndexState::kMissing);
  EXPECT_FALSE(empty->expected);  // no labelled clips: nothing to index
  AddClips();
  auto missing = CheckTransitionIndex(*library_);
  EXPECT_EQ(missing->state, IndexState::kMissing);
  EXPECT_TRUE(missing->expected);
  EXPECT_NE(missing->message.find("mogra index"), std::string::npos);

  auto built = EnsureTransitionIndex(*library_);
  ASSERT_TRUE(built.ok()) << built.error().message;
  EXPECT_TRUE(built->built);
  EXPECT_EQ(built->index.size(), 4u);
  EXPECT_EQ(State(), IndexState::kFresh);

  ASSERT_TRUE(ClipStore(*library_, "test").Label(2, "run", true).ok());  // clips change
  auto stale = CheckTransitionIndex(*library_);
  EXPECT_EQ(stale->state, IndexState::kStale);
  EXPECT_NE(stale->message.find("stale"), std::string::npos);
  auto rebuilt = EnsureTransitionIndex(*library_);
  ASSERT_TRUE(rebuilt.ok());
  EXPECT_TRUE(rebuilt->built);
  EXPECT_EQ(rebuilt->previous, IndexState::kStale);
  EXPECT_EQ(State(), IndexState::kFresh);
  EXPECT_TRUE(rebuilt->index.clip(*rebuilt->index.RowOf(2)).confirmed);
  EXPECT_EQ(rebuilt->index.symbols()[rebuilt->index.clip(*rebuilt->index.RowOf(2)).symbol], "run");
}

// Relabelling a clip makes the index stale (the rule stays); the rebuild reuses the stale index's
// features without loading the take, and equals a full rebuild. Adding a clip to the take loads
// it again.
TEST_F(IndexStoreTest, StaleRebuildReusesFeaturesOfUnchangedTakes) {
  AddClips();
  auto built = EnsureTransitionIndex(*library_);
  ASSERT_TRUE(built.ok()) << built.error().message;
  EXPECT_EQ(built->reused_takes, 0u);
  ASSERT_TRUE(ClipStore(*library_, "test").Label(2, "run", true).ok());
  EXPECT_EQ(State(), IndexState::kStale);
  // Without the take files, loading a take would fail: the rebuild must not need them.
  for (const auto& entry : fs::directory_iterator(library_->TakesDirectory())) {
    fs::rename(entry.path(), dir_ / entry.path().filename());
  }
  auto incremental = EnsureTransitionIndex(*library_);
  ASSERT_TRUE(incremental.ok()) << incremental.error().message;
  EXPECT_TRUE(incremental->built);
  EXPECT_EQ(incremental->reused_takes, 1u);
  EXPECT_EQ(State(), IndexState::kFresh);
  for (const auto& entry : fs::directory_iterator(dir_.path())) {
    if (entry.path().extension() == ".exr") {
      fs::rename(entry.path(), fs::path(library_->TakesDirectory()) / entry.path().filename());
    }
  }
  EnsureOptions full;
  full.rebuild = true;  // recomputes every feature
  auto rebuilt = EnsureTransitionIndex(*library_, full);
  ASSERT_TRUE(rebuilt.ok()) << rebuilt.error().message;
  EXPECT_EQ(rebuilt->reused_takes, 0u);
  const TransitionIndex &a = incremental->index, &b = rebuilt->index;
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.boundaries().starts, b.boundaries().starts);
  EXPECT_EQ(a.boundaries().ends, b.boundaries().ends);
  EXPECT_EQ(a.symbols(), b.symbols());
  for (uint32_t r = 0; r < a.size(); ++r) {
    EXPECT_EQ(a.clip(r).clip_id, b.clip(r).clip_id);
    EXPECT_EQ(a.clip(r).symbol, b.clip(r).symbol);
    EXPECT_EQ(a.clip(r).confirmed, b.clip(r).confirmed);
  }
  // A new clip in the take: its features must be computed, so the take is loaded.
  NewClip clip;
  clip.take_id = 1;
  clip.first = 10;
  clip.end = 30;
  clip.symbol = "walk";
  ASSERT_TRUE(ClipStore(*library_, "test").Add(clip).ok());
  auto added = EnsureTransitionIndex(*library_);
  ASSERT_TRUE(added.ok()) << added.error().message;
  EXPECT_EQ(added->reused_takes, 0u);
  EXPECT_EQ(added->index.size(), 5u);
}

TEST_F(IndexStoreTest, RoundTripLoadsNoTakeAndComputesNoFeature) {
  AddClips();
  EnsureOptions options;
  options.index.exhaustive_threshold = 0;  // FLANN trees for every range, saved and loaded
  auto built = EnsureTransitionIndex(*library_, options);
  ASSERT_TRUE(built.ok()) << built.error().message;
  // Without the take files, anything that loaded a take (to compute features) would fail.
  for (const auto& entry : fs::directory_iterator(library_->TakesDirectory())) {
    fs::rename(entry.path(), dir_ / entry.path().filename());
  }
  auto loaded = EnsureTransitionIndex(*library_, options);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_FALSE(loaded->built);
  const TransitionIndex &a = built->index, &b = loaded->index;
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.boundaries().starts, b.boundaries().starts);
  EXPECT_EQ(a.boundaries().ends, b.boundaries().ends);
  EXPECT_EQ(a.boundaries().catalog_revision, b.boundaries().catalog_revision);
  EXPECT_EQ(a.symbols(), b.symbols());
  EXPECT_TRUE(std::equal(a.normaliser().scales().begin(), a.normaliser().scales().end(),
                         b.normaliser().scales().begin()));
  EXPECT_EQ(a.options().checks, b.options().checks);
  EXPECT_EQ(b.options().exhaustive_threshold, 0u);
  EXPECT_EQ(a.options().threshold_source, b.options().threshold_source);
  EXPECT_EQ(a.options().algorithm, b.options().algorithm);
  EXPECT_EQ(a.options().branching, b.options().branching);
  for (const SearchChoice& c : b.SearchPlan()) EXPECT_TRUE(c.flann) << c.reason;
  std::vector<Transition> x(4), y(4);
  TransitionScratch scratch;
  QueryOptions q;
  q.mode = SearchMode::kIndex;  // the loaded FLANN trees
  for (uint32_t row = 0; row < a.size(); ++row) {
    auto n = a.NextOfRow(row, kAnySymbol, x, scratch, q);
    auto m = b.NextOfRow(row, kAnySymbol, y, scratch, q);
    ASSERT_TRUE(n.ok() && m.ok());
    ASSERT_EQ(*n, *m);
    for (size_t i = 0; i < *n; ++i) {
      EXPECT_EQ(x[i].clip_id, y[i].clip_id);
      EXPECT_EQ(x[i].cost, y[i].cost);
    }
  }
  // Saving again removes the previous index's files.
  ASSERT_TRUE(SaveTransitionIndex(b, IndexDirectory(*library_)).ok());
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(IndexDirectory(*library_))) {
    files += entry.path().filename().string()[0] != '.';
  }
  EXPECT_EQ(files, 3u);  // manifest, boundaries, flann
}

TEST_F(IndexStoreTest, CorruptFilesAreErrorsAndNothingIsLost) {
  AddClips();
  ASSERT_TRUE(EnsureTransitionIndex(*library_).ok());
  const std::string directory = IndexDirectory(*library_);
  const std::string flann = IndexFile("flann-");
  ASSERT_FALSE(flann.empty());
  std::string bytes = test::ReadTextFile(flann);
  bytes[bytes.size() / 2] ^= 0x5a;
  test::WriteTextFile(flann, bytes);
  auto load = LoadTransitionIndex(directory);
  ASSERT_FALSE(load.ok());
  EXPECT_EQ(load.error().code, ErrorCode::kCorrupt);
  EXPECT_NE(load.error().message.find("does not match its SHA-256"), std::string::npos);
  EXPECT_NE(load.error().message.find("mogra index --rebuild"), std::string::npos);
  EXPECT_EQ(State(), IndexState::kCorrupt);
  EXPECT_TRUE(fs::exists(flann));  // reported, not deleted

  const std::string boundaries = IndexFile("boundaries-");
  fs::resize_file(boundaries, fs::file_size(boundaries) / 2);
  EXPECT_EQ(LoadTransitionIndex(directory).error().code, ErrorCode::kCorrupt);

  test::WriteTextFile(fs::path(directory) / "manifest.json", "{ not json");
  auto garbage = LoadTransitionIndex(directory);
  EXPECT_EQ(garbage.error().code, ErrorCode::kCorrupt);
  EXPECT_NE(garbage.error().message.find("manifest.json"), std::string::npos);

  // The catalog is untouched, and a rebuild repairs the index.
  auto rebuilt = EnsureTransitionIndex(*library_);
  ASSERT_TRUE(rebuilt.ok()) << rebuilt.error().message;
  EXPECT_EQ(rebuilt->previous, IndexState::kCorrupt);
  EXPECT_EQ(rebuilt->index.size(), 4u);
  EXPECT_EQ(State(), IndexState::kFresh);
  EXPECT_EQ(LoadTransitionIndex((dir_ / "nowhere").string()).error().code, ErrorCode::kNotFound);
}

TEST_F(IndexStoreTest, ClipsWithoutSymbolCannotBeQueried) {
  AddClips();
  // The catalog refuses a clip without a symbol (CHECK length(symbol) > 0), so the index never
  // meets one; a clip it does not hold is a clear error.
  auto update = library_->connection().Prepare("UPDATE clips SET symbol = '' WHERE id = 2");
  ASSERT_TRUE(update.ok());
  EXPECT_FALSE(update->Run().ok());
  auto set = CollectBoundaries(*library_);
  ASSERT_TRUE(set.ok()) << set.error().message;
  EXPECT_EQ(set->clips.size(), 4u);
  set->clips.erase(set->clips.begin() + 1);  // as if clip:2 had no symbol
  set->starts.erase(set->starts.begin() + kBoundaryDimension,
                    set->starts.begin() + 2 * kBoundaryDimension);
  set->ends.erase(set->ends.begin() + kBoundaryDimension,
                  set->ends.begin() + 2 * kBoundaryDimension);
  auto index = TransitionIndex::Build(std::move(*set));
  ASSERT_TRUE(index.ok()) << index.error().message;
  EXPECT_FALSE(index->RowOf(2).has_value());
  std::vector<Transition> out(3);
  TransitionScratch scratch;
  auto next = index->Next(2, "", out, scratch);
  ASSERT_FALSE(next.ok());
  EXPECT_EQ(next.error().code, ErrorCode::kNotFound);
  EXPECT_NE(next.error().message.find("clip:2 is not in the transition index"), std::string::npos);
  auto first = index->Next(1, "walk", out, scratch);
  ASSERT_TRUE(first.ok());
  EXPECT_EQ(*first, 2u);  // clips 1 and 4 are walks
}

}  // namespace
}  // namespace mogra
