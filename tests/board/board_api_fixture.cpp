#include "tests/board/board_api_fixture.h"

#include <chrono>

#include "tests/support/test_support.h"

namespace mogra::test {

void BoardServer::Start(const std::string& db, const std::string& token, size_t max_body) {
  AnnotateOptions options;
  options.db_path = db;
  options.grammar_path = std::string(MOGRA_SOURCE_DIR) + "/grammars/basketball.mg";
  options.port = 0;
  options.token = token;
  options.who = "board-test";
  options.max_body_bytes = max_body;
  auto server = AnnotateServer::Create(options);
  ASSERT_TRUE(server.ok()) << server.error().message;
  server_ = std::move(*server);
  thread_ = std::thread([this] { server_->Run(); });
  client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
  client_->set_read_timeout(60, 0);
  if (!token.empty()) client_->set_bearer_token_auth(token.c_str());
  for (int i = 0; i < 200; ++i) {
    if (client_->Get("/board.html")) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void BoardServer::Stop() {
  if (!server_) return;
  server_->Stop();
  thread_.join();
  server_.reset();
}

std::string BoardServer::NewBoard() {
  auto res = Post("/api/board/boards", json::object());
  EXPECT_TRUE(res);
  if (!res) return "";
  EXPECT_EQ(res->status, 201) << res->body;
  return Parse(res).value("board", "");
}

json BoardServer::WaitFor(const std::string& board, const std::function<bool(const json&)>& done,
                          double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  json snapshot;
  while (std::chrono::steady_clock::now() < until) {
    snapshot = Parse(Get("/api/board/boards/" + board));
    if (snapshot.is_object() && done(snapshot)) return snapshot;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ADD_FAILURE() << "timed out waiting on board " << board << ": " << snapshot.dump();
  return snapshot;
}

json ExampleDiagram(const std::string& name) {
  return json::parse(ReadTextFile(std::string(MOGRA_SOURCE_DIR) + "/examples/diagrams/" + name));
}

}  // namespace mogra::test
