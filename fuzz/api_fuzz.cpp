// The annotator's request bodies: every write route of the API, served by a real AnnotateServer
// on loopback over a small database of two takes (created once per process in a temporary
// directory). An input is "METHOD /path\n" and the body; a first line that names no route picks
// one by its first byte, so mutations move between routes. Any answer is fine except none, a
// 5xx (the server failed, or misread a client error) or a body that is not JSON.
#include <unistd.h>

#include <httplib.h>
#include <array>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "annotate/server/server.h"
#include "core/file_io.h"
#include "db/import.h"
#include "db/library.h"
#include "fuzz/fuzz_targets.h"

namespace mogra::fuzz {
namespace {

struct Route {
  const char* method;
  const char* path;
};

// Clip 1, event 1 and relation targets exist from the start (the body decides the rest).
constexpr std::array<Route, 13> kRoutes = {{
    {"POST", "/api/clips"},
    {"PATCH", "/api/clips/1"},
    {"POST", "/api/clips/1/confirm"},
    {"POST", "/api/clips/confirm"},
    {"POST", "/api/clips/1/split"},
    {"POST", "/api/clips/merge"},
    {"DELETE", "/api/clips/2"},
    {"POST", "/api/events"},
    {"PATCH", "/api/events/1"},
    {"DELETE", "/api/events/2"},
    {"POST", "/api/relations"},
    {"POST", "/api/undo"},
    {"GET", "/api/clips?take=1"},
}};

// A three-joint skeleton with legs, `frames` frames of small rotations.
std::string SmallBvh(int frames) {
  std::string text =
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation "
      "Xrotation Yrotation\n JOINT LeftUpLeg\n {\n  OFFSET 10 0 0\n  CHANNELS 3 Zrotation "
      "Xrotation "
      "Yrotation\n  JOINT LeftLeg\n  {\n   OFFSET 0 -45 0\n   CHANNELS 3 Zrotation Xrotation "
      "Yrotation\n   End Site\n   {\n    OFFSET 0 -45 0\n   }\n  }\n }\n}\nMOTION\nFrames: " +
      std::to_string(frames) + "\nFrame Time: 0.033333\n";
  for (int f = 0; f < frames; ++f) {
    text += "0 90 " + std::to_string(f) + " 0 " + std::to_string(f % 7) + " 0 0 0 0 0 0 0\n";
  }
  return text;
}

class Annotator {
 public:
  Annotator() {
    char pattern[] = "/tmp/mogra-fuzz-api-XXXXXX";
    Check(::mkdtemp(pattern) != nullptr, "a temporary directory");
    dir_ = pattern;
    const std::string db = dir_ + "/api.mogra";
    {
      auto library = Library::Create(db);
      Check(library.ok(), "the fuzz database is created");
      for (const char* name : {"a", "b"}) {
        Check(WriteFileAtomically(dir_ + "/" + name + ".bvh", SmallBvh(name[0] == 'a' ? 240 : 120))
                  .ok(),
              "a take file is written");
      }
      ImportOptions options;
      options.inputs = {dir_ + "/a.bvh", dir_ + "/b.bvh"};
      options.jobs = 1;
      auto report = ImportFiles(*library, options);
      Check(report.ok() && report->imported == 2, "the fuzz takes import");
    }
    AnnotateOptions options;
    options.db_path = db;
    options.port = 0;
    options.who = "fuzz";
    options.max_body_bytes = 1 << 16;
    auto server = AnnotateServer::Create(options);
    Check(server.ok(), "the annotator starts");
    server_ = std::move(server.value());
    thread_ = std::thread([this] { server_->Run(); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
    client_->set_keep_alive(true);
    for (int i = 0; i < 500 && !client_->Get("/api/info"); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    // Something for the clip, event and relation routes to find.
    for (const char* body : {R"({"take":1,"first":0,"end":40,"symbol":"walk"})",
                             R"({"take":1,"first":40,"end":90,"symbol":"run"})",
                             R"({"take":2,"first":0,"end":60,"symbol":"walk"})"}) {
      auto res = client_->Post("/api/clips", body, "application/json");
      Check(res && res->status == 201, "a starting clip is created");
    }
    for (const char* body : {R"({"take":1,"kind":"contact","frame":10})",
                             R"({"take":2,"kind":"contact","frame":20})"}) {
      auto res = client_->Post("/api/events", body, "application/json");
      Check(res && res->status < 300, "a starting event is created");
    }
  }
  ~Annotator() {
    server_->Stop();
    thread_.join();
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  httplib::Result Send(const Route& route, const std::string& body) {
    const std::string method = route.method;
    if (method == "GET") return client_->Get(route.path);
    if (method == "DELETE") return client_->Delete(route.path, body, "application/json");
    if (method == "PATCH") return client_->Patch(route.path, body, "application/json");
    return client_->Post(route.path, body, "application/json");
  }

 private:
  std::string dir_;
  std::unique_ptr<AnnotateServer> server_;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;
};

}  // namespace

int Api(const uint8_t* data, size_t size) {
  static Annotator annotator;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  if (input.empty()) return 0;
  const size_t newline = input.find('\n');
  const std::string_view first_line = input.substr(0, newline);
  const Route* route = &kRoutes[static_cast<uint8_t>(input[0]) % kRoutes.size()];
  for (const Route& r : kRoutes) {
    if (first_line == std::string(r.method) + " " + r.path) route = &r;
  }
  const std::string body(newline == std::string_view::npos ? std::string_view()
                                                           : input.substr(newline + 1));
  auto res = annotator.Send(*route, body);
  Check(static_cast<bool>(res), "the annotator answers");
  if (res->status >= 500) {
    std::fprintf(stderr, "%s %s -> %d %s\n", route->method, route->path, res->status,
                 res->body.c_str());
  }
  Check(res->status < 500, "a request body gets a 2xx or a 4xx, never a 5xx");
  Check(!nlohmann::json::parse(res->body, nullptr, false).is_discarded(), "the answer is JSON");
  return 0;
}

}  // namespace mogra::fuzz
