// The annotator's annotation routes beside the clips: events, relations, the take's grammar
// verdict, the symbols in use, and undo (docs/annotator.md).
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "annotate/server/server_impl.h"
#include "db/annotation_log.h"
#include "db/records_json.h"
#include "db/relate.h"
#include "db/take_actions.h"
#include "grammars/take_validation.h"

namespace mogra {

using namespace annotate_http;

AnnotateServer::Impl::Reply AnnotateServer::Impl::Validation(
    int64_t take_id, const std::optional<std::string>& track) {
  ClipStore store(library, options.who, track);
  auto listed = TakeActions(store, take_id);
  if (!listed) return FromError(listed.error());
  const std::vector<ActionClip>& actions = *listed;
  json actions_json = json::array();
  for (const ActionClip& a : actions) actions_json.push_back(a.symbol);
  if (!grammar) {  // the action string only
    return json{{"take", RecordRef("take", take_id)},
                {"valid", json()},
                {"parses", json()},
                {"message", "no grammar"},
                {"actions", actions_json},
                {"violation", json()},
                {"requirements", json::array()},
                {"suggestions", json::array()},
                {"complete", json()}};
  }
  TakeValidation v = ValidateClips(*parser, actions, kNoSymbol);
  json out = {{"take", RecordRef("take", take_id)},
              {"valid", v.valid()},
              {"parses", v.parses},
              {"message", v.message}};
  out["actions"] = actions_json;
  out["violation"] = json();
  if (!v.parses && v.violating_clip < actions.size()) {
    const ActionClip& c = actions[v.violating_clip];
    out["violation"] = {{"clip", RecordRef("clip", c.clip_id)},
                        {"index", v.violating_clip},
                        {"first", c.first},
                        {"end", c.end}};
  }
  json requirements = json::array();
  for (const RequirementViolation& r : v.requirements) {
    requirements.push_back(
        {{"clip", RecordRef("clip", actions[r.clip_index].clip_id)}, {"message", r.message}});
  }
  out["requirements"] = requirements;
  // Suggestions: what may follow the longest valid prefix.
  std::vector<std::string> names;
  names.reserve(actions.size());
  for (const ActionClip& a : actions) names.push_back(a.symbol);
  std::vector<SymbolId> ids = ActionIds(*grammar, names);
  size_t prefix = v.parses ? ids.size() : std::min<size_t>(v.diagnostic.position, ids.size());
  Suggestion s = parser->Suggest(std::span<const SymbolId>(ids.data(), prefix), kNoSymbol);
  json next = json::array();
  for (SymbolId id : s.next) next.push_back(grammar->symbol_name(id));
  out["suggestions"] = next;
  out["complete"] = s.complete;
  return out;
}

// The event's id from the path and its row_version from the body or the query (required: an
// edit names the version it saw).
namespace {
std::optional<HttpError> EventVersion(const httplib::Request& req, const Body* body,
                                      int64_t& version) {
  if (body) return body->Int("row_version", version, 1, INT64_MAX, true);
  if (!req.has_param("row_version")) return HttpError{400, "missing query parameter 'row_version'"};
  auto v = ParseInt(req.get_param_value("row_version"));
  if (!v || *v < 1) return HttpError{400, "row_version must be a positive integer"};
  version = *v;
  return std::nullopt;
}
}  // namespace

void AnnotateServer::Impl::AnnotationRoutes() {
  http.Get(R"(/api/takes/(\d+)/events)",
           [this](const httplib::Request& req, httplib::Response& res) {
             Handle(res, [&]() -> Reply {
               auto id = PathId(req);
               if (!id) return HttpError{404, "no such take"};
               if (auto take = library.GetTake(*id); !take) return FromError(take.error());
               auto events = ClipStore(library, options.who, Track(req)).EventsOf(*id);
               if (!events) return FromError(events.error());
               json out = json::array();
               for (const Event& e : *events) out.push_back(EventJson(e));
               return out;
             });
           });
  http.Get(R"(/api/takes/(\d+)/validation)",
           [this](const httplib::Request& req, httplib::Response& res) {
             Handle(res, [&]() -> Reply {
               auto id = PathId(req);
               if (!id) return HttpError{404, "no such take"};
               return Validation(*id, Track(req));
             });
           });
  // Events of a take (or of every take) by kind and frame range: ?take=&kind=&first=&end=.
  http.Get("/api/events", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> Reply {
      EventQuery query;
      auto param = [&](const char* key,
                       int64_t max) -> std::variant<std::optional<int64_t>, HttpError> {
        if (!req.has_param(key)) return std::optional<int64_t>();
        auto v = ParseInt(req.get_param_value(key));
        if (!v || *v < 0 || *v > max) {
          return HttpError{
              400, std::string(key) + " must be an integer in [0, " + std::to_string(max) + "]"};
        }
        return v;
      };
      std::variant<std::optional<int64_t>, HttpError> take = std::optional<int64_t>();
      if (req.has_param("take")) {
        auto id = ParseTakeRef(req.get_param_value("take"));
        if (id) {
          take = id;
        } else {
          take = HttpError{400, "take must be a take reference (take:N or N)"};
        }
      }
      auto first = param("first", kMaxFrame);
      auto end = param("end", kMaxFrame);
      for (auto* p : {&take, &first, &end}) {
        if (auto* e = std::get_if<HttpError>(p)) return *e;
      }
      query.take_id = std::get<0>(take);
      if (auto f = std::get<0>(first)) query.first = static_cast<uint32_t>(*f);
      if (auto e = std::get<0>(end)) query.end = static_cast<uint32_t>(*e);
      if (req.has_param("kind")) query.kind = req.get_param_value("kind");
      if (query.take_id) {
        if (auto record = library.GetTake(*query.take_id); !record)
          return FromError(record.error());
      }
      auto events = ClipStore(library, options.who, Track(req)).FindEvents(query);
      if (!events) return FromError(events.error());
      json out = json::array();
      for (const Event& e : *events) out.push_back(EventJson(e));
      return out;
    });
  });
  http.Get(R"(/api/events/(\d+))", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> Reply {
      auto id = PathId(req);
      if (!id) return HttpError{404, "no such event"};
      auto event = ClipStore(library, options.who, Track(req)).GetEvent(*id);
      if (!event) return FromError(event.error());
      return EventJson(*event);
    });
  });
  // A new event; the same kind at the same frame of the take is a 409 (ClipStore::AddEvent).
  http.Post("/api/events", [this](const httplib::Request& req, httplib::Response& res) {
    HandleBody(
        req, res,
        [&](const Body& body) -> Reply {
          int64_t take = 0, frame = 0;
          std::string kind;
          if (auto e = body.Ref("take", "take", take, true)) return *e;
          if (auto e = body.Int("frame", frame, 0, kMaxFrame, true)) return *e;
          if (auto e = body.String("kind", kind, true)) return *e;
          auto event = ClipStore(library, Who(req), Track(req))
                           .AddEvent(take, static_cast<uint32_t>(frame), kind, "annotator");
          if (!event) return FromError(event.error());
          return EventJson(*event);
        },
        201);
  });
  // Rename and/or move an event: {row_version, kind?, frame?} (ClipStore::EditEvent).
  http.Patch(R"(/api/events/(\d+))", [this](const httplib::Request& req, httplib::Response& res) {
    HandleIdBody(req, res, "no such event", [&](int64_t id, const Body& body) -> Reply {
      int64_t version = 0, frame = -1;
      std::string kind;
      if (auto e = EventVersion(req, &body, version)) return *e;
      if (auto e = body.String("kind", kind, false)) return *e;
      if (auto e = body.Int("frame", frame, 0, kMaxFrame, false)) return *e;
      if (body.has("kind") && kind.empty()) return HttpError{400, "field 'kind' must not be empty"};
      if (kind.empty() && frame < 0) return HttpError{400, "nothing to change: give kind or frame"};
      ClipStore store(library, Who(req), Track(req));
      if (auto event = store.GetEvent(id); !event) return FromError(event.error());
      EventEdit edit;
      if (!kind.empty()) edit.kind = kind;
      if (frame >= 0) edit.frame = static_cast<uint32_t>(frame);
      auto edited = store.EditEvent(id, edit, version);
      if (!edited) return EventConflict(store, id, edited.error());
      return EventJson(*edited);
    });
  });
  http.Delete(R"(/api/events/(\d+))", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> Reply {
      auto id = PathId(req);
      if (!id) return HttpError{404, "no such event"};
      int64_t version = 0;
      if (auto e = EventVersion(req, nullptr, version)) return *e;
      ClipStore store(library, Who(req), Track(req));
      if (auto event = store.GetEvent(*id); !event) return FromError(event.error());
      if (Status removed = store.RemoveEvent(*id, version); !removed)
        return EventConflict(store, *id, removed.error());
      return json{{"removed", *id}};
    });
  });
  // A relation (RelateClips, as `mogra relate`: B in A's take or a take of the same session).
  http.Post("/api/relations", [this](const httplib::Request& req, httplib::Response& res) {
    HandleBody(
        req, res,
        [&](const Body& body) -> Reply {
          int64_t a_id = 0, b_id = 0, frame_a = -1, frame_b = -1;
          RelateRequest request;
          if (auto e = body.Ref("a", "clip", a_id, true)) return *e;
          if (auto e = body.Ref("b", "clip", b_id, true)) return *e;
          if (auto e = body.String("kind", request.kind, true)) return *e;
          if (auto e = body.Int("frame_a", frame_a, 0, kMaxFrame, false)) return *e;
          if (auto e = body.Int("frame_b", frame_b, 0, kMaxFrame, false)) return *e;
          request.clip_a = a_id;
          request.clip_b = b_id;
          if (frame_a >= 0) request.frame_a = static_cast<uint32_t>(frame_a);
          if (frame_b >= 0) request.frame_b = static_cast<uint32_t>(frame_b);
          ClipStore store(library, Who(req), Track(req));
          auto stored = RelateClips(store, request);
          if (!stored) return FromError(stored.error());
          return RelationJson(*stored);
        },
        201);
  });
  // Undo the author's own latest batch (as `mogra undo`); {"anyone": true} takes whoever's is
  // latest (`mogra undo --anyone`).
  http.Post("/api/undo", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> Reply {
      bool anyone = false;
      if (!req.body.empty()) {
        auto parsed = Body::Parse(req.body);
        if (auto* e = std::get_if<HttpError>(&parsed)) return *e;
        if (auto e = std::get<Body>(parsed).Bool("anyone", anyone)) return *e;
      }
      auto undone = UndoLastBatch(library, Who(req), anyone ? UndoScope::kAnyone : UndoScope::kOwn);
      if (!undone) return FromError(undone.error());
      // The undo restored the proposals the batch changed: the loop follows, writing nothing.
      ClipStore follow(library, Who(req), live_labels_track);
      if (live_labels) Propagate(follow, "annotator: undo", false);
      return json{{"undone_batch", undone->undone_batch},
                  {"command", undone->command},
                  {"who", undone->who},
                  {"at", undone->at},
                  {"rows", undone->rows}};
    });
  });
  // Every symbol clips use, with its counts and whether the grammar has it: the page offers
  // them beside the grammar's terminals.
  http.Get("/api/symbols", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> Reply {
      auto used = ClipStore(library, options.who, Track(req)).Symbols();
      if (!used) return FromError(used.error());
      json out = json::array();
      for (const ClipStore::SymbolUse& s : *used) {
        out.push_back({{"symbol", s.symbol},
                       {"clips", s.clips},
                       {"confirmed", s.confirmed},
                       {"in_grammar", InGrammar(s.symbol)}});
      }
      return out;
    });
  });
}

}  // namespace mogra
