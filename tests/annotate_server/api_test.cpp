// Every endpoint of the annotator's API, the bad cases (400, 404, 409, 413, 416, 401) and static
// files (no traversal), against a server on a free loopback port.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <thread>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <httplib.h>
#pragma GCC diagnostic pop

#include "annotate/server/server.h"
#include "db/clips.h"
#include "db/import.h"
#include "db/library.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

using json = nlohmann::json;

class ApiTest : public ::testing::Test {
 protected:
  void SetUp() override { Start(""); }
  void TearDown() override { StopServer(); }

  void Start(const std::string& token,
             std::string grammar = std::string(MOGRA_SOURCE_DIR) + "/grammars/basketball.mg") {
    db_ = (dir_ / "api.mogra").string();
    if (!std::filesystem::exists(db_)) {
      auto library = Library::Create(db_);
      ASSERT_TRUE(library.ok()) << library.error().message;
      test::WriteTextFile(dir_ / "a.bvh", test::TinyBvh(240));
      test::WriteTextFile(dir_ / "b.bvh", test::TinyBvh(120));
      ImportOptions options;
      options.inputs = {(dir_ / "a.bvh").string(), (dir_ / "b.bvh").string()};
      options.session = "s1";
      options.performer = "Ana";
      options.jobs = 1;
      auto report = ImportFiles(*library, options);
      ASSERT_TRUE(report.ok());
      ASSERT_EQ(report->imported, 2u);
    }
    AnnotateOptions options;
    options.db_path = db_;
    options.grammar_path = grammar;
    options.port = 0;
    options.token = token;
    options.who = "tester";
    options.max_body_bytes = 4096;
    auto server = AnnotateServer::Create(options);
    ASSERT_TRUE(server.ok()) << server.error().message;
    server_ = std::move(*server);
    thread_ = std::thread([this] { server_->Run(); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
    for (int i = 0; i < 200; ++i) {  // until it answers
      if (client_->Get("/index.html")) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  void StopServer() {
    if (!server_) return;
    server_->Stop();
    thread_.join();
    server_.reset();
  }

  json Json(const httplib::Result& res) { return json::parse(res->body, nullptr, false); }
  httplib::Result Post(const std::string& path, const json& body) {
    return client_->Post(path.c_str(), body.dump(), "application/json");
  }
  httplib::Result Patch(const std::string& path, const json& body) {
    return client_->Patch(path.c_str(), body.dump(), "application/json");
  }
  json Get(const std::string& path, const httplib::Headers& headers = {}) {
    auto res = client_->Get(path.c_str(), headers);
    EXPECT_TRUE(res) << path;
    return res ? Json(res) : json();
  }
  json NewClip(int first, int end, const std::string& symbol = "walk", int64_t take = 1) {
    auto res =
        Post("/api/clips", {{"take", take}, {"first", first}, {"end", end}, {"symbol", symbol}});
    EXPECT_TRUE(res);
    EXPECT_EQ(res->status, 201) << res->body;
    return Json(res);
  }

  test::TempDir dir_;
  std::string db_;
  std::unique_ptr<AnnotateServer> server_;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(ApiTest, InfoListsTheGrammarsTerminals) {
  auto res = client_->Get("/api/info");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  json info = Json(res);
  ASSERT_TRUE(info["terminals"].is_array());
  EXPECT_NE(std::find(info["terminals"].begin(), info["terminals"].end(), "pass"),
            info["terminals"].end());
  EXPECT_TRUE(info["requirements"].contains("pass"));
}

// The take browser's routes: statuses from the clips, counts, groups, paging, `around`, the next
// take to label, and 400s naming the bad parameter.
TEST_F(ApiTest, TakeBrowserListsPagesAndFindsTheNextTakeToLabel) {
  json all = Get("/api/takes");
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0]["status"], "unlabelled");
  EXPECT_EQ(all[0]["clips"], 0);
  EXPECT_TRUE(all[0]["parses"].is_null());
  EXPECT_TRUE(all[0].contains("date"));
  NewClip(0, 50, "catch");
  json page = Get("/api/takes/browse?limit=1");
  EXPECT_EQ(page["total"], 2);
  EXPECT_EQ(page["limit"], 1);
  ASSERT_EQ(page["takes"].size(), 1u);
  EXPECT_EQ(page["takes"][0]["ref"], "take:1");
  EXPECT_EQ(page["takes"][0]["status"], "proposed");
  EXPECT_EQ(page["counts"]["proposed"], 1);
  EXPECT_EQ(page["counts"]["unlabelled"], 1);
  ASSERT_EQ(page["groups"].size(), 1u);
  EXPECT_EQ(page["groups"][0]["session"], "s1");
  EXPECT_EQ(page["groups"][0]["performer"], "Ana");
  EXPECT_EQ(page["groups"][0]["counts"]["total"], 2);
  // The page around take:2, and its place in the list.
  json around = Get("/api/takes/browse?limit=1&around=take:2");
  EXPECT_EQ(around["offset"], 1);
  EXPECT_EQ(around["index"], 1);
  EXPECT_EQ(around["takes"][0]["ref"], "take:2");
  json filtered = Get("/api/takes?status=unlabelled");
  ASSERT_EQ(filtered.size(), 1u);
  EXPECT_EQ(filtered[0]["ref"], "take:2");
  EXPECT_EQ(Get("/api/takes?q=nothing-matches").size(), 0u);
  // Confirmed `catch` alone is no sentence of the basketball grammar: take:1 turns invalid.
  ASSERT_EQ(Post("/api/clips/1/confirm", {{"row_version", 1}})->status, 200);
  json invalid = Get("/api/takes/browse?status=invalid");
  ASSERT_EQ(invalid["takes"].size(), 1u);
  EXPECT_EQ(invalid["takes"][0]["parses"], false);
  EXPECT_EQ(invalid["counts"]["invalid"], 1);
  json next = Get("/api/takes/next?from=take:2&direction=1");
  EXPECT_EQ(next["take"]["ref"], "take:2");  // the only take left to label: itself
  next = Get("/api/takes/next?from=take:2&direction=-1&want=confirmed");
  EXPECT_EQ(next["take"]["ref"], "take:1");
  EXPECT_EQ(next["index"], 0);
  EXPECT_TRUE(Get("/api/takes/next?from=take:1&q=zzz")["take"].is_null());
  for (const char* bad : {"/api/takes/browse?limit=0", "/api/takes/browse?limit=5000",
                          "/api/takes?status=done", "/api/takes/browse?sort=colour",
                          "/api/takes/browse?offset=-1", "/api/takes/browse?around=clip:1",
                          "/api/takes/next?direction=2", "/api/takes/next?from=x"}) {
    auto res = client_->Get(bad);
    ASSERT_TRUE(res) << bad;
    EXPECT_EQ(res->status, 400) << bad << ": " << res->body;
    EXPECT_TRUE(Json(res).contains("error")) << bad;
  }
}

TEST_F(ApiTest, TakesAndSkeleton) {
  auto res = client_->Get("/api/takes");
  ASSERT_TRUE(res);
  json takes = Json(res);
  ASSERT_EQ(takes.size(), 2u);
  EXPECT_EQ(takes[0]["frames"], 240);
  EXPECT_EQ(takes[0]["session"], "s1");
  EXPECT_EQ(Json(client_->Get("/api/takes/1"))["id"], 1);
  auto missing = client_->Get("/api/takes/999");
  EXPECT_EQ(missing->status, 404);
  EXPECT_TRUE(Json(missing)["error"].is_string());
  json skeleton = Json(client_->Get("/api/takes/1/skeleton"));
  EXPECT_EQ(skeleton["joints"].size(), 9u);
  EXPECT_EQ(skeleton["joints"][0]["parent"], -1);
  EXPECT_EQ(client_->Get("/api/takes/999/skeleton")->status, 404);
}

TEST_F(ApiTest, FramesWholeQueryAndRange) {
  auto all = client_->Get("/api/takes/1/frames");
  ASSERT_TRUE(all);
  EXPECT_EQ(all->status, 200);
  const size_t frame_bytes = 9 * 3 * 4;
  ASSERT_EQ(all->body.size(), 240 * frame_bytes);
  EXPECT_EQ(all->get_header_value("X-Mogra-Floats-Per-Frame"), "27");
  EXPECT_EQ(all->get_header_value("Accept-Ranges"), "bytes");
  EXPECT_NE(all->get_header_value("X-Mogra-Frame-Time"), "");

  auto part = client_->Get("/api/takes/1/frames?first=10&end=20");
  ASSERT_TRUE(part);
  EXPECT_EQ(part->status, 200);
  EXPECT_EQ(part->get_header_value("X-Mogra-First"), "10");
  EXPECT_EQ(part->get_header_value("X-Mogra-Frames"), "10");
  EXPECT_EQ(part->body, all->body.substr(10 * frame_bytes, 10 * frame_bytes));

  // A byte range that starts and ends inside frames.
  auto range = client_->Get("/api/takes/1/frames", {{"Range", "bytes=1000-5001"}});
  ASSERT_TRUE(range);
  EXPECT_EQ(range->status, 206);
  EXPECT_EQ(range->get_header_value("Content-Range"),
            "bytes 1000-5001/" + std::to_string(240 * frame_bytes));
  EXPECT_EQ(range->body, all->body.substr(1000, 4002));

  auto channels = client_->Get("/api/takes/1/frames?kind=channels&first=0&end=2");
  EXPECT_EQ(channels->body.size(), 2u * 30 * 4);

  EXPECT_EQ(client_->Get("/api/takes/1/frames?first=300")->status, 400);
  EXPECT_EQ(client_->Get("/api/takes/1/frames?first=20&end=10")->status, 400);
  EXPECT_EQ(client_->Get("/api/takes/1/frames?first=abc")->status, 400);
  EXPECT_EQ(client_->Get("/api/takes/1/frames?kind=bones")->status, 400);
  EXPECT_EQ(client_->Get("/api/takes/999/frames")->status, 404);
  auto suffix = client_->Get("/api/takes/1/frames", {{"Range", "bytes=-100"}});
  ASSERT_TRUE(suffix);
  EXPECT_EQ(suffix->status, 206);
  EXPECT_EQ(suffix->body, all->body.substr(all->body.size() - 100));
  auto open_ended = client_->Get("/api/takes/1/frames", {{"Range", "bytes=6400-"}});
  ASSERT_TRUE(open_ended);
  EXPECT_EQ(open_ended->body, all->body.substr(6400));
  for (const char* bad : {"bytes=0-99999999", "bytes=5-1", "bytes=0-1,4-5", "frames=0-1"}) {
    auto res = client_->Get("/api/takes/1/frames", {{"Range", bad}});
    ASSERT_TRUE(res) << bad;
    EXPECT_EQ(res->status, 416) << bad;
  }
  auto unsatisfiable = client_->Get("/api/takes/1/frames", {{"Range", "bytes=999999-1000000"}});
  ASSERT_TRUE(unsatisfiable);
  EXPECT_EQ(unsatisfiable->status, 416);
}

// Issue 22 items 4 and 15: the API's rows are the CLI's --json rows (db/records_json.h): refs,
// the performer with where it came from, fps rounded (1 / 0.0333333 s is 30.00003…).
TEST_F(ApiTest, RowsHaveTheCliJsonForm) {
  json take = Json(client_->Get("/api/takes/1"));
  EXPECT_EQ(take["ref"], "take:1");
  EXPECT_EQ(take["fps"], 30.0);
  EXPECT_DOUBLE_EQ(take["frame_time"].get<double>(), 0.0333333);
  json clip = NewClip(0, 60);
  EXPECT_EQ(clip["ref"], "clip:" + std::to_string(clip["id"].get<int64_t>()));
  ASSERT_TRUE(clip.contains("performer_from"));
  EXPECT_EQ(clip["performer"], "Ana");  // the take's: the clip has none of its own
  EXPECT_EQ(clip["performer_from"], "take");
  auto event = Post("/api/events", {{"take", 1}, {"frame", 5}, {"kind", "plant"}});
  ASSERT_EQ(event->status, 201) << event->body;
  EXPECT_EQ(Json(event)["ref"], "event:" + std::to_string(Json(event)["id"].get<int64_t>()));
}

TEST_F(ApiTest, CreateClipAndBadRequests) {
  json clip = NewClip(0, 60);
  EXPECT_EQ(clip["symbol"], "walk");
  EXPECT_EQ(clip["status"], "proposed");
  EXPECT_EQ(clip["row_version"], 1);
  EXPECT_EQ(clip["origin"], "annotator");

  auto bad_json = client_->Post("/api/clips", "{not json", "application/json");
  EXPECT_EQ(bad_json->status, 400);
  EXPECT_EQ(Json(bad_json)["error"], "request body is not valid JSON");
  auto array = client_->Post("/api/clips", "[1]", "application/json");
  EXPECT_EQ(array->status, 400);
  auto missing = Post("/api/clips", {{"take", 1}, {"first", 0}, {"symbol", "walk"}});
  EXPECT_EQ(missing->status, 400);
  EXPECT_EQ(Json(missing)["error"], "missing field 'end'");
  auto wrong_type =
      Post("/api/clips", {{"take", 1}, {"first", "0"}, {"end", 5}, {"symbol", "walk"}});
  EXPECT_EQ(Json(wrong_type)["error"], "field 'first' must be an integer");
  auto empty = Post("/api/clips", {{"take", 1}, {"first", 5}, {"end", 5}, {"symbol", "walk"}});
  EXPECT_EQ(Json(empty)["error"], "end must be greater than first");
  auto negative = Post("/api/clips", {{"take", 1}, {"first", -1}, {"end", 5}, {"symbol", "walk"}});
  EXPECT_EQ(negative->status, 400);
  auto no_take = Post("/api/clips", {{"take", 77}, {"first", 0}, {"end", 5}, {"symbol", "walk"}});
  EXPECT_GE(no_take->status, 400);
  EXPECT_LT(no_take->status, 500);
  auto past_end =
      Post("/api/clips", {{"take", 1}, {"first", 0}, {"end", 5000}, {"symbol", "walk"}});
  EXPECT_EQ(past_end->status, 400) << past_end->body;

  auto oversize = client_->Post("/api/clips", std::string(10000, ' '), "application/json");
  ASSERT_TRUE(oversize);
  EXPECT_EQ(oversize->status, 413);
  // Nested deeper than any request needs (within the size limit): a 400 with the position.
  auto deep = client_->Post("/api/clips", std::string(2000, '[') + std::string(2000, ']'),
                            "application/json");
  ASSERT_TRUE(deep);
  EXPECT_EQ(deep->status, 400);
  EXPECT_EQ(Json(deep)["error"],
            "request body:1:65: JSON nested deeper than 64 levels of arrays and objects "
            "(expected at most 64, found more)");

  json listed = Json(client_->Get("/api/takes/1/clips"));
  ASSERT_EQ(listed.size(), 1u);
  EXPECT_EQ(Json(client_->Get("/api/clips?take=1")).size(), 1u);
  EXPECT_EQ(Json(client_->Get("/api/clips?session=s1")).size(), 1u);
  EXPECT_EQ(Json(client_->Get("/api/clips?session=other")).size(), 0u);
  EXPECT_EQ(client_->Get("/api/clips?take=x")->status, 400);
  json one = Json(client_->Get("/api/clips/" + std::to_string(clip["id"].get<int64_t>())));
  EXPECT_TRUE(one["events"].is_array());
  EXPECT_EQ(client_->Get("/api/clips/999")->status, 404);
}

TEST_F(ApiTest, StaleEditsAre409WithTheCurrentState) {
  json clip = NewClip(0, 60);
  const std::string path = "/api/clips/" + std::to_string(clip["id"].get<int64_t>());
  auto first = Patch(path, {{"row_version", 1}, {"symbol", "run"}});
  ASSERT_EQ(first->status, 200) << first->body;
  EXPECT_EQ(Json(first)["row_version"], 2);
  auto stale = Patch(path, {{"row_version", 1}, {"symbol", "dribble"}});
  ASSERT_EQ(stale->status, 409) << stale->body;
  json body = Json(stale);
  EXPECT_EQ(body["current"]["symbol"], "run");
  EXPECT_EQ(body["current"]["row_version"], 2);
  EXPECT_EQ(Json(client_->Get(path.c_str()))["symbol"], "run");  // nothing lost

  EXPECT_EQ(Patch(path, {{"symbol", "run"}})->status, 400);                 // no version
  EXPECT_EQ(Patch(path, {{"row_version", 2}})->status, 400);                // nothing to change
  EXPECT_EQ(Patch(path, {{"row_version", 2}, {"first", 3}})->status, 400);  // half a trim
  EXPECT_EQ(Patch("/api/clips/999", {{"row_version", 1}, {"symbol", "run"}})->status, 404);

  auto trimmed = Patch(path, {{"row_version", 2}, {"first", 5}, {"end", 50}});
  ASSERT_EQ(trimmed->status, 200) << trimmed->body;
  EXPECT_EQ(Json(trimmed)["first"], 5);
  EXPECT_EQ(Post(path + "/confirm", {{"row_version", 2}})->status, 409);
  auto confirmed = Post(path + "/confirm", {{"row_version", 3}});
  ASSERT_EQ(confirmed->status, 200) << confirmed->body;
  EXPECT_EQ(Json(confirmed)["status"], "confirmed");

  EXPECT_EQ(client_->Delete((path + "?row_version=1").c_str())->status, 409);
  EXPECT_EQ(client_->Delete(path.c_str())->status, 400);
  EXPECT_EQ(client_->Delete((path + "?row_version=4").c_str())->status, 200);
  EXPECT_EQ(client_->Get(path.c_str())->status, 404);
  auto gone = Patch(path, {{"row_version", 4}, {"symbol", "walk"}});
  EXPECT_EQ(gone->status, 404);

  auto undo = client_->Post("/api/undo", "", "application/json");
  ASSERT_EQ(undo->status, 200) << undo->body;
  EXPECT_EQ(client_->Get(path.c_str())->status, 200);  // back
}

TEST_F(ApiTest, SplitMergeAndDelete) {
  json clip = NewClip(0, 100);
  const int64_t id = clip["id"];
  const std::string path = "/api/clips/" + std::to_string(id);
  EXPECT_EQ(Post(path + "/split", {{"row_version", 1}, {"frame", 500}})->status, 400);
  EXPECT_EQ(Post(path + "/split", {{"row_version", 9}, {"frame", 40}})->status, 409);
  auto split = Post(path + "/split", {{"row_version", 1}, {"frame", 40}});
  ASSERT_EQ(split->status, 201) << split->body;
  json halves = Json(split);
  EXPECT_EQ(halves["kept"]["end"], 40);
  EXPECT_EQ(halves["added"]["first"], 40);
  const int64_t b = halves["added"]["id"];
  auto stale =
      Post("/api/clips/merge", {{"a", id}, {"b", b}, {"row_version_a", 1}, {"row_version_b", 1}});
  EXPECT_EQ(stale->status, 409);
  EXPECT_TRUE(Json(stale)["current"].is_object());
  auto merged = Post("/api/clips/merge", {{"a", id},
                                          {"b", b},
                                          {"row_version_a", halves["kept"]["row_version"]},
                                          {"row_version_b", halves["added"]["row_version"]}});
  ASSERT_EQ(merged->status, 200) << merged->body;
  EXPECT_EQ(Json(merged)["end"], 100);
  EXPECT_EQ(Post("/api/clips/merge", {{"a", id}})->status, 400);
  EXPECT_EQ(Json(client_->Get("/api/takes/1/clips")).size(), 1u);
}

TEST_F(ApiTest, EventsRelationsValidationProposals) {
  auto event = Post("/api/events", {{"take", 1}, {"frame", 30}, {"kind", "release"}});
  ASSERT_EQ(event->status, 201) << event->body;
  EXPECT_EQ(Json(event)["frame"], 30);
  EXPECT_EQ(Post("/api/events", {{"take", 1}, {"frame", 999}, {"kind", "release"}})->status, 400);
  EXPECT_EQ(Post("/api/events", {{"take", 1}, {"frame", 3}})->status, 400);
  EXPECT_EQ(Post("/api/events", {{"take", 42}, {"frame", 3}, {"kind", "x"}})->status, 404);
  EXPECT_EQ(Json(client_->Get("/api/takes/1/events")).size(), 1u);

  json a = NewClip(0, 60, "pass", 1);
  json b = NewClip(0, 60, "catch", 2);  // another take of the same session
  auto relation = Post("/api/relations", {{"a", a["id"]}, {"b", b["id"]}, {"kind", "pass->catch"}});
  ASSERT_EQ(relation->status, 201) << relation->body;
  json r = Json(relation);
  EXPECT_EQ(r["frame_a"], 30);  // A's release event
  EXPECT_TRUE(r["rel_x"].is_number());
  EXPECT_EQ(Post("/api/relations", {{"a", a["id"]}, {"b", a["id"]}, {"kind", "x"}})->status, 400);
  EXPECT_EQ(Post("/api/relations", {{"a", a["id"]}, {"b", 999}, {"kind", "x"}})->status, 404);
  EXPECT_EQ(Json(client_->Get(
                ("/api/clips/" + std::to_string(a["id"].get<int64_t>())).c_str()))["relations"]
                .size(),
            1u);

  // Validation of confirmed clips: an unknown-looking string fails and names its clip.
  json v0 = Json(client_->Get("/api/takes/1/validation"));
  EXPECT_TRUE(v0["actions"].empty());
  EXPECT_FALSE(v0["suggestions"].empty());
  ASSERT_EQ(Post("/api/clips/" + std::to_string(a["id"].get<int64_t>()) + "/confirm",
                 {{"row_version", 1}})
                ->status,
            200);
  json v1 = Json(client_->Get("/api/takes/1/validation"));
  EXPECT_EQ(v1["actions"], json::array({"pass"}));
  EXPECT_TRUE(v1["message"].is_string());
  EXPECT_EQ(client_->Get("/api/takes/77/validation")->status, 404);

  // Proposals, most confident first.
  Post("/api/clips",
       {{"take", 1}, {"first", 100}, {"end", 120}, {"symbol", "walk"}, {"confidence", 0.2}});
  Post("/api/clips",
       {{"take", 1}, {"first", 130}, {"end", 150}, {"symbol", "run"}, {"confidence", 0.9}});
  EXPECT_EQ(Post("/api/clips",
                 {{"take", 1}, {"first", 160}, {"end", 170}, {"symbol", "run"}, {"confidence", 2}})
                ->status,
            400);
  // (creating them re-proposed them: the learning loop has the confirmed pass to learn from)
  json proposals = Json(client_->Get("/api/proposals?take=1&order=confidence"));
  ASSERT_GE(proposals.size(), 2u);
  for (size_t i = 1; i < proposals.size(); ++i)
    EXPECT_GE(proposals[i - 1]["confidence"], proposals[i]["confidence"]) << proposals.dump();
  // The default queue is the learning loop's: expected gain, highest first.
  json queue = Json(client_->Get("/api/proposals?take=1"));
  ASSERT_EQ(queue.size(), proposals.size());
  for (size_t i = 1; i < queue.size(); ++i)
    EXPECT_GE(queue[i - 1]["gain"], queue[i]["gain"]) << queue.dump();
  EXPECT_EQ(client_->Get("/api/proposals?order=best")->status, 400);
}

TEST_F(ApiTest, StaticFilesOnlyFromTheEmbeddedSet) {
  auto index = client_->Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_NE(index->body.find("mogra annotator"), std::string::npos);
  EXPECT_EQ(client_->Get("/app.js")->get_header_value("Content-Type"),
            "text/javascript; charset=utf-8");
  EXPECT_EQ(client_->Get("/vendor/three.module.min.js")->status, 200);
  for (const char* path :
       {"/../CMakeLists.txt", "/%2e%2e/%2e%2e/etc/passwd", "/vendor/../../README.md",
        "//etc/passwd", "/nope.html", "/api/nothing"}) {
    auto res = client_->Get(path);
    ASSERT_TRUE(res) << path;
    EXPECT_EQ(res->status, 404) << path;
    EXPECT_EQ(res->body.find("root:"), std::string::npos);
  }
}

// Issue 22, item 6: confirming a confirmed clip changes nothing: no new version, no batch in the
// log, so the next undo takes back the real confirm (logged as a confirm, not as a label).
TEST_F(ApiTest, ConfirmingAConfirmedClipIsANoOp) {
  json clip = NewClip(0, 60);
  const std::string path = "/api/clips/" + std::to_string(clip["id"].get<int64_t>());
  auto first = Post(path + "/confirm", {{"row_version", 1}});
  ASSERT_EQ(first->status, 200) << first->body;
  EXPECT_EQ(Json(first)["status"], "confirmed");
  EXPECT_EQ(Json(first)["row_version"], 2);
  auto again = Post(path + "/confirm", {{"row_version", 2}});
  ASSERT_EQ(again->status, 200) << again->body;
  EXPECT_EQ(Json(again)["row_version"], 2);
  // PATCH {confirm} with the clip's own symbol is the same no-op.
  auto patched = Patch(path, {{"row_version", 2}, {"symbol", "walk"}, {"confirm", true}});
  ASSERT_EQ(patched->status, 200) << patched->body;
  EXPECT_EQ(Json(patched)["row_version"], 2);
  EXPECT_EQ(Get(path)["row_version"], 2);

  auto undo = client_->Post("/api/undo", "", "application/json");
  ASSERT_EQ(undo->status, 200) << undo->body;
  EXPECT_EQ(Json(undo)["command"].get<std::string>().rfind("confirm", 0), 0u) << undo->body;
  EXPECT_EQ(Get(path)["status"], "proposed");
}

// Item 22: the proposals on screen above a confidence, accepted in one edit (one undo).
TEST_F(ApiTest, BulkConfirmIsOneBatch) {
  std::vector<json> clips;
  for (int i = 0; i < 3; ++i) {
    auto res = Post("/api/clips", {{"take", 1},
                                   {"first", i * 20},
                                   {"end", i * 20 + 20},
                                   {"symbol", "run"},
                                   {"confidence", 0.9}});
    ASSERT_EQ(res->status, 201) << res->body;
    clips.push_back(Json(res));
  }
  auto stale = Post("/api/clips/confirm", {{"clips",
                                            {{{"id", clips[0]["id"]}, {"row_version", 1}},
                                             {{"id", clips[1]["id"]}, {"row_version", 7}}}}});
  ASSERT_EQ(stale->status, 409) << stale->body;
  EXPECT_EQ(Json(stale)["current"]["id"], clips[1]["id"]);
  EXPECT_EQ(Get("/api/clips/" + std::to_string(clips[0]["id"].get<int64_t>()))["status"],
            "proposed");  // nothing confirmed

  auto ok = Post("/api/clips/confirm", {{"clips",
                                         {{{"id", clips[0]["id"]}, {"row_version", 1}},
                                          {{"id", clips[1]["id"]}, {"row_version", 1}}}}});
  ASSERT_EQ(ok->status, 200) << ok->body;
  ASSERT_EQ(Json(ok)["confirmed"].size(), 2u);
  EXPECT_EQ(Json(ok)["confirmed"][1]["status"], "confirmed");
  EXPECT_EQ(Json(ok)["confirmed"][1]["confidence"], 0.9);  // a confirm keeps the confidence
  EXPECT_EQ(Json(client_->Get("/api/proposals?take=1")).size(), 1u);
  ASSERT_EQ(client_->Post("/api/undo", "", "application/json")->status, 200);
  EXPECT_EQ(Json(client_->Get("/api/proposals?take=1")).size(), 3u);  // both back

  EXPECT_EQ(Json(Post("/api/clips/confirm", {{"clips", json::array()}}))["status"], 400);
  EXPECT_EQ(Json(Post("/api/clips/confirm", {{"clips", {{{"id", 1}}}}}))["error"],
            "/clips/0/row_version must be a positive integer");
  EXPECT_EQ(Json(Post("/api/clips/confirm", {{"clips", {1, 2}}}))["error"],
            "/clips/0 must be an object {id, row_version}");
  EXPECT_EQ(Post("/api/clips/confirm", {{"clips", {{{"id", 999}, {"row_version", 1}}}}})->status,
            404);
}

// Item 17: the database's symbols beside the grammar's, marked when the grammar lacks them.
TEST_F(ApiTest, SymbolsInUseAreListedWithTheGrammarsVerdict) {
  NewClip(0, 20, "walk");
  NewClip(20, 40, "walk-back");
  json confirmed = NewClip(40, 60, "walk-back");
  Post("/api/clips/" + std::to_string(confirmed["id"].get<int64_t>()) + "/confirm",
       {{"row_version", 1}});
  json symbols = Get("/api/symbols");
  ASSERT_EQ(symbols.size(), 2u) << symbols.dump();
  EXPECT_EQ(symbols[0],
            json({{"symbol", "walk"}, {"clips", 1}, {"confirmed", 0}, {"in_grammar", true}}));
  EXPECT_EQ(symbols[1],
            json({{"symbol", "walk-back"}, {"clips", 2}, {"confirmed", 1}, {"in_grammar", false}}));
  EXPECT_EQ(server_->SymbolsOutsideGrammar(), std::vector<std::string>{"walk-back"});

  // The locomotion grammar has them all.
  StopServer();
  Start("", std::string(MOGRA_SOURCE_DIR) + "/grammars/locomotion.mg");
  json info = Get("/api/info");
  EXPECT_EQ(info["grammar_name"], "locomotion");
  // Every label annotate/rules.h proposes is a terminal.
  for (const char* label :
       {"idle", "walk", "walk-back", "walk-left", "walk-right", "run", "dash"}) {
    EXPECT_NE(std::find(info["terminals"].begin(), info["terminals"].end(), label),
              info["terminals"].end())
        << label;
  }
  // A segmented take's string of any of them is valid.
  json a = NewClip(60, 80, "dash");
  Post("/api/clips/" + std::to_string(a["id"].get<int64_t>()) + "/confirm", {{"row_version", 1}});
  json v = Get("/api/takes/1/validation");
  EXPECT_EQ(v["actions"], json::array({"walk-back", "dash"}));
  EXPECT_EQ(v["valid"], true) << v.dump();
  for (const json& s : Get("/api/symbols")) EXPECT_TRUE(s["in_grammar"].get<bool>()) << s.dump();
  EXPECT_TRUE(server_->SymbolsOutsideGrammar().empty());
}

// Item 17: `--grammar ""` is no grammar: no terminals, no verdict, any symbol.
TEST_F(ApiTest, NoGrammar) {
  StopServer();
  Start("", "");
  json info = Get("/api/info");
  EXPECT_TRUE(info["grammar"].is_null());
  EXPECT_TRUE(info["grammar_name"].is_null());
  EXPECT_TRUE(info["terminals"].empty());
  json clip = NewClip(0, 30, "stumble");
  Post("/api/clips/" + std::to_string(clip["id"].get<int64_t>()) + "/confirm",
       {{"row_version", 1}});
  json v = Get("/api/takes/1/validation");
  EXPECT_TRUE(v["valid"].is_null()) << v.dump();
  EXPECT_EQ(v["actions"], json::array({"stumble"}));
  EXPECT_EQ(v["message"], "no grammar");
  EXPECT_EQ(Get("/api/symbols")[0]["in_grammar"], false);
  EXPECT_TRUE(server_->SymbolsOutsideGrammar().empty());
  // Nor a grammar for the tactics board: its API says so instead of a 404.
  auto board = client_->Get("/api/board/info");
  ASSERT_TRUE(board);
  EXPECT_EQ(board->status, 503);
  EXPECT_NE(board->body.find("--board-grammar"), std::string::npos) << board->body;
}

// Item 22: the page's modules and its icon are served (no 404 in the browser's console).
TEST_F(ApiTest, PageModulesAndFavicon) {
  auto icon = client_->Get("/favicon.svg");
  ASSERT_TRUE(icon);
  EXPECT_EQ(icon->status, 200);
  EXPECT_EQ(icon->get_header_value("Content-Type"), "image/svg+xml");
  EXPECT_NE(icon->body.find("<svg"), std::string::npos);
  auto index = client_->Get("/index.html");
  EXPECT_NE(index->body.find("href=\"/favicon.svg\""), std::string::npos);
  // Every module the page imports, transitively from app.js, is embedded.
  std::vector<std::string> todo = {"/app.js"};
  std::set<std::string> seen;
  const std::regex import_from(R"(from '\.?(/[A-Za-z_./]+\.js)')");
  while (!todo.empty()) {
    const std::string module = todo.back();
    todo.pop_back();
    if (!seen.insert(module).second) continue;
    auto res = client_->Get(module.c_str());
    ASSERT_TRUE(res) << module;
    ASSERT_EQ(res->status, 200) << module;
    EXPECT_EQ(res->get_header_value("Content-Type"), "text/javascript; charset=utf-8") << module;
    if (module.rfind("/vendor/", 0) == 0) continue;
    for (std::sregex_iterator m(res->body.begin(), res->body.end(), import_from), end; m != end;
         ++m) {
      todo.push_back((*m)[1].str());
    }
  }
  EXPECT_GE(seen.size(), 10u);  // app.js and the modules it imports
  EXPECT_TRUE(seen.count("/vendor/OrbitControls.js"));
}

// Items 9 and 13: events are listed, renamed, moved and removed through the API; the same kind at
// the same frame twice is a 409 that says so (not a clip conflict); each edit is one undo step.
TEST_F(ApiTest, EventsListEditRemoveAndRefuseDuplicates) {
  auto added = Post("/api/events", {{"take", 1}, {"frame", 30}, {"kind", "release"}});
  ASSERT_EQ(added->status, 201) << added->body;
  json event = Json(added);
  EXPECT_EQ(event["row_version"], 1);
  const std::string path = "/api/events/" + std::to_string(event["id"].get<int64_t>());
  auto twice = Post("/api/events", {{"take", 1}, {"frame", 30}, {"kind", "release"}});
  ASSERT_EQ(twice->status, 409) << twice->body;
  EXPECT_FALSE(Json(twice).contains("current")) << twice->body;  // not a clip's conflict
  EXPECT_NE(Json(twice)["error"].get<std::string>().find("already has a release event at frame 30"),
            std::string::npos)
      << twice->body;
  auto past = Post("/api/events", {{"take", 1}, {"frame", 9999}, {"kind", "release"}});
  EXPECT_EQ(Json(past)["error"], "frame 9999 is past the end of take:1 (240 frames)");
  ASSERT_EQ(Post("/api/events", {{"take", 1}, {"frame", 80}, {"kind", "catch"}})->status, 201);
  ASSERT_EQ(Post("/api/events", {{"take", 2}, {"frame", 10}, {"kind", "release"}})->status, 201);

  EXPECT_EQ(Get("/api/events?take=1").size(), 2u);
  EXPECT_EQ(Get("/api/events?kind=release").size(), 2u);
  EXPECT_EQ(Get("/api/events?take=1&first=50&end=100").size(), 1u);
  EXPECT_EQ(client_->Get("/api/events?take=x")->status, 400);
  EXPECT_EQ(client_->Get("/api/events?take=77")->status, 404);
  EXPECT_EQ(Get(path)["kind"], "release");
  EXPECT_EQ(client_->Get("/api/events/999")->status, 404);

  // Rename, then a stale rename (409 with the event as it is), then move.
  auto renamed = Patch(path, {{"row_version", 1}, {"kind", "plant"}});
  ASSERT_EQ(renamed->status, 200) << renamed->body;
  EXPECT_EQ(Json(renamed)["kind"], "plant");
  EXPECT_EQ(Json(renamed)["row_version"], 2);
  auto stale = Patch(path, {{"row_version", 1}, {"kind", "lift"}});
  ASSERT_EQ(stale->status, 409) << stale->body;
  EXPECT_EQ(Json(stale)["current_event"]["kind"], "plant");
  EXPECT_EQ(Patch(path, {{"row_version", 2}})->status, 400);  // nothing to change
  EXPECT_EQ(Patch(path, {{"kind", "x"}})->status, 400);       // no version
  auto clash = Patch(path, {{"row_version", 2}, {"kind", "catch"}, {"frame", 80}});
  EXPECT_EQ(clash->status, 409) << clash->body;  // a catch is at frame 80 already
  auto moved = Patch(path, {{"row_version", 2}, {"frame", 31}});
  ASSERT_EQ(moved->status, 200) << moved->body;
  EXPECT_EQ(Json(moved)["frame"], 31);

  EXPECT_EQ(client_->Delete(path.c_str())->status, 400);
  EXPECT_EQ(client_->Delete((path + "?row_version=1").c_str())->status, 409);
  auto removed = client_->Delete((path + "?row_version=3").c_str());
  ASSERT_EQ(removed->status, 200) << removed->body;
  EXPECT_EQ(client_->Get(path.c_str())->status, 404);
  EXPECT_EQ(Patch(path, {{"row_version", 3}, {"kind", "x"}})->status, 404);
  // One undo brings back the removal, the next the move.
  ASSERT_EQ(client_->Post("/api/undo", "", "application/json")->status, 200);
  EXPECT_EQ(Get(path)["frame"], 31);
  ASSERT_EQ(client_->Post("/api/undo", "", "application/json")->status, 200);
  EXPECT_EQ(Get(path)["frame"], 30);
}

// Item 21: undo is per author by default: one author's Ctrl+Z never reverts another's edit.
TEST_F(ApiTest, UndoIsPerAuthor) {
  const httplib::Headers ana = {{"X-Mogra-User", "ana"}}, bo = {{"X-Mogra-User", "bo"}};
  auto a = client_->Post("/api/clips", ana,
                         json({{"take", 1}, {"first", 0}, {"end", 20}, {"symbol", "walk"}}).dump(),
                         "application/json");
  ASSERT_EQ(a->status, 201);
  auto b = client_->Post("/api/clips", bo,
                         json({{"take", 1}, {"first", 20}, {"end", 40}, {"symbol", "run"}}).dump(),
                         "application/json");
  ASSERT_EQ(b->status, 201);
  auto undo = client_->Post("/api/undo", ana, "", "application/json");
  ASSERT_EQ(undo->status, 200) << undo->body;
  EXPECT_EQ(Json(undo)["who"], "ana");
  json left = Get("/api/takes/1/clips");
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left[0]["symbol"], "run");  // bo's clip stays
  // Nothing more of ana's: 404, and bo's edit is still there.
  auto none = client_->Post("/api/undo", ana, "", "application/json");
  EXPECT_EQ(none->status, 404) << none->body;
  EXPECT_EQ(Get("/api/takes/1/clips").size(), 1u);
  // {"anyone": true} takes whoever's is latest.
  auto anyone =
      client_->Post("/api/undo", ana, json({{"anyone", true}}).dump(), "application/json");
  ASSERT_EQ(anyone->status, 200) << anyone->body;
  EXPECT_EQ(Json(anyone)["who"], "bo");
  EXPECT_TRUE(Get("/api/takes/1/clips").empty());
  EXPECT_EQ(
      client_->Post("/api/undo", ana, json({{"anyone", 1}}).dump(), "application/json")->status,
      400);
}

// Item 9: the same relation twice is a 409.
TEST_F(ApiTest, DuplicateRelationIsRefused) {
  json a = NewClip(0, 60, "pass", 1);
  json b = NewClip(0, 60, "catch", 2);
  json body = {{"a", a["id"]}, {"b", b["id"]}, {"kind", "pass->catch"}};
  ASSERT_EQ(Post("/api/relations", body)->status, 201);
  auto again = Post("/api/relations", body);
  EXPECT_EQ(again->status, 409) << again->body;
  EXPECT_NE(Json(again)["error"].get<std::string>().find("already related"), std::string::npos)
      << again->body;
  EXPECT_EQ(Get("/api/clips/" + std::to_string(a["id"].get<int64_t>()))["relations"].size(), 1u);
}

// Issue 12: the session rule is the library's (ClipStore::AddRelation); the route only maps it
// to a 400 with the library's sentence.
TEST_F(ApiTest, RelationsAcrossSessionsAreRefused) {
  {
    auto library = Library::Open(db_);
    ASSERT_TRUE(library.ok()) << library.error().message;
    test::WriteTextFile(dir_ / "c.bvh", test::TinyBvh(90));
    ImportOptions options;
    options.inputs = {(dir_ / "c.bvh").string()};  // no session
    auto report = ImportFiles(*library, options);
    ASSERT_TRUE(report.ok() && report->imported == 1u);
  }
  json a = NewClip(0, 60, "pass", 1);
  json c = NewClip(0, 60, "catch", 3);
  auto refused = Post("/api/relations", {{"a", a["id"]}, {"b", c["id"]}, {"kind", "pass->catch"}});
  ASSERT_EQ(refused->status, 400) << refused->body;
  EXPECT_EQ(Json(refused)["error"],
            "clips of different takes must belong to one session: clip:1 is in take:1 (session "
            "'s1'), clip:2 in "
            "take:3 (no session)");
  EXPECT_TRUE(Get("/api/clips/" + std::to_string(a["id"].get<int64_t>()))["relations"].empty());
}

// Issue 12: one JSON vocabulary (docs/json.md): a record's "id" and "ref", references to other
// records as "take:N"/"clip:N" strings; input takes the reference or the bare number.
TEST_F(ApiTest, ReferencesAreStringsAndInputTakesBothForms) {
  json take = Get("/api/takes/1");
  EXPECT_EQ(take["id"], 1);
  EXPECT_EQ(take["ref"], "take:1");
  auto by_ref =
      Post("/api/clips", {{"take", "take:1"}, {"first", 0}, {"end", 30}, {"symbol", "pass"}});
  ASSERT_EQ(by_ref->status, 201) << by_ref->body;
  json a = Json(by_ref);
  EXPECT_EQ(a["take"], "take:1");
  EXPECT_EQ(a["ref"], "clip:" + std::to_string(a["id"].get<int64_t>()));
  json b = NewClip(0, 30, "catch", 2);
  EXPECT_EQ(b["take"], "take:2");
  auto relation =
      Post("/api/relations", {{"a", a["ref"]}, {"b", b["id"]}, {"kind", "pass->catch"}});
  ASSERT_EQ(relation->status, 201) << relation->body;
  EXPECT_EQ(Json(relation)["clip_a"], a["ref"]);
  EXPECT_EQ(Json(relation)["clip_b"], b["ref"]);
  EXPECT_EQ(Json(relation)["ref"], "relation:1");
  auto event = Post("/api/events", {{"take", "take:2"}, {"frame", 10}, {"kind", "catch"}});
  ASSERT_EQ(event->status, 201) << event->body;
  EXPECT_EQ(Json(event)["take"], "take:2");
  EXPECT_EQ(Get("/api/clips?take=take:2").size(), 1u);
  EXPECT_EQ(Get("/api/events?take=take:2").size(), 1u);
  EXPECT_EQ(Get("/api/takes/1/validation")["take"], "take:1");
  auto wrong_kind =
      Post("/api/clips", {{"take", "clip:1"}, {"first", 0}, {"end", 5}, {"symbol", "walk"}});
  EXPECT_EQ(wrong_kind->status, 400);
  EXPECT_EQ(Json(wrong_kind)["error"], "field 'take' must be a take reference (\"take:N\" or N)");
}

TEST_F(ApiTest, TokenRequiredWhenSet) {
  StopServer();
  Start("s3cret-token");
  EXPECT_EQ(client_->Get("/api/info")->status, 401);
  EXPECT_EQ(client_->Get("/api/info", {{"Authorization", "Bearer wrong"}})->status, 401);
  EXPECT_EQ(client_->Get("/api/info", {{"Authorization", "Bearer s3cret-token"}})->status, 200);
  EXPECT_EQ(client_->Get("/api/info?token=s3cret-token")->status, 200);
  EXPECT_EQ(client_->Post("/api/undo", "", "application/json")->status, 401);
  EXPECT_EQ(client_->Get("/")->status, 200);  // the page itself carries no data
}

TEST_F(ApiTest, StopKeepsCommittedEdits) {
  json clip = NewClip(10, 20);
  StopServer();
  auto library = Library::Open(db_);
  ASSERT_TRUE(library.ok());
  auto stored = ClipStore(*library, "x").Get(clip["id"]);
  ASSERT_TRUE(stored.ok());
  EXPECT_EQ(stored->first, 10u);
}

}  // namespace
}  // namespace mogra

namespace mogra {
namespace {

// Issue 15: label by example. walker.bvh (tests/cli/data) walks three identical 30-frame
// cycles; one marked cycle finds the other two (and nothing in the two still tiny takes), and
// one undo takes the proposals back.
TEST_F(ApiTest, SimilarClipsAreProposedFromOneExample) {
  {
    auto library = Library::Open(db_);
    ASSERT_TRUE(library.ok()) << library.error().message;
    ImportOptions options;
    options.inputs = {std::string(MOGRA_SOURCE_DIR) + "/tests/cli/data/walker.bvh"};
    options.session = "s1";
    auto report = ImportFiles(*library, options);
    ASSERT_TRUE(report.ok() && report->imported == 1u);
  }
  json example = NewClip(0, 30, "walk", 3);
  const std::string path = "/api/clips/" + std::to_string(example["id"].get<int64_t>());
  auto found = Post(path + "/similar", json::object());
  ASSERT_TRUE(found);
  ASSERT_EQ(found->status, 200) << found->body;
  json out = Json(found);
  ASSERT_EQ(out["proposals"].size(), 2u) << out.dump();
  EXPECT_EQ(out["proposals"][0]["take"], "take:3");
  EXPECT_EQ(out["proposals"][0]["first"], 30);
  EXPECT_EQ(out["proposals"][0]["end"], 60);
  EXPECT_EQ(out["proposals"][1]["first"], 60);
  EXPECT_EQ(out["proposals"][0]["example"], "clip:" + std::to_string(example["id"].get<int>()));
  EXPECT_GT(out["proposals"][0]["confidence"].get<double>(), 0.9);
  EXPECT_EQ(out["result"]["added"], 2);
  EXPECT_TRUE(out["failed"].is_array());
  // The marked clip (proposed, as a person drew it) stays; two proposals join it.
  json clips = Get("/api/clips?take=3&status=proposed");
  ASSERT_EQ(clips.size(), 3u) << clips.dump();
  EXPECT_EQ(clips[0]["origin"], "annotator");
  EXPECT_EQ(clips[1]["origin"], "segment:examples");
  EXPECT_EQ(clips[2]["origin"], "segment:examples");
  // Fewer takes; bad bodies.
  auto only = Post(path + "/similar", {{"takes", {"take:1"}}});
  ASSERT_EQ(only->status, 200) << only->body;
  EXPECT_TRUE(Json(only)["proposals"].empty());
  EXPECT_EQ(Post(path + "/similar", {{"takes", {"clip:1"}}})->status, 400);
  EXPECT_EQ(Post(path + "/similar", {{"takes", {"take:99"}}})->status, 404);
  EXPECT_EQ(Post(path + "/similar", {{"min_confidence", 2}})->status, 400);
  EXPECT_EQ(Post("/api/clips/999/similar", json::object())->status, 404);
  // One undo removes both proposals.
  auto undo = client_->Post("/api/undo", "", "application/json");
  ASSERT_EQ(undo->status, 200) << undo->body;
  EXPECT_EQ(Get("/api/clips?take=3&status=proposed").size(), 1u);
}

// A second server on the port in use is refused (never split the connections with the first), and
// a client that keeps its connection is served on it for more than httplib's default 5 requests.
TEST_F(ApiTest, ThePortInUseIsRefusedAndConnectionsAreKept) {
  AnnotateOptions options;
  options.db_path = db_;
  options.grammar_path = "";
  options.port = server_->port();
  auto second = AnnotateServer::Create(options);
  ASSERT_FALSE(second.ok());
  EXPECT_NE(second.error().message.find("in use"), std::string::npos) << second.error().message;

  int connections = 0;
  client_->set_keep_alive(true);
  client_->set_socket_options([&connections](socket_t) { ++connections; });
  for (int i = 0; i < 50; ++i) ASSERT_EQ(client_->Get("/api/info")->status, 200);
  EXPECT_EQ(connections, 1);
  client_->stop();  // else the server's stop waits for this idle connection's keep-alive timeout
}

// Two annotators through the API: X-Mogra-Track scopes reads and writes, an edit of the other
// track's clip is refused, and GET /api/agreement reports on the two (kappa by hand: 240 frames,
// default walk [0,120) run [120,240), bob walk [0,100) run [100,240): agreed 220,
// sum n_k m_k = 120·100 + 120·140 = 28800, kappa = (240·220 − 28800) / (240² − 28800) =
// 24000/28800).
TEST_F(ApiTest, TracksAndAgreement) {
  NewClip(0, 120, "walk");
  NewClip(120, 240, "run");
  const httplib::Headers bob = {{"X-Mogra-Track", "bob"}, {"X-Mogra-User", "bob"}};
  auto post_bob = [&](int first, int end, const char* symbol) {
    return client_->Post(
        "/api/clips", bob,
        json{{"take", 1}, {"first", first}, {"end", end}, {"symbol", symbol}}.dump(),
        "application/json");
  };
  auto walk = post_bob(0, 100, "walk");
  ASSERT_TRUE(walk);
  ASSERT_EQ(walk->status, 201) << walk->body;
  EXPECT_EQ(Json(walk)["track"], "bob");
  ASSERT_EQ(post_bob(100, 240, "run")->status, 201);
  EXPECT_EQ(Get("/api/takes/1/clips").size(), 2u);
  EXPECT_EQ(Get("/api/takes/1/clips")[0]["track"], "default");
  json bobs = Get("/api/takes/1/clips", bob);
  ASSERT_EQ(bobs.size(), 2u);
  EXPECT_EQ(bobs[0]["end"], 100);
  // Bob cannot relabel the default track's clip; "default" names it explicitly.
  const int64_t first_default = Get("/api/takes/1/clips")[0]["id"];
  auto relabel =
      client_->Patch("/api/clips/" + std::to_string(first_default), bob,
                     json{{"symbol", "jog"}, {"row_version", 1}}.dump(), "application/json");
  ASSERT_TRUE(relabel);
  EXPECT_EQ(relabel->status, 400) << relabel->body;
  EXPECT_NE(relabel->body.find("on the default track"), std::string::npos) << relabel->body;
  EXPECT_EQ(Get("/api/takes/1/clips", {{"X-Mogra-Track", "default"}})[0]["symbol"], "walk");
  auto bad_track = client_->Get("/api/takes/1/clips", {{"X-Mogra-Track", "two words"}});
  ASSERT_TRUE(bad_track);
  EXPECT_EQ(bad_track->status, 400);

  json tracks = Get("/api/tracks");
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_EQ(tracks[0]["track"], "default");
  EXPECT_EQ(tracks[1]["track"], "bob");
  EXPECT_EQ(tracks[1]["clips"], 2);

  json report = Get("/api/agreement?who=default&who=bob");
  ASSERT_TRUE(report["overall"]["kappa"].is_number()) << report.dump();
  EXPECT_NEAR(report["overall"]["kappa"].get<double>(), 24000.0 / 28800.0, 1e-12);
  EXPECT_EQ(report["overall"]["frames"], 240);
  EXPECT_EQ(report["takes"], json::array({"take:1"}));
  ASSERT_EQ(report["disagreements"].size(), 1u);
  EXPECT_EQ(report["disagreements"][0], (json{{"take", "take:1"},
                                              {"first", 100},
                                              {"end", 120},
                                              {"frames", 20},
                                              {"a", "walk"},
                                              {"b", "run"}}));
  EXPECT_EQ(report["boundaries"]["matched"], 0);  // 120 and 100: past the 10-frame tolerance
  json loose = Get("/api/agreement?who=default&who=bob&tolerance=20");
  EXPECT_EQ(loose["boundaries"]["matched"], 1);
  EXPECT_EQ(loose["boundaries"]["mean_frames"], 20.0);
  EXPECT_EQ(Get("/api/agreement?who=default&who=bob&min_frames=21")["disagreements"].size(), 0u);
  EXPECT_EQ(client_->Get("/api/agreement?who=bob")->status, 400);
  EXPECT_EQ(client_->Get("/api/agreement?who=bob&who=bob")->status, 400);
  EXPECT_EQ(client_->Get("/api/agreement?who=bob&who=default&take=99")->status, 404);
  EXPECT_EQ(client_->Get("/api/agreement?who=bob&who=default&tolerance=x")->status, 400);
  EXPECT_EQ(client_->Get("/api/agreement?who=bob&who=default&min_frames=0")->status, 400);
  // Undo is the author's: bob's Ctrl+Z takes back his run, not the default track's.
  auto undo = client_->Post("/api/undo", bob, "{}", "application/json");
  ASSERT_TRUE(undo);
  EXPECT_EQ(undo->status, 200) << undo->body;
  EXPECT_EQ(Get("/api/takes/1/clips", bob).size(), 1u);
  EXPECT_EQ(Get("/api/takes/1/clips").size(), 2u);
  client_->stop();
}

}  // namespace
}  // namespace mogra
