#include "annotate/server/board_routes.h"

#include <charconv>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string_view>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <httplib.h>
#pragma GCC diagnostic pop

#include "board/board_examples.h"
#include "board/board_files.h"
#include "board/board_json.h"

namespace mogra {

using json = nlohmann::json;

namespace {

// Open progress streams and keep-alive connections each hold one of the server's threads: two
// tabs with six connections each and a stream need more than httplib's default of 8.
constexpr size_t kServerThreads = 48;
// A progress stream sends a comment this often when nothing changed (proxies close idle
// connections), and ends after this long so that abandoned streams do not pile up.
constexpr auto kKeepAlive = std::chrono::seconds(15);
constexpr auto kStreamLifetime = std::chrono::minutes(30);
constexpr uint64_t kMaxSeed = (uint64_t{1} << 53);  // exact in a JSON number

// Messages may quote the request (a reader error's "found …"), cut inside a UTF-8 sequence:
// replaced, never a dump() exception.
std::string Dump(const json& value, int indent = -1) {
  return value.dump(indent, ' ', false, json::error_handler_t::replace);
}

void Send(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(Dump(body), "application/json");
}

void SendError(httplib::Response& res, int status, const std::string& message,
               json extra = json::object()) {
  extra["error"] = message;
  extra["status"] = status;
  Send(res, status, extra);
}

int StatusOf(const Error& error) {
  switch (error.code) {
    case ErrorCode::kInvalidInput:
      return 400;
    case ErrorCode::kNotFound:
      return 404;
    case ErrorCode::kConflict:
      return 409;
    case ErrorCode::kUnsupported:
      return 503;
    default:
      return 500;
  }
}

void SendError(httplib::Response& res, const Error& error) {
  SendError(res, StatusOf(error), error.message);
}

std::string Match(const httplib::Request& req, size_t index = 1) {
  return req.matches.size() > index ? req.matches[index].str() : std::string();
}

// A JSON object body, or a 400 naming what is wrong.
std::optional<json> ObjectBody(const httplib::Request& req, httplib::Response& res) {
  json body = json::parse(req.body, nullptr, false);
  if (body.is_discarded()) {
    SendError(res, 400, "request body is not valid JSON");
    return std::nullopt;
  }
  if (!body.is_object()) {
    SendError(res, 400, "request body must be a JSON object");
    return std::nullopt;
  }
  return body;
}

// "pass_and_shoot" for "/pass_and_shoot.json".
std::string ExampleKey(const WebAsset& asset) {
  std::string key = std::string(asset.path).substr(1);
  return key.substr(0, key.size() - std::string(".json").size());
}

std::string SafeFileName(const std::string& text) {
  std::string out;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    out += std::isalnum(u) ? static_cast<char>(std::tolower(u)) : '_';
  }
  return out.empty() ? std::string("board") : out;
}

}  // namespace

BoardRoutes::BoardRoutes(std::unique_ptr<BoardService> service, std::string diagrams_directory)
    : service_(std::move(service)), store_(std::move(diagrams_directory)) {}
BoardRoutes::~BoardRoutes() = default;

Result<std::unique_ptr<BoardRoutes>> BoardRoutes::Create(const std::string& db_path,
                                                         const std::string& grammar_path) {
  BoardOptions options;
  options.db_path = db_path;
  options.grammar_path = grammar_path;
  auto service = BoardService::Create(options);
  if (!service.ok()) return service.error();
  return std::unique_ptr<BoardRoutes>(
      new BoardRoutes(std::move(service.value()), db_path + "/diagrams"));
}

void BoardRoutes::Stop() {
  service_->Shutdown();
}

void BoardRoutes::Register(httplib::Server& http) {
  http.new_task_queue = [] { return new httplib::ThreadPool(kServerThreads); };
  BoardService& board = *service_;
  DiagramStore& store = store_;

  http.Get("/api/board/info", [&board](const httplib::Request&, httplib::Response& res) {
    json examples = json::array();
    for (const WebAsset& asset : BoardExampleFiles()) {
      json diagram = json::parse(std::string_view(asset.data, asset.size), nullptr, false);
      examples.push_back({{"file", ExampleKey(asset)},
                          {"name", diagram.value("name", ExampleKey(asset))},
                          {"description", diagram.value("description", "")}});
    }
    json terminals = json::array();
    for (SymbolId t = 0; t < board.grammar().terminal_count(); ++t)
      terminals.push_back(board.grammar().symbol_name(t));
    const BoardOptions& o = board.options();
    Send(res, 200,
         {{"db", o.db_path},
          {"grammar", o.grammar_path},
          {"terminals", terminals},
          {"library", LibraryStatusJson(board.LibraryStatus())},
          {"court", CourtJson()},
          {"settings",
           {{"seed", RunSettings{}.seed},
            {"chains", o.chains},
            {"time_limit_s", o.time_limit_s},
            {"workers", o.workers},
            {"plausible_position_m", 0.3},
            {"plausible_synch_frames", 2.0}}},
          {"examples", examples}});
  });
  http.Get(R"(/api/board/examples/([a-z_]+))",
           [](const httplib::Request& req, httplib::Response& res) {
             const std::string key = Match(req);
             for (const WebAsset& asset : BoardExampleFiles()) {
               if (ExampleKey(asset) != key) continue;
               res.set_content(std::string(asset.data, asset.size), "application/json");
               return;
             }
             SendError(res, 404, "no shipped diagram '" + key + "'");
           });

  // --- saved diagrams ---
  http.Get("/api/board/diagrams", [&store](const httplib::Request&, httplib::Response& res) {
    auto list = store.List();
    if (!list.ok()) return SendError(res, list.error());
    json out = json::array();
    for (const SavedDiagram& d : list.value()) {
      out.push_back(
          {{"name", d.name}, {"title", d.title}, {"bytes", d.bytes}, {"modified", d.modified}});
    }
    Send(res, 200, out);
  });
  const std::string name_pattern = R"(/api/board/diagrams/([^/]+))";
  http.Get(name_pattern, [&store](const httplib::Request& req, httplib::Response& res) {
    auto text = store.Read(httplib::detail::decode_url(Match(req), false));
    if (!text.ok()) return SendError(res, text.error());
    res.set_content(text.value(), "application/json");
  });
  http.Put(name_pattern, [&store](const httplib::Request& req, httplib::Response& res) {
    const std::string name = httplib::detail::decode_url(Match(req), false);
    if (Status s = store.Save(name, req.body); !s) return SendError(res, s.error());
    Send(res, 200, {{"saved", name}, {"bytes", req.body.size()}});
  });
  http.Delete(name_pattern, [&store](const httplib::Request& req, httplib::Response& res) {
    const std::string name = httplib::detail::decode_url(Match(req), false);
    if (Status s = store.Remove(name); !s) return SendError(res, s.error());
    Send(res, 200, {{"removed", name}});
  });

  // --- live validation ---
  http.Post("/api/board/check", [&board](const httplib::Request& req, httplib::Response& res) {
    DiagramCheck check = board.Check(req.body);
    json out = DiagramCheckJson(check);
    if (!check.readable) return SendError(res, 400, check.reason, out);
    Send(res, 200, out);
  });

  // --- boards and their runs ---
  http.Post("/api/board/boards", [&board](const httplib::Request&, httplib::Response& res) {
    const std::string id = board.CreateBoard();
    auto snapshot = board.Snapshot(id);
    if (!snapshot.ok()) return SendError(res, snapshot.error());
    Send(res, 201, SnapshotJson(snapshot.value(), board.grammar(), board.options()));
  });
  const std::string board_pattern = R"(/api/board/boards/([0-9a-f]{16}))";
  http.Get(board_pattern, [&board](const httplib::Request& req, httplib::Response& res) {
    auto snapshot = board.Snapshot(Match(req));
    if (!snapshot.ok()) return SendError(res, snapshot.error());
    Send(res, 200, SnapshotJson(snapshot.value(), board.grammar(), board.options()));
  });
  http.Delete(board_pattern, [&board](const httplib::Request& req, httplib::Response& res) {
    if (Status s = board.RemoveBoard(Match(req)); !s) return SendError(res, s.error());
    Send(res, 200, {{"removed", Match(req)}});
  });
  http.Post(board_pattern + "/runs", [&board](const httplib::Request& req, httplib::Response& res) {
    auto body = ObjectBody(req, res);
    if (!body) return;
    if (!body->contains("diagram") || !(*body)["diagram"].is_object())
      return SendError(res, 400, "field 'diagram' must be a diagram object");
    RunSettings settings;
    if (body->contains("seed")) {
      const json& seed = (*body)["seed"];
      if (!seed.is_number_unsigned() || seed.get<uint64_t>() > kMaxSeed)
        return SendError(res, 400, "field 'seed' must be an integer in [0, 2^53]");
      settings.seed = seed.get<uint64_t>();
    }
    if (body->contains("from_previous")) {
      if (!(*body)["from_previous"].is_boolean())
        return SendError(res, 400, "field 'from_previous' must be true or false");
      settings.from_previous = (*body)["from_previous"].get<bool>();
    }
    const std::string text = Dump((*body)["diagram"], 2) + "\n";
    const std::string id = Match(req);
    if (!board.HasBoard(id)) return SendError(res, 404, "no board " + id);
    DiagramCheck check;
    auto run = board.Submit(id, text, settings, &check);
    if (!run.ok() && !check.feasible) {
      json extra = DiagramCheckJson(check);
      return SendError(res, 400, extra["message"].get<std::string>(), extra);
    }
    if (!run.ok()) return SendError(res, run.error());
    Send(res, 202, {{"board", id}, {"run", run.value()}, {"check", DiagramCheckJson(check)}});
  });
  http.Post(board_pattern + "/cancel",
            [&board](const httplib::Request& req, httplib::Response& res) {
              auto run = board.Cancel(Match(req));
              if (!run.ok()) return SendError(res, run.error());
              Send(res, 200, {{"cancelled", run.value() ? json(run.value()) : json()}});
            });
  // Server-sent events: the board's snapshot at every change (progress coalesced to ~30 Hz),
  // the finished run's result included once per run.
  http.Get(board_pattern + "/events",
           [&board](const httplib::Request& req, httplib::Response& res) {
             const std::string id = Match(req);
             auto first = board.Snapshot(id);
             if (!first.ok()) return SendError(res, first.error());
             struct Stream {
               uint64_t version = 0;
               uint64_t result_run = UINT64_MAX;
               bool started = false;
               std::chrono::steady_clock::time_point opened = std::chrono::steady_clock::now();
             };
             auto stream = std::make_shared<Stream>();
             res.set_header("Cache-Control", "no-cache");
             res.set_header("X-Accel-Buffering", "no");
             res.set_chunked_content_provider(
                 "text/event-stream", [&board, id, stream](size_t, httplib::DataSink& sink) {
                   if (std::chrono::steady_clock::now() - stream->opened > kStreamLifetime) {
                     sink.done();
                     return true;
                   }
                   if (stream->started) {
                     auto changed = board.WaitForChange(id, stream->version, kKeepAlive);
                     if (!changed.ok()) {  // removed, or the server is stopping
                       sink.done();
                       return true;
                     }
                     if (!changed.value()) {
                       static constexpr std::string_view kComment = ": keep-alive\n\n";
                       return sink.write(kComment.data(), kComment.size());
                     }
                   }
                   stream->started = true;
                   auto snapshot = board.Snapshot(id);
                   if (!snapshot.ok()) {
                     sink.done();
                     return true;
                   }
                   stream->version = snapshot->version;
                   const uint64_t result_run = snapshot->result ? snapshot->result->run : 0;
                   const bool with_result = result_run != stream->result_run;
                   stream->result_run = result_run;
                   if (!with_result) snapshot->result.reset();
                   json body = SnapshotJson(snapshot.value(), board.grammar(), board.options());
                   body["result_included"] = with_result;
                   const std::string event = "event: board\ndata: " + Dump(body) + "\n\n";
                   return sink.write(event.data(), event.size());
                 });
           });
  http.Get(board_pattern + R"(/files/([A-Za-z0-9_.\-]+))", [&board](const httplib::Request& req,
                                                                    httplib::Response& res) {
    auto snapshot = board.Snapshot(Match(req));
    if (!snapshot.ok()) return SendError(res, snapshot.error());
    const std::shared_ptr<const BoardResult> result = snapshot->result;
    if (!result) return SendError(res, 404, "this board has no finished run yet");
    if (req.has_param("run")) {
      uint64_t run = 0;
      const std::string text = req.get_param_value("run");
      auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), run);
      if (ec != std::errc() || end != text.data() + text.size())
        return SendError(res, 400, "run must be a positive integer");
      if (run != result->run) {
        return SendError(res, 409,
                         "run " + text + " is no longer kept: the board's last run is " +
                             std::to_string(result->run),
                         {{"current_run", result->run}});
      }
    }
    auto file = BoardFileOf(*result, board.grammar(), Match(req, 2));
    if (!file.ok()) return SendError(res, file.error());
    res.set_header("X-Mogra-Run", std::to_string(result->run));
    res.set_header("Cache-Control", "no-cache");
    if (req.has_param("download")) {
      const std::string name = SafeFileName(result->outcome.problem.name) + "-" + file->name;
      res.set_header("Content-Disposition", "attachment; filename=\"" + name + "\"");
    }
    // Moved, not set_content(): cpp-httplib 0.11 takes the body by const reference and copies
    // it, and a BVH archive of every player is megabytes.
    res.body = std::move(file->bytes);
    res.set_header("Content-Type", file->mime);
  });
}

}  // namespace mogra
