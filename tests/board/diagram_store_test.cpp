// DiagramStore: names that cannot leave the directory, only readable diagrams saved, atomic
// files, list, read, remove.
#include <gtest/gtest.h>

#include <filesystem>

#include "board/diagram_store.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;

const char* kPlay = R"({"name": "Drill", "court": {"rim": [0, 0]},
  "players": [{"id": "A1", "team": "offense", "start": [0, 6]}], "elements": []})";

TEST(DiagramStore, NamesStayInsideTheDirectory) {
  for (const char* bad : {"", ".hidden", "../x", "a/b", "a\\b", "x\n", "%2e%2e"}) {
    EXPECT_FALSE(DiagramStore::CheckName(bad).ok()) << bad;
  }
  EXPECT_FALSE(DiagramStore::CheckName(std::string(65, 'a')).ok());
  for (const char* good : {"Screen", "give_and_go 2", "v1.2-final"}) {
    EXPECT_TRUE(DiagramStore::CheckName(good).ok()) << good;
  }
}

TEST(DiagramStore, SavesListsReadsAndRemoves) {
  test::TempDir dir;
  DiagramStore store((dir.path() / "diagrams").string());
  auto empty = store.List();
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->empty());  // no directory yet
  ASSERT_TRUE(store.Save("drill", kPlay).ok());
  ASSERT_TRUE(store.Save("b-play", kPlay).ok());
  auto list = store.List();
  ASSERT_TRUE(list.ok());
  ASSERT_EQ(list->size(), 2u);
  EXPECT_EQ((*list)[0].name, "b-play");
  EXPECT_EQ((*list)[1].title, "Drill");
  EXPECT_GT((*list)[1].modified, 0);
  auto text = store.Read("drill");
  ASSERT_TRUE(text.ok());
  EXPECT_EQ(text.value(), kPlay);
  // Only the two files: the temp files of the atomic writes are gone.
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir.path() / "diagrams"))
    files += entry.is_regular_file();
  EXPECT_EQ(files, 2u);
  ASSERT_TRUE(store.Remove("drill").ok());
  EXPECT_EQ(store.Read("drill").error().code, ErrorCode::kNotFound);
  EXPECT_EQ(store.Remove("drill").error().code, ErrorCode::kNotFound);
}

TEST(DiagramStore, RefusesWhatIsNotADiagram) {
  test::TempDir dir;
  DiagramStore store((dir.path() / "diagrams").string());
  auto bad =
      store.Save("x", R"({"players": [], "elements": [], "court": {"rim": [0, 0]}, "plyers": 1})");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("x.json: /plyers: unknown key"), std::string::npos)
      << bad.error().message;
  EXPECT_FALSE(store.Save("y", "not json").ok());
  EXPECT_FALSE(store.Save("../escape", kPlay).ok());
  EXPECT_FALSE(fs::exists(dir.path() / "escape.json"));
  // Infeasible but readable diagrams are work in progress: saved.
  EXPECT_TRUE(store
                  .Save("wip", R"({"court": {"rim": [0, 0]},
    "players": [{"id": "A1", "team": "offense", "start": [0, 6]}],
    "elements": [{"type": "pass", "from": "A1", "to": "A9"}]})")
                  .ok());
}

}  // namespace
}  // namespace mogra
