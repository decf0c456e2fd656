// Synthesis through the board's API on the curated basketball library (scripts/build-library.sh
// over the sample corpus; skipped without it): a plausible scene whose every download is what
// `mogra synth` writes for that diagram, seed and state; an edit restarting from the previous
// state exactly as `--from` does; newer edits cancelling older runs; cancel; two boards at once;
// a stop during a run that keeps every saved diagram.
#include <gtest/gtest.h>
#include <zip.h>

#include <cstdlib>
#include <filesystem>

#include "db/records_json.h"
#include "tests/board/board_api_fixture.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;
using test::json;
const std::string kSource = MOGRA_SOURCE_DIR;

class BoardSynthesis : public test::CuratedLibraryTest {
 protected:
  void SetUp() override {
    CuratedLibraryTest::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    server_.Start(db());
  }

  uint64_t Submit(const std::string& board, const json& diagram, bool from_previous = true,
                  uint64_t seed = 1) {
    auto res =
        server_.Post("/api/board/boards/" + board + "/runs",
                     {{"diagram", diagram}, {"seed", seed}, {"from_previous", from_previous}});
    EXPECT_TRUE(res);
    if (!res) return 0;
    EXPECT_EQ(res->status, 202) << res->body;
    return test::BoardServer::Parse(res).value("run", uint64_t{0});
  }
  json WaitForRun(const std::string& board, uint64_t run) {
    return server_.WaitFor(board, [run](const json& s) {
      const std::string state = s["run"]["state"];
      return s["run"]["run"] == run &&
             (state == "done" || state == "cancelled" || state == "failed");
    });
  }
  std::string File(const std::string& board, uint64_t run, const std::string& name) {
    auto res = server_.Get("/api/board/boards/" + board + "/files/" + name +
                           "?run=" + std::to_string(run));
    EXPECT_TRUE(res);
    if (!res) return "";
    EXPECT_EQ(res->status, 200) << name << ": " << res->body.substr(0, 300);
    return res->body;
  }
  // `mogra synth` on the same diagram, seed and (optionally) state, into `out`. The diagram and
  // the log go beside `out`: synth replaces its output directory whole and refuses one holding
  // files it did not write.
  void MograSynth(const std::string& diagram_text, const fs::path& out, const fs::path& from = {}) {
    const fs::path diagram = out.string() + ".diagram.json", log = out.string() + ".log";
    test::WriteTextFile(diagram, diagram_text);
    std::string command = "'" + test::MograBinary() + "' --db '" + db() + "' synth '" +
                          diagram.string() + "' -o '" + out.string() +
                          "' --seed 1 --chains 2 --until-plausible --time-limit 10";
    if (!from.empty()) command += " --from '" + from.string() + "'";
    command += " > '" + log.string() + "' 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << test::ReadTextFile(log);
  }
  static json WithoutTimes(json report) {
    report.erase("times_s");
    report.erase("notes");
    return report;
  }
  // Every file of run `run` against `mogra synth`'s in `cli`.
  void ExpectSameFiles(const std::string& board, uint64_t run, const json& result,
                       const fs::path& cli) {
    EXPECT_EQ(File(board, run, "scene.glb"), test::ReadTextFile(cli / "scene.glb"));
    EXPECT_EQ(File(board, run, "court.svg"), test::ReadTextFile(cli / "court.svg"));
    EXPECT_EQ(File(board, run, "state.json"), test::ReadTextFile(cli / "state.json"));
    EXPECT_EQ(WithoutTimes(json::parse(File(board, run, "report.json"))),
              WithoutTimes(json::parse(test::ReadTextFile(cli / "report.json"))));
    const std::string zip = File(board, run, "bvh.zip");
    zip_error_t error;
    zip_error_init(&error);
    zip_source_t* source = zip_source_buffer_create(zip.data(), zip.size(), 0, &error);
    zip_t* archive = zip_open_from_source(source, ZIP_RDONLY | ZIP_CHECKCONS, &error);
    ASSERT_NE(archive, nullptr);
    EXPECT_EQ(static_cast<size_t>(zip_get_num_entries(archive, 0)), result["players"].size());
    for (const json& player : result["players"]) {
      const std::string name = player["id"].get<std::string>() + ".bvh";
      const std::string bvh = test::ReadTextFile(cli / name);
      EXPECT_EQ(File(board, run, name), bvh);
      zip_file_t* file = zip_fopen(archive, name.c_str(), 0);
      ASSERT_NE(file, nullptr) << name;
      std::string entry(bvh.size() + 1, '\0');
      entry.resize(static_cast<size_t>(zip_fread(file, entry.data(), entry.size())));
      zip_fclose(file);
      EXPECT_EQ(entry, bvh) << name;
    }
    zip_close(archive);
  }

  test::BoardServer server_;
};

TEST_F(BoardSynthesis, DownloadsAreWhatMograSynthWritesAndEditsRestartAsFromDoes) {
  const std::string board = server_.NewBoard();
  json diagram = test::ExampleDiagram("pass_and_shoot.json");
  const uint64_t first = Submit(board, diagram, /*from_previous=*/false);
  json done = WaitForRun(board, first);
  ASSERT_EQ(done["run"]["state"], "done") << done.dump();
  const json& result = done["result"];
  EXPECT_EQ(result["run"], first);
  EXPECT_EQ(result["plausible"], true);
  EXPECT_EQ(result["from_previous"], false);
  ASSERT_EQ(result["players"].size(), 4u);
  for (const json& player : result["players"]) {
    ASSERT_FALSE(player["actions"].empty());
    for (const json& action : player["actions"]) {
      // References, as everywhere (docs/json.md); the take is the annotator's link.
      EXPECT_GT(RefFromJson(action["clip"], "clip").value_or(0), 0) << action;
      EXPECT_GT(RefFromJson(action["take"], "take").value_or(0), 0) << action;
      EXPECT_TRUE(action["clip"].is_string() && action["take"].is_string()) << action;
    }
  }
  const std::string text = File(board, first, "diagram.json");
  EXPECT_EQ(json::parse(text), diagram);
  const fs::path cli = dir() / "cli-first";
  MograSynth(text, cli);
  ExpectSameFiles(board, first, result, cli);

  // Move A2's path end by 0.6 m: run 2 restarts from run 1's state, as --from does.
  for (json& e : diagram["elements"]) {
    if (e["type"] == "move" && e["player"] == "A2")
      e["path"].back()[0] = e["path"].back()[0].get<double>() + 0.6;
  }
  const uint64_t second = Submit(board, diagram);
  json edited = WaitForRun(board, second);
  ASSERT_EQ(edited["run"]["state"], "done") << edited.dump();
  EXPECT_EQ(edited["result"]["from_previous"], true);
  EXPECT_EQ(edited["result"]["notes"].back(),
            "restarted from the previous state: 4 of 4 player(s) restored");
  for (const json& player : edited["result"]["players"]) EXPECT_EQ(player["restored"], true);
  // Run 1's files are no longer kept: a clear 409 names the current run.
  auto gone =
      server_.Get("/api/board/boards/" + board + "/files/scene.glb?run=" + std::to_string(first));
  EXPECT_EQ(gone->status, 409);
  const fs::path cli_edit = dir() / "cli-edit";
  MograSynth(File(board, second, "diagram.json"), cli_edit, cli);
  ExpectSameFiles(board, second, edited["result"], cli_edit);
}

TEST_F(BoardSynthesis, ANewerEditCancelsTheOlderRun) {
  const std::string board = server_.NewBoard();
  json diagram = test::ExampleDiagram("give_and_go.json");
  const uint64_t older = Submit(board, diagram, false);
  diagram["players"][0]["start"] = {0.3, 7.5};
  const uint64_t newer = Submit(board, diagram, false);
  EXPECT_EQ(newer, older + 1);
  json done = WaitForRun(board, newer);
  ASSERT_EQ(done["run"]["state"], "done") << done.dump();
  EXPECT_EQ(done["result"]["run"], newer);
  EXPECT_EQ(json::parse(File(board, newer, "diagram.json"))["players"][0]["start"],
            json({0.3, 7.5}));
}

// A path end 40 m away is never met, so the run would go on to its 10 s limit.
json Unreachable() {
  json diagram = test::ExampleDiagram("pass_and_shoot.json");
  for (json& e : diagram["elements"]) {
    if (e["type"] == "move") e["path"] = {{40.0, 40.0}};
  }
  return diagram;
}

TEST_F(BoardSynthesis, CancelEndsARunWithTheBestSceneSoFar) {
  const std::string board = server_.NewBoard();
  const uint64_t run = Submit(board, Unreachable(), false);
  server_.WaitFor(board, [](const json& s) {
    return s["run"]["state"] == "running" && s["run"]["iteration"] > 0;
  });
  auto cancel = server_.Post("/api/board/boards/" + board + "/cancel", json::object());
  EXPECT_EQ(test::BoardServer::Parse(cancel)["cancelled"], run);
  json done = WaitForRun(board, run);
  EXPECT_EQ(done["run"]["state"], "cancelled");
  EXPECT_EQ(done["result"]["cancelled"], true);
  EXPECT_EQ(done["result"]["plausible"], false);
  EXPECT_LT(done["result"]["times_s"]["sampler"].get<double>(), 9.0);
}

TEST_F(BoardSynthesis, TwoBoardsRunWithoutInterfering) {
  const std::string a = server_.NewBoard(), b = server_.NewBoard();
  const uint64_t run_a = Submit(a, Unreachable(), false);
  const uint64_t run_b = Submit(b, test::ExampleDiagram("screen.json"), false);
  json done_b = WaitForRun(b, run_b);
  ASSERT_EQ(done_b["run"]["state"], "done");
  EXPECT_EQ(done_b["result"]["players"].size(), 5u);
  // Board a's run is its own: still running (the unreachable play never becomes plausible), or,
  // when b's run outlasted a's 10 s limit on a loaded machine, done by that limit; never
  // cancelled or replaced by b's.
  const json state_a = test::BoardServer::Parse(server_.Get("/api/board/boards/" + a))["run"];
  EXPECT_EQ(state_a["run"], run_a);
  EXPECT_TRUE(state_a["state"] == "running" || state_a["state"] == "done") << state_a.dump();
  server_.Post("/api/board/boards/" + a + "/cancel", json::object());
  EXPECT_EQ(WaitForRun(a, run_a)["result"]["players"].size(), 4u);
  EXPECT_EQ(test::BoardServer::Parse(server_.Get("/api/board/boards/" + b))["result"]["run"],
            run_b);
}

TEST_F(BoardSynthesis, StoppingDuringARunKeepsEverySavedDiagram) {
  const std::string board = server_.NewBoard();
  Submit(board, Unreachable(), false);
  server_.WaitFor(board, [](const json& s) { return s["run"]["state"] == "running"; });
  const std::string text = test::ExampleDiagram("backdoor.json").dump(2);
  auto saved = server_.client().Put("/api/board/diagrams/backdoor%20v2", text, "application/json");
  ASSERT_EQ(saved->status, 200);
  server_.Stop();  // returns once the run is cancelled and the streams have ended
  server_.Start(db());
  auto back = server_.Get("/api/board/diagrams/backdoor%20v2");
  ASSERT_EQ(back->status, 200);
  EXPECT_EQ(back->body, text);
}

}  // namespace
}  // namespace mogra
