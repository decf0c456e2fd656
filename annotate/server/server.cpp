#include "annotate/server/server.h"

#include <sys/socket.h>

#include <algorithm>
#include <cctype>
#include <string>

#include "annotate/server/server_impl.h"
#include "annotate/server/web_assets.h"
#include "body/body_joints.h"
#include "db/records_json.h"
#include "grammars/mg_reader.h"

namespace mogra {

using namespace annotate_http;

AnnotateServer::Impl::Impl(AnnotateOptions o, Library l, std::optional<Grammar> g)
    : options(std::move(o)), library(std::move(l)), grammar(std::move(g)) {
  if (grammar) parser = std::make_unique<EarleyParser>(*grammar);
}

void AnnotateServer::Impl::Send(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

void AnnotateServer::Impl::SendError(httplib::Response& res, const HttpError& e) {
  json body = e.extra;
  body["error"] = e.message;
  body["status"] = e.status;
  Send(res, e.status, body);
}

std::string AnnotateServer::Impl::Who(const httplib::Request& req) const {
  std::string who = req.get_header_value("X-Mogra-User");
  if (who.empty() || who.size() > 64) return options.who;
  for (char c : who) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
          c == '@')) {
      return options.who;
    }
  }
  return who;
}

std::optional<std::string> AnnotateServer::Impl::Track(const httplib::Request& req) const {
  if (!req.has_header("X-Mogra-Track")) return options.track;
  auto track = ParseTrack(req.get_header_value("X-Mogra-Track"));
  return track ? *track : options.track;  // (an invalid name got its 400 before routing)
}

std::optional<int64_t> AnnotateServer::Impl::PathId(const httplib::Request& req, size_t index) {
  if (req.matches.size() <= index) return std::nullopt;
  return ParseInt(req.matches[index].str());
}

namespace {

// An edit refused for a stale version, or a row removed meanwhile: 409 with `key` holding the row
// as it is now (fetch()), or null and "REF was removed by someone else". Other errors as they are.
template <class Fetch, class ToJson>
HttpError StaleEdit(const Error& error, const char* key, const std::string& ref, Fetch fetch,
                    ToJson to_json) {
  HttpError e = FromError(error);
  if (e.status != 409 && e.status != 404) return e;
  auto current = fetch();
  e.extra[key] = current ? to_json(*current) : json();
  if (!current) {
    e.status = 409;
    e.message = ref + " was removed by someone else";
  }
  return e;
}

}  // namespace

HttpError AnnotateServer::Impl::Conflict(ClipStore& store, int64_t clip_id, const Error& error) {
  return StaleEdit(
      error, "current", "clip:" + std::to_string(clip_id), [&] { return store.Get(clip_id); },
      ClipJson);
}

HttpError AnnotateServer::Impl::EventConflict(ClipStore& store, int64_t event_id,
                                              const Error& error) {
  return StaleEdit(
      error, "current_event", "event:" + std::to_string(event_id),
      [&] { return store.GetEvent(event_id); }, EventJson);
}

bool AnnotateServer::Impl::InGrammar(const std::string& symbol) const {
  if (!grammar) return false;
  const SymbolId id = grammar->find_symbol(symbol);
  return id != kNoSymbol && grammar->is_terminal(id);
}

json AnnotateServer::Impl::Info() {
  json terminals = json::array();
  json requirements = json::object();
  json starts = json::array();
  if (grammar) {
    for (SymbolId s = 0; s < grammar->terminal_count(); ++s) {
      terminals.push_back(grammar->symbol_name(s));
      const TerminalInfo& t = grammar->terminal_info(s);
      requirements[grammar->symbol_name(s)] = {{"events", t.required_events},
                                               {"relations", t.required_relations}};
    }
    for (SymbolId s : grammar->starts()) starts.push_back(grammar->symbol_name(s));
  }
  return {{"db", options.db_path},
          {"grammar", grammar ? json(options.grammar_path) : json()},
          {"grammar_name", grammar ? json(grammar->name()) : json()},
          {"terminals", terminals},
          {"requirements", requirements},
          {"starts", starts},
          {"who", options.who},
          {"track", TrackName(options.track)},
          {"max_body_bytes", options.max_body_bytes}};
}

void AnnotateServer::Impl::Routes() {
  http.set_payload_max_length(options.max_body_bytes);
  http.set_read_timeout(10, 0);
  http.set_write_timeout(30, 0);
  // Token check for the API; static files carry no data.
  http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (req.path.rfind("/api/", 0) != 0) return httplib::Server::HandlerResponse::Unhandled;
    // A track the request names but that is no name: refused, never written to another track.
    if (req.has_header("X-Mogra-Track")) {
      if (auto track = ParseTrack(req.get_header_value("X-Mogra-Track")); !track) {
        SendError(res, {400, "X-Mogra-Track: " + track.error().message});
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    if (options.token.empty()) return httplib::Server::HandlerResponse::Unhandled;
    const std::string auth = req.get_header_value("Authorization");
    if (auth == "Bearer " + options.token) return httplib::Server::HandlerResponse::Unhandled;
    if (req.has_param("token") && req.get_param_value("token") == options.token) {
      return httplib::Server::HandlerResponse::Unhandled;
    }
    SendError(res,
              {401, "this server needs a token: Authorization: Bearer <token> or ?token=<token>"});
    return httplib::Server::HandlerResponse::Handled;
  });
  http.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, const std::exception_ptr& ep) {
        std::string what = "internal error";
        try {
          std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          what = e.what();
        } catch (...) {
        }
        SendError(res, {500, what});
      });
  http.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    if (res.status == 413) return SendError(res, {413, "request body too large"});
    if (res.status == 404) return SendError(res, {404, "no such resource: " + req.path});
    SendError(res, {res.status, "request failed"});
  });

  // Static files: only the embedded set. Anything else (../, %2e%2e, absolute) is a 404.
  auto serve_static = [](const httplib::Request& req, httplib::Response& res) {
    std::string path = req.path == "/" ? "/index.html" : req.path;
    for (const WebAsset& asset : WebAssets()) {
      if (path == asset.path) {
        res.set_header("Cache-Control", "no-cache");
        res.set_header("X-Content-Type-Options", "nosniff");
        res.set_content(std::string(asset.data, asset.size), asset.mime);
        return;
      }
    }
    SendError(res, {404, "no such file: " + req.path});
  };
  http.Get(R"(/(?!api/).*)", serve_static);
  if (board) {
    board->Register(http);
  } else {
    const auto no_board = [](const httplib::Request&, httplib::Response& res) {
      SendError(res, {503,
                      "this server has no tactics board: it was started without a grammar "
                      "for it (mogra annotate --board-grammar grammars/basketball.mg)"});
    };
    const char* pattern = R"(/api/board/.*)";
    http.Get(pattern, no_board).Post(pattern, no_board).Put(pattern, no_board);
    http.Delete(pattern, no_board);
  }

  http.Get("/api/info", [this](const httplib::Request&, httplib::Response& res) {
    Handle(res, [&]() -> Reply { return Info(); });
  });
  TakeListRoutes();
  http.Get(R"(/api/takes/(\d+))", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> Reply {
      auto id = PathId(req);
      if (!id) return HttpError{404, "no such take"};
      auto take = library.GetTake(*id);
      if (!take) return FromError(take.error());
      return TakeJson(*take);
    });
  });
  http.Get(
      R"(/api/takes/(\d+)/skeleton)", [this](const httplib::Request& req, httplib::Response& res) {
        Handle(res, [&]() -> Reply {
          auto id = PathId(req);
          if (!id) return HttpError{404, "no such take"};
          auto take = library.GetTake(*id);
          if (!take) return FromError(take.error());
          auto skeleton = library.LoadSkeleton(take->skeleton_id);
          if (!skeleton) return FromError(skeleton.error());
          json joints = json::array();
          for (uint32_t j = 0; j < skeleton->joint_count(); ++j) {
            const glm::vec3& o = skeleton->offset(j);
            joints.push_back({{"name", skeleton->name(j)},
                              {"parent", skeleton->parent(j)},
                              {"offset", {o.x, o.y, o.z}}});
          }
          json out = {{"take", RecordRef("take", *id)},
                      {"joints", joints},
                      {"channels", skeleton->channel_count()}};
          out["feet"] = json();
          if (auto feet = FindFootJoints(*skeleton)) {
            out["feet"] = {
                {"left", feet->left.foot}, {"right", feet->right.foot}, {"pelvis", feet->pelvis}};
          }
          return out;
        });
      });
  http.Get(R"(/api/takes/(\d+)/frames)",
           [this](const httplib::Request& req, httplib::Response& res) { Frames(req, res); });
  ClipRoutes();
  AnnotationRoutes();
  AgreementRoutes();
}

namespace {

// Connections for a team of annotators and their scripts. httplib's defaults refuse neither a
// second server on the port in use (SO_REUSEPORT: the kernel would split the connections between
// the two servers) nor keep a connection for more than 5 requests, and its backlog of 5 overflows
// when more clients than that reconnect at once: the kernel drops their handshake, and the request
// waits a second for the retransmission or fails (the load test saw both, with 16 clients).
// These are the server's rules whatever front end starts it.
void ListenForATeam(httplib::Server& http, int& listening_socket) {
  http.set_socket_options([&listening_socket](socket_t sock) {
    int yes = 1;  // a restart may bind while the old server's connections are in TIME_WAIT
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
    listening_socket = sock;
  });
  http.set_keep_alive_max_count(1000);  // a browser or a script keeps its connection…
  http.set_keep_alive_timeout(1);       // …while it is busy: a stop waits out idle connections
  // Without it Nagle holds each answer's body until the client's delayed ACK of its headers:
  // 40 ms per request (the load test's p50 went from 88 ms to 9 ms).
  http.set_tcp_nodelay(true);
}

}  // namespace

AnnotateServer::AnnotateServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
AnnotateServer::~AnnotateServer() = default;

Result<std::unique_ptr<AnnotateServer>> AnnotateServer::Create(const AnnotateOptions& options) {
  auto library = Library::Open(options.db_path);
  if (!library) return library.error();
  std::optional<Grammar> grammar;  // an empty path: no grammar
  if (!options.grammar_path.empty()) {
    auto loaded = LoadGrammar(options.grammar_path);
    if (!loaded) return loaded.error();
    grammar.emplace(std::move(*loaded));
  }
  auto impl = std::make_unique<Impl>(options, std::move(*library), std::move(grammar));
  const std::string& board_grammar =
      options.board_grammar_path.empty() ? options.grammar_path : options.board_grammar_path;
  if (!board_grammar.empty()) {  // else no board: its API answers 503
    auto board = BoardRoutes::Create(options.db_path, board_grammar);
    if (!board) return board.error();
    impl->board = std::move(*board);
  }
  impl->Routes();
  ListenForATeam(impl->http, impl->listening_socket);
  if (options.port == 0) {
    impl->port = impl->http.bind_to_any_port(options.bind);
  } else if (impl->http.bind_to_port(options.bind, options.port)) {
    impl->port = options.port;
  } else {
    impl->port = -1;
  }
  if (impl->port <= 0) {
    return MakeError(ErrorCode::kIo, "cannot listen on " + options.bind + ":" +
                                         std::to_string(options.port) +
                                         " (in use, or not an address of this machine)");
  }
  // httplib listens with a backlog of 5, compiled into Debian's library. Linux lets a listening
  // socket be given a new backlog by calling listen() again.
  if (impl->listening_socket >= 0) ::listen(impl->listening_socket, SOMAXCONN);
  return std::unique_ptr<AnnotateServer>(new AnnotateServer(std::move(impl)));
}

std::vector<std::string> AnnotateServer::SymbolsOutsideGrammar() {
  std::lock_guard lock(impl_->mutex);
  std::vector<std::string> out;
  if (!impl_->grammar) return out;
  auto used = ClipStore(impl_->library, impl_->options.who).Symbols();
  if (!used) return out;
  for (const ClipStore::SymbolUse& s : *used) {
    if (!impl_->InGrammar(s.symbol)) out.push_back(s.symbol);
  }
  return out;
}

int AnnotateServer::port() const {
  return impl_->port;
}
void AnnotateServer::Run() {
  impl_->http.listen_after_bind();
}
void AnnotateServer::Stop() {
  if (impl_->board) impl_->board->Stop();  // ends the board's runs and progress streams
  impl_->http.stop();
}

}  // namespace mogra