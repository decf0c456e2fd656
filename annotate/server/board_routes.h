// The tactics board's HTTP resource group, /api/board/… (docs/board.md), served by the
// annotator's server (same binary, port, token check, body limit and timeouts: the pre-routing
// token handler and the payload limit of AnnotateServer apply to these routes too). The routes
// parse, call board/BoardService and print; they never run a synthesis themselves.
//
// httplib stays out of this header.
#pragma once

#include <memory>
#include <string>

#include "board/board_service.h"
#include "board/diagram_store.h"
#include "core/result.h"

namespace httplib {
class Server;
}

namespace mogra {

class BoardRoutes {
 public:
  // Opens the board's service over the annotator's database and grammar (the clip library loads
  // in the background); saved diagrams live in <db>/diagrams/.
  static Result<std::unique_ptr<BoardRoutes>> Create(const std::string& db_path,
                                                     const std::string& grammar_path);
  ~BoardRoutes();

  // Adds the /api/board/ routes and enlarges the server's thread pool (each open progress
  // stream holds a thread). Call before the server listens.
  void Register(httplib::Server& server);
  // Cancels every run and ends every progress stream, so that the server can stop at once.
  void Stop();

  BoardService& service() { return *service_; }

 private:
  BoardRoutes(std::unique_ptr<BoardService> service, std::string diagrams_directory);
  std::unique_ptr<BoardService> service_;
  DiagramStore store_;
};

}  // namespace mogra
