// The annotator's HTTP server: the web app (embedded in the binary) and a JSON API over one
// mogra database. Every write goes through db/ClipStore (one transaction and one annotation-log
// batch each), with the row version the client last saw; a stale edit answers 409 with the
// clip's current state. See docs/annotator.md for the API.
//
// One Library connection serves every request, behind a mutex (a Library is single-threaded).
// httplib stays out of this header.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/result.h"

namespace mogra {

struct AnnotateOptions {
  std::string db_path;
  std::string grammar_path;  // terminals, validation and suggestions; empty: no grammar
  // The tactics board's grammar (diagrams compile and synthesise against it, as `mogra synth
  // --grammar`); empty: grammar_path; both empty: no board (its API answers 503). The
  // annotator's grammar may suit the takes (locomotion) while the board needs the one whose
  // terminals the plays use (basketball).
  std::string board_grammar_path;
  std::string bind = "127.0.0.1";
  int port = 8080;    // 0: any free port (see AnnotateServer::port)
  std::string token;  // non-empty: every /api request needs it (Bearer or ?token=)
  std::string who = "annotator";
  // The label track a request reads and writes when it sends no X-Mogra-Track (nullopt: the
  // default track; `mogra annotate --track NAME`).
  std::optional<std::string> track;
  size_t max_body_bytes = 1 << 20;
};

class AnnotateServer {
 public:
  // Opens the database and the grammar, and binds the socket (nothing is served yet).
  static Result<std::unique_ptr<AnnotateServer>> Create(const AnnotateOptions& options);
  ~AnnotateServer();

  int port() const;
  // The symbols clips of the database use that are not terminals of the grammar (sorted; empty
  // without a grammar): the page offers them marked, a start-up note names them.
  std::vector<std::string> SymbolsOutsideGrammar();
  // Serves until Stop(); in-flight requests finish first.
  void Run();
  // Thread-safe; Run returns once it has stopped.
  void Stop();

  struct Impl;

 private:
  explicit AnnotateServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mogra
