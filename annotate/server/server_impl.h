// The annotator server's state and its route groups (internal to annotate/server): server.cpp
// (set-up, static files, takes, info, the board's group from board_routes.cpp), take_routes.cpp
// (the take browser's listing), frames.cpp (the
// frame stream), clip_routes.cpp (clips and proposals), annotation_routes.cpp (events, relations,
// validation, symbols, undo), agreement_routes.cpp (label tracks and their agreement).
#pragma once

#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <httplib.h>
#pragma GCC diagnostic pop

#include "annotate/server/board_routes.h"
#include "annotate/server/request.h"
#include "annotate/server/server.h"
#include "db/clips.h"
#include "db/label_propagation.h"
#include "db/library.h"
#include "grammars/earley.h"
#include "grammars/grammar.h"

namespace mogra {

struct AnnotateServer::Impl {
  using json = nlohmann::json;
  using HttpError = annotate_http::HttpError;
  using Reply = std::variant<json, HttpError>;

  AnnotateOptions options;
  Library library;
  std::optional<Grammar> grammar;        // none when the server runs without one
  std::unique_ptr<EarleyParser> parser;  // over *grammar
  std::mutex mutex;                      // the library and the parser
  httplib::Server http;
  std::unique_ptr<BoardRoutes> board;  // the tactics board's /api/board/ group
  // The learning loop (docs/annotator.md): every clip's kNN feature and the confirmed set, built
  // on first need (the proposal queue or an edit), then kept in step by every edit.
  // It learns one label track's confirmed clips for that track's proposals (tracks do not label
  // each other): an edit on another track rebuilds it for that one.
  std::unique_ptr<LiveLabels> live_labels;
  std::optional<std::string> live_labels_track;
  int port = 0;
  int listening_socket = -1;  // owned by `http`; kept to raise its backlog after the bind

  Impl(AnnotateOptions o, Library l, std::optional<Grammar> g);

  static void Send(httplib::Response& res, int status, const json& body);
  static void SendError(httplib::Response& res, const HttpError& e);
  // Runs `fn` under the lock; fn returns a json body (status ok_status) or an error.
  template <class Fn>
  void Handle(httplib::Response& res, Fn&& fn, int ok_status = 200) {
    std::lock_guard lock(mutex);
    Reply out = fn();
    if (auto* e = std::get_if<HttpError>(&out)) return SendError(res, *e);
    Send(res, ok_status, std::get<json>(out));
  }
  // Handle for a route that takes a JSON body: fn(body) once it parsed (a 400 when it does not).
  template <class Fn>
  void HandleBody(const httplib::Request& req, httplib::Response& res, Fn&& fn,
                  int ok_status = 200) {
    Handle(
        res,
        [&]() -> Reply {
          auto parsed = annotate_http::Body::Parse(req.body);
          if (auto* e = std::get_if<HttpError>(&parsed)) return *e;
          return fn(std::get<annotate_http::Body>(parsed));
        },
        ok_status);
  }
  // The same on one resource (/api/clips/N…): fn(id, body), the path's id checked first (a 404
  // `missing` when it is not one), then the body.
  template <class Fn>
  void HandleIdBody(const httplib::Request& req, httplib::Response& res, const char* missing,
                    Fn&& fn, int ok_status = 200) {
    Handle(
        res,
        [&]() -> Reply {
          auto id = PathId(req);
          if (!id) return HttpError{404, missing};
          auto parsed = annotate_http::Body::Parse(req.body);
          if (auto* e = std::get_if<HttpError>(&parsed)) return *e;
          return fn(*id, std::get<annotate_http::Body>(parsed));
        },
        ok_status);
  }
  // The author of a request: its X-Mogra-User header when that is a plain name, else --who.
  std::string Who(const httplib::Request& req) const;
  // The label track of a request: its X-Mogra-Track header ("default" or an annotator's name;
  // refused with a 400 before routing when it is not one word), else the server's --track.
  std::optional<std::string> Track(const httplib::Request& req) const;
  static std::optional<int64_t> PathId(const httplib::Request& req, size_t index = 1);
  // 409 with the clip's current state (null when it no longer exists).
  HttpError Conflict(ClipStore& store, int64_t clip_id, const Error& error);
  // The same for an event: "current_event".
  HttpError EventConflict(ClipStore& store, int64_t event_id, const Error& error);
  bool InGrammar(const std::string& symbol) const;

  // The learning loop brought in line with the catalog (built first when there is none);
  // writes the proposals that changed unless `write` is false. The reply's "propagation":
  // {clips, confirmed, changed, relabelled, changed_clips, ms}, or {error} (the edit stands).
  json Propagate(ClipStore& store, const std::string& command, bool write = true);
  // Runs `edit` (its ClipStore calls on `store`) and Propagate as one ClipStore command: one
  // transaction, one batch of the annotation log, so one undo takes back the edit and what it
  // propagated. The edit's json reply gets "propagation".
  template <class Fn>
  Reply EditAndPropagate(ClipStore& store, const std::string& command, Fn&& edit) {
    auto open = store.BeginCommand(command);
    if (!open) return annotate_http::FromError(open.error());
    Reply out = edit();
    if (std::holds_alternative<HttpError>(out)) return out;  // the command rolls back
    json& body = std::get<json>(out);
    body["propagation"] = Propagate(store, command);
    if (Status committed = open->Commit(); !committed) {
      live_labels.reset();  // rebuilt from the catalog at the next need
      return annotate_http::FromError(committed.error());
    }
    return out;
  }
  json Info();
  Reply Validation(int64_t take_id, const std::optional<std::string>& track);
  Result<std::vector<float>> LoadFrames(int64_t take_id, bool positions, uint32_t first,
                                        uint32_t end);
  void Frames(const httplib::Request& req, httplib::Response& res);

  void Routes();          // every route group below, and the server's own settings
  void TakeListRoutes();  // take_routes.cpp: /api/takes, /api/takes/browse, /api/takes/next
  void ClipRoutes();
  void AnnotationRoutes();
  void AgreementRoutes();  // /api/tracks, /api/agreement (agreement_routes.cpp)
};

}  // namespace mogra
