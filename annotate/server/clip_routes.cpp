// The annotator's clip routes: reads, the proposal queue, and every clip edit (docs/annotator.md).
// Each edit is one db/ClipStore call, with the row version the client last saw.
#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "annotate/server/server_impl.h"
#include "db/records_json.h"

namespace mogra {

using namespace annotate_http;

namespace {

// 404 when the clip is gone, 409 with its current state when it is not at `version`.
std::optional<HttpError> CheckVersion(ClipStore& store, int64_t id, int64_t version) {
  auto clip = store.Get(id);
  if (!clip) return FromError(clip.error());
  if (clip->row_version == version) return std::nullopt;
  HttpError e{409, "clip:" + std::to_string(id) +
                       " was changed by someone else (it is at version " +
                       std::to_string(clip->row_version) + ", you edited version " +
                       std::to_string(version) + ")"};
  e.extra["current"] = ClipJson(*clip);
  return e;
}

}  // namespace

void AnnotateServer::Impl::ClipRoutes() {
  http.Get(R"(/api/takes/(\d+)/clips)",
           [this](const httplib::Request& req, httplib::Response& res) {
             Handle(res, [&]() -> Reply {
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
  http.Get("/api/clips", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> Reply {
      ClipQuery query;
      if (req.has_param("take")) {
        auto take = ParseTakeRef(req.get_param_value("take"));
        if (!take) return HttpError{400, "take must be a take reference (take:N or N)"};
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
    Handle(res, [&]() -> Reply {
      ClipQuery query;
      query.status = kProposed;
      if (req.has_param("take")) {
        auto take = ParseTakeRef(req.get_param_value("take"));
        if (!take) return HttpError{400, "take must be a take reference (take:N or N)"};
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
    Handle(res, [&]() -> Reply {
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
    HandleBody(
        req, res,
        [&](const Body& body) -> Reply {
          int64_t take = 0, first = 0, end = 0;
          std::string symbol, status = kProposed;
          bool confirm = false;
          std::optional<double> confidence;
          if (auto e = body.Ref("take", "take", take, true)) return *e;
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
    HandleIdBody(req, res, "no such clip", [&](int64_t id, const Body& body) -> Reply {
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
      auto clip = store.Get(id);
      if (!clip) return FromError(clip.error());
      int64_t expected = version;
      if (first >= 0) {
        auto trimmed =
            store.Trim(id, static_cast<uint32_t>(first), static_cast<uint32_t>(end), expected);
        if (!trimmed) return Conflict(store, id, trimmed.error());
        expected = trimmed->row_version;
        clip = *trimmed;
      }
      if (confirm && (symbol.empty() || symbol == clip->symbol)) {
        // A confirm (ClipStore::Confirm keeps the confidence; on a confirmed clip a no-op).
        auto confirmed = store.Confirm({{id, expected}});
        if (!confirmed) return Conflict(store, id, confirmed.error());
        clip = confirmed->clips.front();
      } else if (!symbol.empty()) {  // setting what is there already is a no-op too
        auto labelled = store.Label(id, symbol, confirm, expected);
        if (!labelled) return Conflict(store, id, labelled.error());
        clip = *labelled;
      }
      return ClipJson(*clip);
    });
  });
  // Confirm: ClipStore::Confirm, the one confirm rule: a confirmed clip is left as it is (no new
  // version, no log batch); a stale version is a 409.
  http.Post(R"(/api/clips/(\d+)/confirm)",
            [this](const httplib::Request& req, httplib::Response& res) {
              HandleIdBody(req, res, "no such clip", [&](int64_t id, const Body& body) -> Reply {
                int64_t version = 0;
                if (auto e = body.Int("row_version", version, 1, INT64_MAX, true)) return *e;
                ClipStore store(library, Who(req));
                if (auto clip = store.Get(id); !clip) return FromError(clip.error());
                auto confirmed = store.Confirm({{id, version}});
                if (!confirmed) return Conflict(store, id, confirmed.error());
                return ClipJson(confirmed->clips.front());
              });
            });
  // Bulk accept: {clips: [{id, row_version}, …]} in one Confirm: all or none, one transaction and
  // one batch (one undo takes them all back).
  http.Post("/api/clips/confirm", [this](const httplib::Request& req, httplib::Response& res) {
    HandleBody(req, res, [&](const Body& body) -> Reply {
      std::vector<std::pair<int64_t, int64_t>> wanted;
      if (auto e = body.IdVersions("clips", wanted)) return *e;
      ClipStore store(library, Who(req));
      std::vector<ClipAtVersion> clips;
      clips.reserve(wanted.size());
      for (auto [id, version] : wanted) clips.push_back({id, version});
      auto confirmed = store.Confirm(clips);
      if (!confirmed && confirmed.error().code == ErrorCode::kConflict) {
        // 409 with the state of the first clip that is not at the version sent.
        for (auto [id, version] : wanted) {
          if (auto stale = CheckVersion(store, id, version)) return *stale;
        }
      }
      if (!confirmed) return FromError(confirmed.error());
      json out = json::array();
      for (const Clip& c : confirmed->clips) out.push_back(ClipJson(c));
      return json{{"confirmed", out}, {"newly_confirmed", confirmed->newly_confirmed}};
    });
  });
  http.Post(
      R"(/api/clips/(\d+)/split)", [this](const httplib::Request& req, httplib::Response& res) {
        HandleIdBody(
            req, res, "no such clip",
            [&](int64_t id, const Body& body) -> Reply {
              int64_t version = 0, frame = 0;
              if (auto e = body.Int("row_version", version, 1, INT64_MAX, true)) return *e;
              if (auto e = body.Int("frame", frame, 0, kMaxFrame, true)) return *e;
              ClipStore store(library, Who(req));
              if (auto clip = store.Get(id); !clip) return FromError(clip.error());
              auto halves = store.Split(id, static_cast<uint32_t>(frame), version);
              if (!halves) return Conflict(store, id, halves.error());
              return json{{"kept", ClipJson(halves->first)}, {"added", ClipJson(halves->second)}};
            },
            201);
      });
  http.Post("/api/clips/merge", [this](const httplib::Request& req, httplib::Response& res) {
    HandleBody(req, res, [&](const Body& body) -> Reply {
      int64_t a = 0, b = 0, va = 0, vb = 0;
      if (auto e = body.Ref("a", "clip", a, true)) return *e;
      if (auto e = body.Ref("b", "clip", b, true)) return *e;
      if (auto e = body.Int("row_version_a", va, 1, INT64_MAX, true)) return *e;
      if (auto e = body.Int("row_version_b", vb, 1, INT64_MAX, true)) return *e;
      ClipStore store(library, Who(req));
      // ClipStore::Merge takes no versions; under the server's lock, check them first.
      for (auto [id, version] : {std::pair{a, va}, std::pair{b, vb}}) {
        if (auto e = CheckVersion(store, id, version)) return *e;
      }
      auto merged = store.Merge(a, b);
      if (!merged) return FromError(merged.error());
      return ClipJson(*merged);
    });
  });
  http.Delete(R"(/api/clips/(\d+))", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> Reply {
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
}

}  // namespace mogra
