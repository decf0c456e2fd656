// A mogra annotate server (which serves the board) on a free loopback port, in process, and
// JSON helpers for its /api/board/ routes.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <httplib.h>
#pragma GCC diagnostic pop

#include "annotate/server/server.h"

namespace mogra::test {

using json = nlohmann::json;

class BoardServer {
 public:
  // Starts serving `db` (grammars/basketball.mg). Fails the test on error.
  void Start(const std::string& db, const std::string& token = "", size_t max_body = 1 << 20);
  void Stop();
  ~BoardServer() { Stop(); }

  httplib::Client& client() { return *client_; }
  int port() const { return server_->port(); }

  httplib::Result Get(const std::string& path) { return client_->Get(path.c_str()); }
  httplib::Result Post(const std::string& path, const json& body) {
    return client_->Post(path.c_str(), body.dump(), "application/json");
  }
  httplib::Result PostText(const std::string& path, const std::string& body) {
    return client_->Post(path.c_str(), body, "application/json");
  }
  std::string NewBoard();  // POST /api/board/boards, the id
  // GET /api/board/boards/ID until `done(snapshot)` or the timeout; the last snapshot.
  json WaitFor(const std::string& board, const std::function<bool(const json&)>& done,
               double seconds = 60);
  static json Parse(const httplib::Result& res) {
    return res ? json::parse(res->body, nullptr, false) : json();
  }

 private:
  std::unique_ptr<AnnotateServer> server_;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;
};

// examples/diagrams/NAME as JSON.
json ExampleDiagram(const std::string& name);

}  // namespace mogra::test
