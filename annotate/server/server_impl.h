// The annotator server's state and its route groups (internal to annotate/server): server.cpp
// (set-up, static files, takes, info, the board's group from board_routes.cpp), frames.cpp (the
// frame stream), clip_routes.cpp (clips and proposals), annotation_routes.cpp (events, relations,
// validation, symbols, undo).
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
  int port = 0;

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
  static std::optional<int64_t> PathId(const httplib::Request& req, size_t index = 1);
  // 409 with the clip's current state (null when it no longer exists).
  HttpError Conflict(ClipStore& store, int64_t clip_id, const Error& error);
  // The same for an event: "current_event".
  HttpError EventConflict(ClipStore& store, int64_t event_id, const Error& error);
  bool InGrammar(const std::string& symbol) const;

  json Info();
  Reply Validation(int64_t take_id);
  Result<std::vector<float>> LoadFrames(int64_t take_id, bool positions, uint32_t first,
                                        uint32_t end);
  void Frames(const httplib::Request& req, httplib::Response& res);

  void Routes();  // every route group below, and the server's own settings
  void ClipRoutes();
  void AnnotationRoutes();
};

}  // namespace mogra
