#include "annotate/server/server.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <httplib.h>
#pragma GCC diagnostic pop

#include "annotate/foot_joints.h"
#include "annotate/partner_pose.h"
#include "annotate/server/board_routes.h"
#include "annotate/server/web_assets.h"
#include "core/fk.h"
#include "db/annotation_log.h"
#include "db/clips.h"
#include "db/library.h"
#include "grammars/earley.h"
#include "grammars/mg_reader.h"
#include "grammars/take_validation.h"

namespace mogra {

using json = nlohmann::json;

namespace {

// A request that cannot be served: HTTP status and message (plus an optional body to merge).
struct HttpError {
  int status = 400;
  std::string message;
  json extra = json::object();
};

HttpError FromError(const Error& error) {
  switch (error.code) {
    case ErrorCode::kInvalidInput:
    case ErrorCode::kUnsupported:
      return {400, error.message};
    case ErrorCode::kNotFound:
      return {404, error.message};
    case ErrorCode::kConflict:
      return {409, error.message};
    default:
      return {500, error.message};
  }
}

json Nullable(const std::optional<std::string>& value) {
  return value ? json(*value) : json();
}

json ClipJson(const Clip& clip) {
  return {{"id", clip.id},
          {"take", clip.take_id},
          {"first", clip.first},
          {"end", clip.end},
          {"frames", clip.frames()},
          {"symbol", clip.symbol},
          {"status", clip.status},
          {"confidence", clip.confidence ? json(*clip.confidence) : json()},
          {"performer", Nullable(clip.performer)},
          {"tags", clip.tags},
          {"origin", Nullable(clip.origin)},
          {"row_version", clip.row_version},
          {"created_at", clip.created_at},
          {"updated_at", clip.updated_at}};
}

json EventJson(const Event& e) {
  return {{"id", e.id},
          {"take", e.take_id},
          {"frame", e.frame},
          {"kind", e.kind},
          {"origin", Nullable(e.origin)}};
}

json RelationJson(const Relation& r) {
  return {{"id", r.id},
          {"kind", r.kind},
          {"clip_a", r.clip_a},
          {"clip_b", r.clip_b},
          {"event_a", r.event_a ? json(*r.event_a) : json()},
          {"event_b", r.event_b ? json(*r.event_b) : json()},
          {"dt", r.dt},
          {"rel_x", r.rel_x},
          {"rel_z", r.rel_z},
          {"rel_heading", r.rel_heading}};
}

json TakeJson(const TakeRecord& t) {
  return {{"id", t.id},
          {"name", t.name},
          {"frames", t.frames},
          {"frame_time", t.frame_time},
          {"fps", t.frame_time > 0 ? 1.0 / t.frame_time : 0.0},
          {"joints", t.joint_count},
          {"channels", t.channel_count},
          {"performer", Nullable(t.performer)},
          {"session", Nullable(t.session)},
          {"source_path", t.source_path},
          {"imported_at", t.imported_at}};
}

// Body fields, with 400s that name the field.
class Body {
 public:
  static std::variant<Body, HttpError> Parse(const std::string& text) {
    json value = json::parse(text, nullptr, false);
    if (value.is_discarded()) return HttpError{400, "request body is not valid JSON"};
    if (!value.is_object()) return HttpError{400, "request body must be a JSON object"};
    return Body(std::move(value));
  }
  bool has(const char* key) const { return value_.contains(key) && !value_[key].is_null(); }
  std::optional<HttpError> Int(const char* key, int64_t& out, int64_t min, int64_t max,
                               bool required) const {
    if (!has(key)) {
      if (required) return HttpError{400, std::string("missing field '") + key + "'"};
      return std::nullopt;
    }
    const json& v = value_[key];
    if (!v.is_number_integer())
      return HttpError{400, std::string("field '") + key + "' must be an integer"};
    out = v.get<int64_t>();
    if (out < min || out > max) {
      return HttpError{400, std::string("field '") + key + "' out of range [" +
                                std::to_string(min) + ", " + std::to_string(max) + "]"};
    }
    return std::nullopt;
  }
  std::optional<HttpError> String(const char* key, std::string& out, bool required) const {
    if (!has(key)) {
      if (required) return HttpError{400, std::string("missing field '") + key + "'"};
      return std::nullopt;
    }
    const json& v = value_[key];
    if (!v.is_string()) return HttpError{400, std::string("field '") + key + "' must be a string"};
    out = v.get<std::string>();
    if (required && out.empty())
      return HttpError{400, std::string("field '") + key + "' must not be empty"};
    if (out.size() > 200)
      return HttpError{400, std::string("field '") + key + "' is longer than 200 characters"};
    return std::nullopt;
  }
  std::optional<HttpError> Bool(const char* key, bool& out) const {
    if (!has(key)) return std::nullopt;
    if (!value_[key].is_boolean())
      return HttpError{400, std::string("field '") + key + "' must be true or false"};
    out = value_[key].get<bool>();
    return std::nullopt;
  }
  std::optional<HttpError> Number(const char* key, std::optional<double>& out, double min,
                                  double max) const {
    if (!has(key)) return std::nullopt;
    if (!value_[key].is_number())
      return HttpError{400, std::string("field '") + key + "' must be a number"};
    double v = value_[key].get<double>();
    if (!(v >= min && v <= max))
      return HttpError{400, std::string("field '") + key + "' out of range"};
    out = v;
    return std::nullopt;
  }

 private:
  explicit Body(json value) : value_(std::move(value)) {}
  json value_;
};

std::optional<int64_t> ParseInt(std::string_view text) {
  int64_t value = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

constexpr int64_t kMaxFrame = 0x7fffffff;

}  // namespace

struct AnnotateServer::Impl {
  AnnotateOptions options;
  Library library;
  Grammar grammar;
  std::unique_ptr<EarleyParser> parser;
  std::mutex mutex;  // the library and the parser
  httplib::Server http;
  std::unique_ptr<BoardRoutes> board;  // the tactics board's /api/board/ group
  int port = 0;

  Impl(AnnotateOptions o, Library l, Grammar g)
      : options(std::move(o)), library(std::move(l)), grammar(std::move(g)) {
    parser = std::make_unique<EarleyParser>(grammar);
  }

  // --- helpers ---
  static void Send(httplib::Response& res, int status, const json& body) {
    res.status = status;
    res.set_content(body.dump(), "application/json");
  }
  static void SendError(httplib::Response& res, const HttpError& e) {
    json body = e.extra;
    body["error"] = e.message;
    body["status"] = e.status;
    Send(res, e.status, body);
  }
  // Runs `fn` under the lock; fn returns a json body (status 200 unless it sets one) or an error.
  template <class Fn>
  void Handle(httplib::Response& res, Fn&& fn, int ok_status = 200) {
    std::lock_guard lock(mutex);
    std::variant<json, HttpError> out = fn();
    if (auto* e = std::get_if<HttpError>(&out)) return SendError(res, *e);
    Send(res, ok_status, std::get<json>(out));
  }
  std::string Who(const httplib::Request& req) const {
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
  static std::optional<int64_t> PathId(const httplib::Request& req, size_t index = 1) {
    if (req.matches.size() <= index) return std::nullopt;
    return ParseInt(req.matches[index].str());
  }
  // 409 with the clip's current state (null when it no longer exists).
  HttpError Conflict(ClipStore& store, int64_t clip_id, const Error& error) {
    HttpError e = FromError(error);
    if (e.status == 409 || e.status == 404) {
      auto current = store.Get(clip_id);
      e.extra["current"] = current ? ClipJson(*current) : json();
      if (!current)
        e.status = 409,
        e.message = "clip:" + std::to_string(clip_id) + " was removed by someone else";
    }
    return e;
  }

  json Info() {
    json terminals = json::array();
    json requirements = json::object();
    for (SymbolId s = 0; s < grammar.terminal_count(); ++s) {
      terminals.push_back(grammar.symbol_name(s));
      const TerminalInfo& t = grammar.terminal_info(s);
      requirements[grammar.symbol_name(s)] = {{"events", t.required_events},
                                              {"relations", t.required_relations}};
    }
    json starts = json::array();
    for (SymbolId s : grammar.starts()) starts.push_back(grammar.symbol_name(s));
    return {{"db", options.db_path},
            {"grammar", options.grammar_path},
            {"grammar_name", grammar.name()},
            {"terminals", terminals},
            {"requirements", requirements},
            {"starts", starts},
            {"who", options.who},
            {"max_body_bytes", options.max_body_bytes}};
  }

  std::variant<json, HttpError> Validation(int64_t take_id) {
    ClipStore store(library, options.who);
    if (auto take = library.GetTake(take_id); !take) return FromError(take.error());
    ClipQuery query;
    query.take_id = take_id;
    query.status = kConfirmed;
    auto clips = store.Find(query);
    if (!clips) return FromError(clips.error());
    std::sort(clips->begin(), clips->end(),
              [](const Clip& a, const Clip& b) { return a.first < b.first; });
    auto events = store.EventsOf(take_id);
    if (!events) return FromError(events.error());
    std::vector<ActionClip> actions;
    for (const Clip& clip : *clips) {
      ActionClip action{clip.id, clip.first, clip.end, clip.symbol, {}, {}};
      for (const Event& e : *events) {
        if (e.frame >= clip.first && e.frame < clip.end) action.events.push_back(e.kind);
      }
      auto relations = store.RelationsOf(clip.id);
      if (!relations) return FromError(relations.error());
      for (const Relation& r : *relations) action.relations.push_back(r.kind);
      actions.push_back(std::move(action));
    }
    TakeValidation v = ValidateClips(*parser, actions, kNoSymbol);
    json out = {
        {"take", take_id}, {"valid", v.valid()}, {"parses", v.parses}, {"message", v.message}};
    json actions_json = json::array();
    for (const ActionClip& a : actions) actions_json.push_back(a.symbol);
    out["actions"] = actions_json;
    out["violation"] = json();
    if (!v.parses && v.violating_clip < actions.size()) {
      const ActionClip& c = actions[v.violating_clip];
      out["violation"] = {
          {"clip", c.clip_id}, {"index", v.violating_clip}, {"first", c.first}, {"end", c.end}};
    }
    json requirements = json::array();
    for (const RequirementViolation& r : v.requirements) {
      requirements.push_back({{"clip", actions[r.clip_index].clip_id}, {"message", r.message}});
    }
    out["requirements"] = requirements;
    // Suggestions: what may follow the longest valid prefix.
    std::vector<std::string> names;
    for (const ActionClip& a : actions) names.push_back(a.symbol);
    std::vector<SymbolId> ids = ActionIds(grammar, names);
    size_t prefix = v.parses ? ids.size() : std::min<size_t>(v.diagnostic.position, ids.size());
    Suggestion s = parser->Suggest(std::span<const SymbolId>(ids.data(), prefix), kNoSymbol);
    json next = json::array();
    for (SymbolId id : s.next) next.push_back(grammar.symbol_name(id));
    out["suggestions"] = next;
    out["complete"] = s.complete;
    return out;
  }

  Result<std::vector<float>> LoadFrames(int64_t take_id, bool positions, uint32_t first,
                                        uint32_t end);
  void Frames(const httplib::Request& req, httplib::Response& res);
  void Routes();
};

// Frames as float32, frame-major. With ?first=&end= the body is that range; without, the
// resource is the whole take and httplib serves Range requests from the content provider, which
// loads and computes only the frames the requested bytes cover.
Result<std::vector<float>> AnnotateServer::Impl::LoadFrames(int64_t take_id, bool positions,
                                                            uint32_t first, uint32_t end) {
  std::vector<float> values;
  if (end <= first) return values;
  auto loaded = library.LoadTake(take_id, first, end);
  if (!loaded) return loaded.error();
  const Motion& motion = loaded->motion;
  const uint32_t n = motion.frame_count();
  if (!positions) {
    values.assign(motion.values().begin(), motion.values().end());
    return values;
  }
  const uint32_t joints = loaded->skeleton.joint_count();
  std::vector<glm::vec3> global(static_cast<size_t>(n) * joints);
  ComputeGlobalPoses(loaded->skeleton, motion, 0, n, global, {});
  values.resize(global.size() * 3);
  for (size_t i = 0; i < global.size(); ++i) {
    values[i * 3] = global[i].x;
    values[i * 3 + 1] = global[i].y;
    values[i * 3 + 2] = global[i].z;
  }
  return values;
}

void AnnotateServer::Impl::Frames(const httplib::Request& req, httplib::Response& res) {
  auto id = PathId(req);
  std::lock_guard lock(mutex);
  if (!id) return SendError(res, {404, "no such take"});
  auto take = library.GetTake(*id);
  if (!take) return SendError(res, FromError(take.error()));
  const std::string kind = req.has_param("kind") ? req.get_param_value("kind") : "positions";
  if (kind != "positions" && kind != "channels") {
    return SendError(res, {400, "kind must be 'positions' or 'channels'"});
  }
  const bool positions = kind == "positions";
  const uint32_t stride =
      positions ? take->joint_count * 3 : take->channel_count;  // floats a frame
  const uint64_t frame_bytes = uint64_t{stride} * 4;
  const uint32_t total_frames = take->frames;
  int64_t first = 0, end = total_frames;
  const bool ranged_query = req.has_param("first") || req.has_param("end");
  if (req.has_param("first")) {
    auto v = ParseInt(req.get_param_value("first"));
    if (!v || *v < 0 || *v > total_frames) {
      return SendError(
          res, {400, "first must be an integer in [0, " + std::to_string(total_frames) + "]"});
    }
    first = *v;
  }
  if (req.has_param("end")) {
    auto v = ParseInt(req.get_param_value("end"));
    if (!v || *v < first || *v > total_frames) {
      return SendError(
          res, {400, "end must be an integer in [first, " + std::to_string(total_frames) + "]"});
    }
    end = *v;
  }
  res.set_header("Accept-Ranges", "bytes");
  res.set_header("X-Mogra-First", std::to_string(first));
  res.set_header("X-Mogra-Frames", std::to_string(end - first));
  res.set_header("X-Mogra-Total-Frames", std::to_string(total_frames));
  res.set_header("X-Mogra-Floats-Per-Frame", std::to_string(stride));
  res.set_header("X-Mogra-Frame-Bytes", std::to_string(frame_bytes));
  char frame_time[32];
  std::snprintf(frame_time, sizeof frame_time, "%.9g", take->frame_time);
  res.set_header("X-Mogra-Frame-Time", frame_time);
  if (ranged_query) {
    auto values =
        LoadFrames(*id, positions, static_cast<uint32_t>(first), static_cast<uint32_t>(end));
    if (!values) return SendError(res, FromError(values.error()));
    res.set_content(std::string(reinterpret_cast<const char*>(values->data()), values->size() * 4),
                    "application/octet-stream");
    return;
  }
  // httplib cuts the byte range from the provider's resource but does not clamp a range that
  // ends past it; such ranges (and several ranges at once) are refused here.
  if (req.has_header("Range")) {
    const std::string range = req.get_header_value("Range");
    const uint64_t total = frame_bytes * total_frames;
    bool ok = range.rfind("bytes=", 0) == 0 && range.find(',') == std::string::npos;
    if (ok) {
      const std::string spec = range.substr(6);
      const size_t dash = spec.find('-');
      ok = dash != std::string::npos;
      if (ok && dash > 0) {
        auto a = ParseInt(spec.substr(0, dash));
        ok = a && *a >= 0 && static_cast<uint64_t>(*a) < total;
        if (ok && dash + 1 < spec.size()) {
          auto b = ParseInt(spec.substr(dash + 1));
          ok = b && *b >= *a && static_cast<uint64_t>(*b) < total;
        }
      } else if (ok) {
        auto b = ParseInt(spec.substr(1));
        ok = b && *b > 0;
      }
    }
    if (!ok) {
      const std::string message = "unsatisfiable range '" + range +
                                  "': give one range bytes=a-b within the take's " +
                                  std::to_string(total) + " bytes";
      res.set_header("X-Mogra-Error", message);
      res.set_header("Content-Range", "bytes */" + std::to_string(total));
      return SendError(res, {416, message});
    }
  }
  const int64_t take_id = *id;
  res.set_content_provider(
      frame_bytes * total_frames, "application/octet-stream",
      [this, take_id, positions, frame_bytes](size_t offset, size_t length,
                                              httplib::DataSink& sink) {
        // Blocks of frames, so that a whole 10-minute take streams with bounded memory.
        constexpr uint32_t kBlock = 1024;
        size_t done = 0;
        while (done < length) {
          const uint64_t at = offset + done;
          const uint32_t f0 = static_cast<uint32_t>(at / frame_bytes);
          const uint64_t last_byte =
              std::min<uint64_t>(offset + length, (uint64_t{f0} + kBlock) * frame_bytes) - 1;
          const uint32_t f1 = static_cast<uint32_t>(last_byte / frame_bytes + 1);
          Result<std::vector<float>> values = std::vector<float>{};
          {
            std::lock_guard provider_lock(mutex);
            values = LoadFrames(take_id, positions, f0, f1);
          }
          if (!values) return false;
          const size_t skip = at - f0 * frame_bytes;
          const size_t n = last_byte + 1 - at;
          if (!sink.write(reinterpret_cast<const char*>(values->data()) + skip, n)) return false;
          done += n;
        }
        return true;
      });
}

void AnnotateServer::Impl::Routes() {
  http.set_payload_max_length(options.max_body_bytes);
  http.set_read_timeout(10, 0);
  http.set_write_timeout(30, 0);
  // Token check for the API; static files carry no data.
  http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (options.token.empty() || req.path.rfind("/api/", 0) != 0)
      return httplib::Server::HandlerResponse::Unhandled;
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
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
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
  board->Register(http);

  http.Get("/api/info", [this](const httplib::Request&, httplib::Response& res) {
    Handle(res, [&]() -> std::variant<json, HttpError> { return Info(); });
  });
  http.Get("/api/takes", [this](const httplib::Request&, httplib::Response& res) {
    Handle(res, [&]() -> std::variant<json, HttpError> {
      auto takes = library.ListTakes();
      if (!takes) return FromError(takes.error());
      json out = json::array();
      for (const TakeRecord& t : *takes) out.push_back(TakeJson(t));
      return out;
    });
  });
  http.Get(R"(/api/takes/(\d+))", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> std::variant<json, HttpError> {
      auto id = PathId(req);
      if (!id) return HttpError{404, "no such take"};
      auto take = library.GetTake(*id);
      if (!take) return FromError(take.error());
      return TakeJson(*take);
    });
  });
  http.Get(
      R"(/api/takes/(\d+)/skeleton)", [this](const httplib::Request& req, httplib::Response& res) {
        Handle(res, [&]() -> std::variant<json, HttpError> {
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
          json out = {{"take", *id}, {"joints", joints}, {"channels", skeleton->channel_count()}};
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
  http.Get(R"(/api/takes/(\d+)/clips)",
           [this](const httplib::Request& req, httplib::Response& res) {
             Handle(res, [&]() -> std::variant<json, HttpError> {
               auto id = PathId(req);
               if (!id) return HttpError{404, "no such take"};
               if (auto take = library.GetTake(*id); !take) return FromError(take.error());
               ClipQuery query;
               query.take_id = *id;
               auto clips = ClipStore(library, options.who).Find(query);
               if (!clips) return FromError(clips.error());
               json out = json::array();
               for (const Clip& c : *clips) out.push_back(ClipJson(c));
               return out;
             });
           });
  http.Get(R"(/api/takes/(\d+)/events)",
           [this](const httplib::Request& req, httplib::Response& res) {
             Handle(res, [&]() -> std::variant<json, HttpError> {
               auto id = PathId(req);
               if (!id) return HttpError{404, "no such take"};
               if (auto take = library.GetTake(*id); !take) return FromError(take.error());
               auto events = ClipStore(library, options.who).EventsOf(*id);
               if (!events) return FromError(events.error());
               json out = json::array();
               for (const Event& e : *events) out.push_back(EventJson(e));
               return out;
             });
           });
  http.Get(R"(/api/takes/(\d+)/validation)",
           [this](const httplib::Request& req, httplib::Response& res) {
             Handle(res, [&]() -> std::variant<json, HttpError> {
               auto id = PathId(req);
               if (!id) return HttpError{404, "no such take"};
               return Validation(*id);
             });
           });
  http.Get("/api/clips", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> std::variant<json, HttpError> {
      ClipQuery query;
      if (req.has_param("take")) {
        auto take = ParseInt(req.get_param_value("take"));
        if (!take) return HttpError{400, "take must be an integer"};
        query.take_id = *take;
      }
      if (req.has_param("symbol")) query.symbol = req.get_param_value("symbol");
      if (req.has_param("status")) query.status = req.get_param_value("status");
      if (req.has_param("session")) {
        // Clips of every take in one session (relations across takes).
      }
      auto clips = ClipStore(library, options.who).Find(query);
      if (!clips) return FromError(clips.error());
      std::map<int64_t, std::optional<std::string>> sessions;
      if (req.has_param("session")) {
        auto takes = library.ListTakes();
        if (!takes) return FromError(takes.error());
        for (const TakeRecord& t : *takes) sessions[t.id] = t.session;
      }
      json out = json::array();
      for (const Clip& c : *clips) {
        if (req.has_param("session") &&
            sessions[c.take_id].value_or("") != req.get_param_value("session"))
          continue;
        out.push_back(ClipJson(c));
      }
      return out;
    });
  });
  http.Get("/api/proposals", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> std::variant<json, HttpError> {
      ClipQuery query;
      query.status = kProposed;
      if (req.has_param("take")) {
        auto take = ParseInt(req.get_param_value("take"));
        if (!take) return HttpError{400, "take must be an integer"};
        query.take_id = *take;
      }
      auto clips = ClipStore(library, options.who).Find(query);
      if (!clips) return FromError(clips.error());
      std::stable_sort(clips->begin(), clips->end(), [](const Clip& a, const Clip& b) {
        return a.confidence.value_or(-1.0) > b.confidence.value_or(-1.0);
      });
      json out = json::array();
      for (const Clip& c : *clips) out.push_back(ClipJson(c));
      return out;
    });
  });
  http.Get(R"(/api/clips/(\d+))", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> std::variant<json, HttpError> {
      auto id = PathId(req);
      if (!id) return HttpError{404, "no such clip"};
      ClipStore store(library, options.who);
      auto clip = store.Get(*id);
      if (!clip) return FromError(clip.error());
      auto events = store.EventsOf(clip->take_id, clip->first, clip->end);
      auto relations = store.RelationsOf(*id);
      if (!events) return FromError(events.error());
      if (!relations) return FromError(relations.error());
      json out = ClipJson(*clip);
      out["events"] = json::array();
      for (const Event& e : *events) out["events"].push_back(EventJson(e));
      out["relations"] = json::array();
      for (const Relation& r : *relations) out["relations"].push_back(RelationJson(r));
      return out;
    });
  });

  // --- writes ---
  http.Post("/api/clips", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(
        res,
        [&]() -> std::variant<json, HttpError> {
          auto parsed = Body::Parse(req.body);
          if (auto* e = std::get_if<HttpError>(&parsed)) return *e;
          const Body& body = std::get<Body>(parsed);
          int64_t take = 0, first = 0, end = 0;
          std::string symbol, status = kProposed;
          bool confirm = false;
          std::optional<double> confidence;
          if (auto e = body.Int("take", take, 1, INT64_MAX, true)) return *e;
          if (auto e = body.Int("first", first, 0, kMaxFrame, true)) return *e;
          if (auto e = body.Int("end", end, 0, kMaxFrame, true)) return *e;
          if (auto e = body.String("symbol", symbol, true)) return *e;
          if (auto e = body.Bool("confirm", confirm)) return *e;
          if (auto e = body.Number("confidence", confidence, 0.0, 1.0)) return *e;
          if (end <= first) return HttpError{400, "end must be greater than first"};
          NewClip clip;
          clip.take_id = take;
          clip.first = static_cast<uint32_t>(first);
          clip.end = static_cast<uint32_t>(end);
          clip.symbol = symbol;
          clip.status = confirm ? kConfirmed : kProposed;
          clip.confidence = confidence;
          clip.origin = "annotator";
          auto added = ClipStore(library, Who(req)).Add(clip);
          if (!added) return FromError(added.error());
          return ClipJson(*added);
        },
        201);
  });
  // Label and/or trim (each its own transaction, version checked).
  http.Patch(R"(/api/clips/(\d+))", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> std::variant<json, HttpError> {
      auto id = PathId(req);
      if (!id) return HttpError{404, "no such clip"};
      auto parsed = Body::Parse(req.body);
      if (auto* e = std::get_if<HttpError>(&parsed)) return *e;
      const Body& body = std::get<Body>(parsed);
      int64_t version = 0, first = -1, end = -1;
      std::string symbol;
      bool confirm = false;
      if (auto e = body.Int("row_version", version, 1, INT64_MAX, true)) return *e;
      if (auto e = body.String("symbol", symbol, false)) return *e;
      if (auto e = body.Bool("confirm", confirm)) return *e;
      if (auto e = body.Int("first", first, 0, kMaxFrame, false)) return *e;
      if (auto e = body.Int("end", end, 0, kMaxFrame, false)) return *e;
      if (body.has("symbol") && symbol.empty())
        return HttpError{400, "field 'symbol' must not be empty"};
      if ((first >= 0) != (end >= 0)) return HttpError{400, "give both 'first' and 'end' to trim"};
      if (first >= 0 && end <= first) return HttpError{400, "end must be greater than first"};
      if (symbol.empty() && !confirm && first < 0)
        return HttpError{400, "nothing to change: give symbol, confirm or first/end"};
      ClipStore store(library, Who(req));
      auto clip = store.Get(*id);
      if (!clip) return FromError(clip.error());
      int64_t expected = version;
      if (first >= 0) {
        auto trimmed =
            store.Trim(*id, static_cast<uint32_t>(first), static_cast<uint32_t>(end), expected);
        if (!trimmed) return Conflict(store, *id, trimmed.error());
        expected = trimmed->row_version;
        clip = *trimmed;
      }
      if (!symbol.empty() || confirm) {
        auto labelled = store.Label(*id, symbol.empty() ? clip->symbol : symbol, confirm, expected);
        if (!labelled) return Conflict(store, *id, labelled.error());
        clip = *labelled;
      }
      return ClipJson(*clip);
    });
  });
  http.Post(R"(/api/clips/(\d+)/confirm)",
            [this](const httplib::Request& req, httplib::Response& res) {
              Handle(res, [&]() -> std::variant<json, HttpError> {
                auto id = PathId(req);
                if (!id) return HttpError{404, "no such clip"};
                auto parsed = Body::Parse(req.body);
                if (auto* e = std::get_if<HttpError>(&parsed)) return *e;
                int64_t version = 0;
                if (auto e = std::get<Body>(parsed).Int("row_version", version, 1, INT64_MAX, true))
                  return *e;
                ClipStore store(library, Who(req));
                auto clip = store.Get(*id);
                if (!clip) return FromError(clip.error());
                auto labelled = store.Label(*id, clip->symbol, true, version);
                if (!labelled) return Conflict(store, *id, labelled.error());
                return ClipJson(*labelled);
              });
            });
  http.Post(
      R"(/api/clips/(\d+)/split)", [this](const httplib::Request& req, httplib::Response& res) {
        Handle(
            res,
            [&]() -> std::variant<json, HttpError> {
              auto id = PathId(req);
              if (!id) return HttpError{404, "no such clip"};
              auto parsed = Body::Parse(req.body);
              if (auto* e = std::get_if<HttpError>(&parsed)) return *e;
              int64_t version = 0, frame = 0;
              if (auto e = std::get<Body>(parsed).Int("row_version", version, 1, INT64_MAX, true))
                return *e;
              if (auto e = std::get<Body>(parsed).Int("frame", frame, 0, kMaxFrame, true))
                return *e;
              ClipStore store(library, Who(req));
              if (auto clip = store.Get(*id); !clip) return FromError(clip.error());
              auto halves = store.Split(*id, static_cast<uint32_t>(frame), version);
              if (!halves) return Conflict(store, *id, halves.error());
              return json{{"kept", ClipJson(halves->first)}, {"added", ClipJson(halves->second)}};
            },
            201);
      });
  http.Post("/api/clips/merge", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> std::variant<json, HttpError> {
      auto parsed = Body::Parse(req.body);
      if (auto* e = std::get_if<HttpError>(&parsed)) return *e;
      const Body& body = std::get<Body>(parsed);
      int64_t a = 0, b = 0, va = 0, vb = 0;
      if (auto e = body.Int("a", a, 1, INT64_MAX, true)) return *e;
      if (auto e = body.Int("b", b, 1, INT64_MAX, true)) return *e;
      if (auto e = body.Int("row_version_a", va, 1, INT64_MAX, true)) return *e;
      if (auto e = body.Int("row_version_b", vb, 1, INT64_MAX, true)) return *e;
      ClipStore store(library, Who(req));
      // ClipStore::Merge takes no versions; under the server's lock, check them first.
      for (auto [id, version] : {std::pair{a, va}, std::pair{b, vb}}) {
        auto clip = store.Get(id);
        if (!clip) return FromError(clip.error());
        if (clip->row_version != version) {
          HttpError e{409, "clip:" + std::to_string(id) + " changed since you loaded it (version " +
                               std::to_string(version) + ", now " +
                               std::to_string(clip->row_version) + ")"};
          e.extra["current"] = ClipJson(*clip);
          return e;
        }
      }
      auto merged = store.Merge(a, b);
      if (!merged) return FromError(merged.error());
      return ClipJson(*merged);
    });
  });
  http.Delete(R"(/api/clips/(\d+))", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> std::variant<json, HttpError> {
      auto id = PathId(req);
      if (!id) return HttpError{404, "no such clip"};
      if (!req.has_param("row_version"))
        return HttpError{400, "missing query parameter 'row_version'"};
      auto version = ParseInt(req.get_param_value("row_version"));
      if (!version || *version < 1) return HttpError{400, "row_version must be a positive integer"};
      ClipStore store(library, Who(req));
      if (auto clip = store.Get(*id); !clip) return FromError(clip.error());
      if (Status removed = store.Remove(*id, *version); !removed)
        return Conflict(store, *id, removed.error());
      return json{{"removed", *id}};
    });
  });
  http.Post("/api/events", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(
        res,
        [&]() -> std::variant<json, HttpError> {
          auto parsed = Body::Parse(req.body);
          if (auto* e = std::get_if<HttpError>(&parsed)) return *e;
          const Body& body = std::get<Body>(parsed);
          int64_t take = 0, frame = 0;
          std::string kind;
          if (auto e = body.Int("take", take, 1, INT64_MAX, true)) return *e;
          if (auto e = body.Int("frame", frame, 0, kMaxFrame, true)) return *e;
          if (auto e = body.String("kind", kind, true)) return *e;
          auto record = library.GetTake(take);
          if (!record) return FromError(record.error());
          if (frame >= record->frames) {
            return HttpError{400, "frame " + std::to_string(frame) + " is past the take's " +
                                      std::to_string(record->frames) + " frames"};
          }
          auto event = ClipStore(library, Who(req))
                           .AddEvent(take, static_cast<uint32_t>(frame), kind, "annotator");
          if (!event) return FromError(event.error());
          return EventJson(*event);
        },
        201);
  });
  http.Post("/api/relations", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(
        res,
        [&]() -> std::variant<json, HttpError> {
          auto parsed = Body::Parse(req.body);
          if (auto* e = std::get_if<HttpError>(&parsed)) return *e;
          const Body& body = std::get<Body>(parsed);
          int64_t a_id = 0, b_id = 0, frame_a = -1, frame_b = -1;
          std::string kind;
          if (auto e = body.Int("a", a_id, 1, INT64_MAX, true)) return *e;
          if (auto e = body.Int("b", b_id, 1, INT64_MAX, true)) return *e;
          if (auto e = body.String("kind", kind, true)) return *e;
          if (auto e = body.Int("frame_a", frame_a, 0, kMaxFrame, false)) return *e;
          if (auto e = body.Int("frame_b", frame_b, 0, kMaxFrame, false)) return *e;
          if (a_id == b_id) return HttpError{400, "a relation links two different clips"};
          ClipStore store(library, Who(req));
          auto a = store.Get(a_id);
          auto b = store.Get(b_id);
          if (!a) return FromError(a.error());
          if (!b) return FromError(b.error());
          if (a->take_id != b->take_id) {
            auto ta = library.GetTake(a->take_id);
            auto tb = library.GetTake(b->take_id);
            if (!ta) return FromError(ta.error());
            if (!tb) return FromError(tb.error());
            if (!ta->session || ta->session != tb->session) {
              return HttpError{400, "clips of different takes must belong to one session"};
            }
          }
          auto event_a = RelationEventFrame(store, *a, frame_a);
          auto event_b = RelationEventFrame(store, *b, frame_b);
          if (!event_a) return FromError(event_a.error());
          if (!event_b) return FromError(event_b.error());
          auto take_a = library.LoadTake(a->take_id);
          auto take_b = library.LoadTake(b->take_id);
          if (!take_a) return FromError(take_a.error());
          if (!take_b) return FromError(take_b.error());
          auto pose = ComputePartnerPose(*take_a, event_a->first, *take_b, event_b->first);
          if (!pose) return FromError(pose.error());
          Relation relation;
          relation.kind = kind;
          relation.clip_a = a->id;
          relation.clip_b = b->id;
          relation.event_a = event_a->second;
          relation.event_b = event_b->second;
          relation.dt = pose->dt;
          relation.rel_x = pose->x;
          relation.rel_z = pose->z;
          relation.rel_heading = pose->heading;
          auto stored = store.AddRelation(relation);
          if (!stored) return FromError(stored.error());
          json out = RelationJson(*stored);
          out["frame_a"] = event_a->first;
          out["frame_b"] = event_b->first;
          out["rel_heading_deg"] = pose->heading * 180.0 / M_PI;
          return out;
        },
        201);
  });
  http.Post("/api/undo", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> std::variant<json, HttpError> {
      auto undone = UndoLastBatch(library.connection(), Who(req));
      if (!undone) return FromError(undone.error());
      return json{{"undone_batch", undone->undone_batch},
                  {"command", undone->command},
                  {"who", undone->who},
                  {"at", undone->at},
                  {"rows", undone->rows}};
    });
  });
}

AnnotateServer::AnnotateServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
AnnotateServer::~AnnotateServer() = default;

Result<std::unique_ptr<AnnotateServer>> AnnotateServer::Create(const AnnotateOptions& options) {
  auto library = Library::Open(options.db_path);
  if (!library) return library.error();
  auto grammar = LoadGrammar(options.grammar_path);
  if (!grammar) return grammar.error();
  auto impl = std::make_unique<Impl>(options, std::move(*library), std::move(*grammar));
  auto board = BoardRoutes::Create(options.db_path, options.grammar_path);
  if (!board) return board.error();
  impl->board = std::move(*board);
  impl->Routes();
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
  return std::unique_ptr<AnnotateServer>(new AnnotateServer(std::move(impl)));
}

int AnnotateServer::port() const {
  return impl_->port;
}
void AnnotateServer::Run() {
  impl_->http.listen_after_bind();
}
void AnnotateServer::Stop() {
  impl_->board->Stop();  // ends the board's runs and progress streams
  impl_->http.stop();
}

}  // namespace mogra
