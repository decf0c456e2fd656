// The annotator's annotation routes beside the clips: events, relations, the take's grammar
// verdict, the symbols in use, and undo (docs/annotator.md).
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "annotate/partner_pose.h"
#include "annotate/server/api_json.h"
#include "annotate/server/server_impl.h"
#include "db/annotation_log.h"
#include "grammars/take_validation.h"

namespace mogra {

using namespace annotate_http;

AnnotateServer::Impl::Reply AnnotateServer::Impl::Validation(int64_t take_id) {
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
  json actions_json = json::array();
  for (const ActionClip& a : actions) actions_json.push_back(a.symbol);
  if (!grammar) {  // the action string only
    return json{{"take", take_id},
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
  json out = {
      {"take", take_id}, {"valid", v.valid()}, {"parses", v.parses}, {"message", v.message}};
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
  std::vector<SymbolId> ids = ActionIds(*grammar, names);
  size_t prefix = v.parses ? ids.size() : std::min<size_t>(v.diagnostic.position, ids.size());
  Suggestion s = parser->Suggest(std::span<const SymbolId>(ids.data(), prefix), kNoSymbol);
  json next = json::array();
  for (SymbolId id : s.next) next.push_back(grammar->symbol_name(id));
  out["suggestions"] = next;
  out["complete"] = s.complete;
  return out;
}

Result<std::map<std::string, AnnotateServer::Impl::SymbolCount>>
AnnotateServer::Impl::SymbolCounts() {
  auto clips = ClipStore(library, options.who).Find({});
  if (!clips) return clips.error();
  std::map<std::string, SymbolCount> counts;
  for (const Clip& c : *clips) {
    SymbolCount& n = counts[c.symbol];
    ++n.clips;
    n.confirmed += c.status == kConfirmed;
  }
  return counts;
}

void AnnotateServer::Impl::AnnotationRoutes() {
  http.Get(R"(/api/takes/(\d+)/events)",
           [this](const httplib::Request& req, httplib::Response& res) {
             Handle(res, [&]() -> Reply {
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
             Handle(res, [&]() -> Reply {
               auto id = PathId(req);
               if (!id) return HttpError{404, "no such take"};
               return Validation(*id);
             });
           });
  http.Post("/api/events", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(
        res,
        [&]() -> Reply {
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
        [&]() -> Reply {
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
    Handle(res, [&]() -> Reply {
      auto undone = UndoLastBatch(library.connection(), Who(req));
      if (!undone) return FromError(undone.error());
      return json{{"undone_batch", undone->undone_batch},
                  {"command", undone->command},
                  {"who", undone->who},
                  {"at", undone->at},
                  {"rows", undone->rows}};
    });
  });
  // Every symbol clips use, with its counts and whether the grammar has it: the page offers
  // them beside the grammar's terminals.
  http.Get("/api/symbols", [this](const httplib::Request&, httplib::Response& res) {
    Handle(res, [&]() -> Reply {
      auto counts = SymbolCounts();
      if (!counts) return FromError(counts.error());
      json out = json::array();
      for (const auto& [symbol, n] : *counts) {
        out.push_back({{"symbol", symbol},
                       {"clips", n.clips},
                       {"confirmed", n.confirmed},
                       {"in_grammar", InGrammar(symbol)}});
      }
      return out;
    });
  });
}

}  // namespace mogra
