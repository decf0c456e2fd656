// The board's API on a small database without a clip library: every endpoint, every rejection
// (400 with the reason and where, 401, 404, 409, 413), saved diagrams, the static pages, and
// garbage bodies that must never crash the server. Synthesis itself: synthesis_api_test.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "db/import.h"
#include "db/library.h"
#include "synth/player_colours.h"
#include "tests/board/board_api_fixture.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;
using test::json;

class BoardApi : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = (dir_ / "small.mogra").string();
    auto library = Library::Create(db_);
    ASSERT_TRUE(library.ok()) << library.error().message;
    test::WriteTextFile(dir_ / "a.bvh", test::TinyBvh(120));
    ImportOptions options;
    options.inputs = {(dir_ / "a.bvh").string()};
    options.jobs = 1;
    ASSERT_TRUE(ImportFiles(*library, options).ok());
  }
  void Start(const std::string& token = "", size_t max_body = 1 << 20) {
    server_.Start(db_, token, max_body);
  }
  json Library() {  // once loaded (or found unusable)
    json info;
    for (int i = 0; i < 500; ++i) {
      info = test::BoardServer::Parse(server_.Get("/api/board/info"));
      if (info["library"]["state"] != "loading") break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return info["library"];
  }

  test::TempDir dir_;
  std::string db_;
  test::BoardServer server_;
};

TEST_F(BoardApi, PagesAreServedAndLinked) {
  Start();
  for (const char* path :
       {"/board.html", "/board.js", "/board-editor.js", "/board-court.js", "/board-view3d.js",
        "/board.css", "/vendor/loaders/GLTFLoader.js", "/vendor/utils/BufferGeometryUtils.js"}) {
    auto res = server_.Get(path);
    ASSERT_TRUE(res) << path;
    EXPECT_EQ(res->status, 200) << path;
  }
  EXPECT_NE(server_.Get("/board.html")->body.find("mogra tactics board"), std::string::npos);
  EXPECT_NE(server_.Get("/index.html")->body.find("/board.html"), std::string::npos);
  EXPECT_NE(server_.Get("/board.html")->body.find("annotator"), std::string::npos);
}

TEST_F(BoardApi, InfoSaysWhyTheLibraryIsUnusable) {
  Start();
  json library = Library();
  EXPECT_EQ(library["state"], "unusable");
  EXPECT_NE(library["message"].get<std::string>().find("scripts/build-library.sh"),
            std::string::npos)
      << library.dump();
  json info = test::BoardServer::Parse(server_.Get("/api/board/info"));
  EXPECT_DOUBLE_EQ(info["court"]["half_width"].get<double>(), 7.5);
  EXPECT_DOUBLE_EQ(info["court"]["backboard_from_baseline"].get<double>(), 1.2);
  ASSERT_EQ(info["examples"].size(), 7u);
  EXPECT_EQ(info["examples"][1]["name"], "Screen");
  EXPECT_EQ(info["settings"]["chains"], 2);
  EXPECT_EQ(info["terminals"].size(), 17u);
}

TEST_F(BoardApi, ShippedDiagramsAreServedAsTheyAre) {
  Start();
  for (const char* name : {"pass_and_shoot", "screen", "backdoor", "give_and_go", "double_team",
                           "passing_drills", "weave_pass"}) {
    auto res = server_.Get(std::string("/api/board/examples/") + name);
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200);
    EXPECT_EQ(res->body, test::ReadTextFile(std::string(MOGRA_SOURCE_DIR) + "/examples/diagrams/" +
                                            name + ".json"));
  }
  EXPECT_EQ(server_.Get("/api/board/examples/nothing")->status, 404);
  EXPECT_EQ(server_.Get("/api/board/examples/..%2F..%2Fcatalog")->status, 404);
}

// The reason is CompileDiagram's, word for word what `mogra diagram check --json` prints.
TEST_F(BoardApi, CheckGivesTheCliReasonAndWhere) {
  Start();
  json ok = test::BoardServer::Parse(
      server_.Post("/api/board/check", test::ExampleDiagram("pass_and_shoot.json")));
  EXPECT_EQ(ok["feasible"], true);
  EXPECT_EQ(ok["ball_holder"], "A1");
  EXPECT_EQ(ok["players"][1]["role"], json({"run", "catch", "shoot"}));
  // Each player's kit, from the palette scene.glb and court.svg use: A1 and A2 differ.
  EXPECT_EQ(ok["players"][0]["colour"], HexColour(PlayerColour("offense", 0)));
  EXPECT_EQ(ok["players"][1]["colour"], HexColour(PlayerColour("offense", 1)));
  EXPECT_NE(ok["players"][0]["colour"], ok["players"][1]["colour"]);
  const fs::path infeasible = fs::path(MOGRA_SOURCE_DIR) / "examples/diagrams/infeasible";
  size_t checked = 0;
  for (const auto& entry : fs::directory_iterator(infeasible)) {
    const std::string text = test::ReadTextFile(entry.path());
    auto res = server_.PostText("/api/board/check", text);
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << entry.path() << res->body;
    json check = test::BoardServer::Parse(res);
    EXPECT_EQ(check["feasible"], false) << entry.path();
    const std::string command = "'" + test::MograBinary() + "' diagram check --json '" +
                                entry.path().string() + "' > '" + (dir_ / "cli.json").string() +
                                "'";
    EXPECT_EQ(WEXITSTATUS(std::system(command.c_str())), 1) << entry.path();
    json cli = json::parse(test::ReadTextFile(dir_ / "cli.json"));
    EXPECT_EQ(check["reason"], cli["reason"]) << entry.path();
    EXPECT_EQ(check["message"], "infeasible: " + cli["reason"].get<std::string>());
    ASSERT_TRUE(check["fault"].is_object()) << entry.path();
    ++checked;
  }
  EXPECT_GE(checked, 15u);
  // Where: the element of the reason ("element 2" is index 1), or the players.
  json steps = test::BoardServer::Parse(server_.PostText(
      "/api/board/check", test::ReadTextFile(infeasible / "steps_out_of_order.json")));
  EXPECT_EQ(steps["fault"]["element"], 1);
  json duplicate = test::BoardServer::Parse(server_.PostText(
      "/api/board/check", test::ReadTextFile(infeasible / "duplicate_player.json")));
  EXPECT_TRUE(duplicate["fault"]["element"].is_null());
  EXPECT_EQ(duplicate["fault"]["players"], json({"A1"}));
  json self = test::BoardServer::Parse(
      server_.PostText("/api/board/check", test::ReadTextFile(infeasible / "pass_to_self.json")));
  EXPECT_EQ(self["fault"]["element"], 0);
}

TEST_F(BoardApi, MalformedDiagramsAre400WithTheLocation) {
  Start();
  auto syntax = server_.PostText("/api/board/check", "{\"players\": [,]}");
  ASSERT_TRUE(syntax);
  EXPECT_EQ(syntax->status, 400);
  EXPECT_NE(test::BoardServer::Parse(syntax)["error"].get<std::string>().find("diagram.json:1:"),
            std::string::npos)
      << syntax->body;
  json typo = test::ExampleDiagram("screen.json");
  typo["plyers"] = typo["players"];
  auto pointer = server_.Post("/api/board/check", typo);
  EXPECT_EQ(pointer->status, 400);
  EXPECT_NE(pointer->body.find("/plyers: unknown key"), std::string::npos) << pointer->body;
  json bad_team = test::ExampleDiagram("screen.json");
  bad_team["players"][0]["team"] = "red";
  auto team = server_.Post("/api/board/check", bad_team);
  EXPECT_EQ(team->status, 400);
  EXPECT_NE(team->body.find("/players/0/team"), std::string::npos) << team->body;
}

TEST_F(BoardApi, BoardsAreCreatedReadAndRemoved) {
  Start();
  const std::string id = server_.NewBoard();
  ASSERT_EQ(id.size(), 16u);
  json snapshot = test::BoardServer::Parse(server_.Get("/api/board/boards/" + id));
  EXPECT_EQ(snapshot["board"], id);
  EXPECT_EQ(snapshot["run"]["state"], "idle");
  EXPECT_TRUE(snapshot["result"].is_null());
  EXPECT_NE(server_.NewBoard(), id);
  EXPECT_EQ(server_.Get("/api/board/boards/0123456789abcdef")->status, 404);
  EXPECT_EQ(server_.Get("/api/board/boards/nothex")->status, 404);
  auto cancel = server_.Post("/api/board/boards/" + id + "/cancel", json::object());
  EXPECT_EQ(cancel->status, 200);
  EXPECT_TRUE(test::BoardServer::Parse(cancel)["cancelled"].is_null());
  EXPECT_EQ(server_.Get("/api/board/boards/" + id + "/files/scene.glb")->status, 404);
  EXPECT_EQ(server_.client().Delete(("/api/board/boards/" + id).c_str())->status, 200);
  EXPECT_EQ(server_.Get("/api/board/boards/" + id)->status, 404);
  EXPECT_EQ(server_.Post("/api/board/boards/" + id + "/cancel", json::object())->status, 404);
}

TEST_F(BoardApi, RunRequestsAreChecked) {
  Start();
  const std::string id = server_.NewBoard();
  const std::string runs = "/api/board/boards/" + id + "/runs";
  const json diagram = test::ExampleDiagram("pass_and_shoot.json");
  auto expect_400 = [&](const httplib::Result& res, const std::string& words) {
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 400) << res->body;
    EXPECT_NE(res->body.find(words), std::string::npos) << res->body;
  };
  expect_400(server_.PostText(runs, "{"), "not valid JSON");
  expect_400(server_.PostText(runs, "[1]"), "must be a JSON object");
  expect_400(server_.Post(runs, json::object()), "'diagram'");
  expect_400(server_.Post(runs, {{"diagram", diagram}, {"seed", -1}}), "'seed'");
  expect_400(server_.Post(runs, {{"diagram", diagram}, {"seed", "1"}}), "'seed'");
  expect_400(server_.Post(runs, {{"diagram", diagram}, {"from_previous", 1}}), "'from_previous'");
  json infeasible = diagram;
  size_t pass = 0;
  while (infeasible["elements"][pass]["type"] != "pass") ++pass;
  infeasible["elements"][pass]["to"] = "A1";
  auto rejected = server_.Post(runs, {{"diagram", infeasible}});
  expect_400(rejected, "infeasible: element " + std::to_string(pass + 1) +
                           " (pass A1 → A1): a pass to oneself");
  EXPECT_EQ(test::BoardServer::Parse(rejected)["fault"]["element"], pass);
  EXPECT_EQ(server_.Post("/api/board/boards/0123456789abcdef/runs", {{"diagram", diagram}})->status,
            404);
  // No run was queued by any of them.
  EXPECT_EQ(test::BoardServer::Parse(server_.Get("/api/board/boards/" + id))["run"]["run"], 0);
}

TEST_F(BoardApi, ARunWithoutALibraryFailsWithWhatToDo) {
  Start();
  const std::string id = server_.NewBoard();
  auto res = server_.Post("/api/board/boards/" + id + "/runs",
                          {{"diagram", test::ExampleDiagram("pass_and_shoot.json")}});
  ASSERT_EQ(res->status, 202) << res->body;
  EXPECT_EQ(test::BoardServer::Parse(res)["run"], 1);
  json done = server_.WaitFor(id, [](const json& s) { return s["run"]["state"] == "failed"; });
  EXPECT_NE(done["run"]["error"].get<std::string>().find("build-library.sh"), std::string::npos)
      << done.dump();
  EXPECT_TRUE(done["result"].is_null());
}

TEST_F(BoardApi, ProgressStreamStartsWithTheSnapshot) {
  Start();
  const std::string id = server_.NewBoard();
  std::string received;
  auto res = server_.client().Get(("/api/board/boards/" + id + "/events").c_str(),
                                  [&](const char* data, size_t n) {
                                    received.append(data, n);
                                    return received.find("\n\n") == std::string::npos;
                                  });
  ASSERT_TRUE(received.rfind("event: board\ndata: ", 0) == 0) << received;
  json event = json::parse(received.substr(19, received.find("\n\n") - 19));
  EXPECT_EQ(event["board"], id);
  EXPECT_EQ(event["result_included"], true);
  EXPECT_EQ(server_.Get("/api/board/boards/0123456789abcdef/events")->status, 404);
}

TEST_F(BoardApi, SavedDiagramsLiveInTheDatabaseDirectory) {
  Start();
  const std::string text =
      test::ReadTextFile(std::string(MOGRA_SOURCE_DIR) + "/examples/diagrams/screen.json");
  auto put = server_.client().Put("/api/board/diagrams/my%20screen", text, "application/json");
  ASSERT_TRUE(put);
  EXPECT_EQ(put->status, 200) << put->body;
  EXPECT_EQ(test::ReadTextFile(fs::path(db_) / "diagrams/my screen.json"), text);
  json list = test::BoardServer::Parse(server_.Get("/api/board/diagrams"));
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["name"], "my screen");
  EXPECT_EQ(list[0]["title"], "Screen");
  EXPECT_EQ(server_.Get("/api/board/diagrams/my%20screen")->body, text);
  auto bad = server_.client().Put("/api/board/diagrams/x", "{\"court\": 1}", "application/json");
  EXPECT_EQ(bad->status, 400);
  EXPECT_NE(bad->body.find("x.json: /court"), std::string::npos) << bad->body;
  for (const char* name : {"..%2Fcatalog", "%2E%2E", ".hidden"}) {
    auto res = server_.client().Put((std::string("/api/board/diagrams/") + name).c_str(), text,
                                    "application/json");
    ASSERT_TRUE(res);
    // httplib decodes %2F before routing: "../catalog" matches no route (404); others are 400.
    EXPECT_TRUE(res->status == 400 || res->status == 404) << name << res->body;
  }
  EXPECT_FALSE(fs::exists(fs::path(db_) / "catalog.json"));
  EXPECT_EQ(server_.client().Delete("/api/board/diagrams/my%20screen")->status, 200);
  EXPECT_EQ(server_.Get("/api/board/diagrams/my%20screen")->status, 404);
  EXPECT_EQ(server_.client().Delete("/api/board/diagrams/my%20screen")->status, 404);
}

TEST_F(BoardApi, BodiesAreLimited) {
  Start("", 4096);
  std::string big = test::ExampleDiagram("screen.json").dump();
  big.insert(1, "\"description2\": \"" + std::string(8000, 'x') + "\", ");
  auto res = server_.PostText("/api/board/check", big);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 413);
}

TEST_F(BoardApi, ATokenGuardsTheBoardApiToo) {
  Start("s3cret-token");
  httplib::Client anonymous("127.0.0.1", server_.port());
  EXPECT_EQ(anonymous.Get("/api/board/info")->status, 401);
  EXPECT_EQ(anonymous.Post("/api/board/boards", "{}", "application/json")->status, 401);
  EXPECT_EQ(anonymous.Get("/api/board/info?token=s3cret-token")->status, 200);
  EXPECT_EQ(anonymous.Get("/board.html")->status, 200);    // the page holds no data
  EXPECT_EQ(server_.Get("/api/board/info")->status, 200);  // Bearer
}

// Random and mangled bodies on every writing endpoint: a 4xx, never a crash or a hang.
TEST_F(BoardApi, GarbageNeverCrashesTheServer) {
  Start();
  const std::string id = server_.NewBoard();
  const std::string valid = test::ExampleDiagram("give_and_go.json").dump();
  std::mt19937_64 rng(14);
  for (int i = 0; i < 150; ++i) {
    std::string body = valid;
    const int edits = 1 + static_cast<int>(rng() % 6);
    for (int k = 0; k < edits; ++k) {
      const size_t at = rng() % body.size();
      switch (rng() % 3) {
        case 0:
          body[at] = static_cast<char>(rng() % 256);
          break;
        case 1:
          body.erase(at, 1 + rng() % 8);
          break;
        default:
          body.insert(at, std::string(1 + rng() % 4, "{}[],:\"0e-"[rng() % 10]));
      }
      if (body.empty()) body = "x";
    }
    for (const std::string& path :
         {std::string("/api/board/check"), "/api/board/boards/" + id + "/runs"}) {
      const std::string payload =
          path.find("runs") != std::string::npos ? "{\"diagram\": " + body + "}" : body;
      auto res = server_.PostText(path, payload);
      ASSERT_TRUE(res) << "no answer for " << payload;
      EXPECT_TRUE(res->status == 200 || res->status == 202 || res->status == 400)
          << res->status << " " << res->body;
    }
    auto put = server_.client().Put("/api/board/diagrams/fuzz", body, "application/json");
    ASSERT_TRUE(put);
  }
  EXPECT_EQ(server_.Get("/api/board/info")->status, 200);
}

}  // namespace
}  // namespace mogra
