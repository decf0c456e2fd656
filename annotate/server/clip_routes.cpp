// The annotator's clip routes: reads, the proposal queue, and every clip edit (docs/annotator.md).
// Each edit is one db/ClipStore call, with the row version the client last saw.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "annotate/server/server_impl.h"
#include "db/example_segmentation.h"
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

json AnnotateServer::Impl::Propagate(ClipStore& store, const std::string& command, bool write) {
  const auto start = std::chrono::steady_clock::now();
  if (live_labels && live_labels_track != store.track()) live_labels.reset();
  if (!live_labels) {
    std::fprintf(stderr, "annotate: learning loop: computing the kNN feature of every clip\n");
    auto loaded = LiveLabels::Load(store, {}, [](size_t done, size_t total) {
      if (done == total || done % 100 == 0)
        std::fprintf(stderr, "annotate: learning loop: %zu / %zu takes\n", done, total);
    });
    if (!loaded) return json{{"error", loaded.error().message}};
    live_labels = std::make_unique<LiveLabels>(std::move(*loaded));
    live_labels_track = store.track();
  }
  auto report = live_labels->Sync(store, command + " (kNN proposals)", write);
  if (!report) {
    live_labels.reset();  // rebuilt from the catalog at the next need
    return json{{"error", report.error().message}};
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  json changed = json::array();
  for (int64_t id : report->changed_clips) changed.push_back(RecordRef("clip", id));
  return json{{"clips", report->clips},     {"confirmed", report->confirmed},
              {"changed", report->changed}, {"relabelled", report->relabelled},
              {"changed_clips", changed},   {"ms", ms}};
}

void AnnotateServer::Impl::ClipRoutes() {
  http.Get(R"(/api/takes/(\d+)/clips)",
           [this](const httplib::Request& req, httplib::Response& res) {
             Handle(res, [&]() -> Reply {
               auto id = PathId(req);
               if (!id) return HttpError{404, "no such take"};
               if (auto take = library.GetTake(*id); !take) return FromError(take.error());
               ClipQuery query;
               query.take_id = *id;
               auto clips = ClipStore(library, options.who, Track(req)).Find(query);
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
      auto clips = ClipStore(library, options.who, Track(req)).Find(query);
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
      const std::string order = req.has_param("order") ? req.get_param_value("order") : "gain";
      if (order != "gain" && order != "uncertain" && order != "confidence")
        return HttpError{400, "order must be gain, uncertain or confidence"};
      ClipStore store(library, options.who, Track(req));
      auto clips = store.Find(query);
      if (!clips) return FromError(clips.error());
      // confidence: the most confident first (bulk accept); uncertain and gain: the learning
      // loop's queue (LabelLoop::Queue), clips outside the loop after it, least confident first.
      std::map<int64_t, float> gain;
      if (order != "confidence") {
        if (!live_labels) Propagate(store, "annotator: learning loop", false);
        if (live_labels) {
          for (const QueuedClip& q :
               live_labels->Queue(order == "gain" ? LabelLoop::QueueOrder::kExpectedGain
                                                  : LabelLoop::QueueOrder::kLeastCertain,
                                  SIZE_MAX))
            gain[q.clip_id] = q.gain;
        }
      }
      std::stable_sort(clips->begin(), clips->end(), [&](const Clip& a, const Clip& b) {
        if (order == "confidence") return a.confidence.value_or(-1.0) > b.confidence.value_or(-1.0);
        auto ga = gain.find(a.id), gb = gain.find(b.id);
        if ((ga != gain.end()) != (gb != gain.end())) return ga != gain.end();
        if (ga != gain.end() && ga->second != gb->second) return ga->second > gb->second;
        return a.confidence.value_or(-1.0) < b.confidence.value_or(-1.0);
      });
      json out = json::array();
      for (const Clip& c : *clips) {
        json row = ClipJson(c);
        if (auto g = gain.find(c.id); g != gain.end()) row["gain"] = g->second;
        out.push_back(std::move(row));
      }
      return out;
    });
  });
  http.Get(R"(/api/clips/(\d+))", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> Reply {
      auto id = PathId(req);
      if (!id) return HttpError{404, "no such clip"};
      ClipStore store(library, options.who, Track(req));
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
          ClipStore store(library, Who(req), Track(req));
          return EditAndPropagate(store, "clip add take:" + std::to_string(take), [&]() -> Reply {
            auto added = store.Add(clip);
            if (!added) return FromError(added.error());
            return ClipJson(*added);
          });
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
      ClipStore store(library, Who(req), Track(req));
      auto clip = store.Get(id);
      if (!clip) return FromError(clip.error());
      const std::string command =
          (!symbol.empty() && symbol != clip->symbol ? "label"
                                                     : (confirm ? "confirm" : "clip trim")) +
          std::string(" clip:") + std::to_string(id);
      return EditAndPropagate(store, command, [&]() -> Reply {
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
  });
  // Confirm: ClipStore::Confirm, the one confirm rule: a confirmed clip is left as it is (no new
  // version, no log batch); a stale version is a 409.
  http.Post(
      R"(/api/clips/(\d+)/confirm)", [this](const httplib::Request& req, httplib::Response& res) {
        HandleIdBody(req, res, "no such clip", [&](int64_t id, const Body& body) -> Reply {
          int64_t version = 0;
          if (auto e = body.Int("row_version", version, 1, INT64_MAX, true)) return *e;
          ClipStore store(library, Who(req), Track(req));
          if (auto clip = store.Get(id); !clip) return FromError(clip.error());
          return EditAndPropagate(store, "confirm clip:" + std::to_string(id), [&]() -> Reply {
            auto confirmed = store.Confirm({{id, version}});
            if (!confirmed) return Conflict(store, id, confirmed.error());
            return ClipJson(confirmed->clips.front());
          });
        });
      });
  // Bulk accept: {clips: [{id, row_version}, …]} in one Confirm: all or none, one transaction and
  // one batch (one undo takes them all back).
  http.Post("/api/clips/confirm", [this](const httplib::Request& req, httplib::Response& res) {
    HandleBody(req, res, [&](const Body& body) -> Reply {
      std::vector<std::pair<int64_t, int64_t>> wanted;
      if (auto e = body.IdVersions("clips", wanted)) return *e;
      ClipStore store(library, Who(req), Track(req));
      std::vector<ClipAtVersion> clips;
      clips.reserve(wanted.size());
      for (auto [id, version] : wanted) clips.push_back({id, version});
      return EditAndPropagate(
          store,
          clips.size() == 1 ? "confirm clip:" + std::to_string(clips.front().id)
                            : "confirm " + std::to_string(clips.size()) + " clips",
          [&]() -> Reply {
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
  });
  http.Post(R"(/api/clips/(\d+)/split)", [this](const httplib::Request& req,
                                                httplib::Response& res) {
    HandleIdBody(
        req, res, "no such clip",
        [&](int64_t id, const Body& body) -> Reply {
          int64_t version = 0, frame = 0;
          if (auto e = body.Int("row_version", version, 1, INT64_MAX, true)) return *e;
          if (auto e = body.Int("frame", frame, 0, kMaxFrame, true)) return *e;
          ClipStore store(library, Who(req), Track(req));
          if (auto clip = store.Get(id); !clip) return FromError(clip.error());
          return EditAndPropagate(store, "clip split clip:" + std::to_string(id), [&]() -> Reply {
            auto halves = store.Split(id, static_cast<uint32_t>(frame), version);
            if (!halves) return Conflict(store, id, halves.error());
            return json{{"kept", ClipJson(halves->first)}, {"added", ClipJson(halves->second)}};
          });
        },
        201);
  });
  // Label by example (issue 15): this clip, with the confirmed clips of its symbol (at most 8),
  // are the examples; every take ("takes": [refs…] for fewer) is searched and the proposals are
  // written as one command (one undo). Body: {"takes"?: [...], "min_confidence"?: 0..0.999}.
  http.Post(R"(/api/clips/(\d+)/similar)", [this](const httplib::Request& req,
                                                  httplib::Response& res) {
    HandleIdBody(req, res, "no such clip", [&](int64_t id, const Body& body) -> Reply {
      ExampleSearchOptions search;
      std::optional<double> min_confidence;
      if (auto e = body.Number("min_confidence", min_confidence, 0.0, 0.999)) return *e;
      if (min_confidence) search.min_confidence = static_cast<float>(*min_confidence);
      ClipStore store(library, Who(req), Track(req));
      auto clip = store.Get(id);
      if (!clip) return FromError(clip.error());
      std::vector<ExampleSpec> examples = {
          {clip->take_id, {clip->first, clip->end}, clip->symbol, clip->id}};
      const std::string symbols[] = {clip->symbol};
      if (auto confirmed = ConfirmedExamples(store, symbols, 8); confirmed) {
        for (const ExampleSpec& e : *confirmed) {
          if (e.clip_id != clip->id) examples.push_back(e);
        }
      }
      std::vector<int64_t> targets;
      if (body.has("takes")) {
        const json& takes = body.field("takes");
        if (!takes.is_array() || takes.size() > 100000)
          return HttpError{400, "field 'takes' must be an array of take references"};
        for (size_t i = 0; i < takes.size(); ++i) {
          auto take = RefFromJson(takes[i], "take");
          if (!take)
            return HttpError{400, "/takes/" + std::to_string(i) + ": expected a take reference"};
          if (auto record = library.GetTake(*take); !record) return FromError(record.error());
          targets.push_back(*take);
        }
      } else {
        auto all = library.ListTakes();
        if (!all) return FromError(all.error());
        for (const TakeRecord& take : *all) targets.push_back(take.id);
      }
      auto found = SegmentByExamples(library, store, examples, targets, search);
      if (!found) return FromError(found.error());
      auto stored = StoreExampleSegmentation(store, *found,
                                             "annotator: similar to clip:" + std::to_string(id),
                                             SegmentMode::kKeepUncovered);
      if (!stored) return FromError(stored.error());
      return ExampleSegmentationJson(examples, *found, *stored);
    });
  });
  http.Post("/api/clips/merge", [this](const httplib::Request& req, httplib::Response& res) {
    HandleBody(req, res, [&](const Body& body) -> Reply {
      int64_t a = 0, b = 0, va = 0, vb = 0;
      if (auto e = body.Ref("a", "clip", a, true)) return *e;
      if (auto e = body.Ref("b", "clip", b, true)) return *e;
      if (auto e = body.Int("row_version_a", va, 1, INT64_MAX, true)) return *e;
      if (auto e = body.Int("row_version_b", vb, 1, INT64_MAX, true)) return *e;
      ClipStore store(library, Who(req), Track(req));
      // ClipStore::Merge takes no versions; under the server's lock, check them first.
      for (auto [id, version] : {std::pair{a, va}, std::pair{b, vb}}) {
        if (auto e = CheckVersion(store, id, version)) return *e;
      }
      return EditAndPropagate(store,
                              "clip merge clip:" + std::to_string(a) + " clip:" + std::to_string(b),
                              [&]() -> Reply {
                                auto merged = store.Merge(a, b);
                                if (!merged) return FromError(merged.error());
                                return ClipJson(*merged);
                              });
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
      ClipStore store(library, Who(req), Track(req));
      if (auto clip = store.Get(*id); !clip) return FromError(clip.error());
      return EditAndPropagate(store, "clip rm clip:" + std::to_string(*id), [&]() -> Reply {
        if (Status removed = store.Remove(*id, *version); !removed)
          return Conflict(store, *id, removed.error());
        return json{{"removed", *id}};
      });
    });
  });
}

}  // namespace mogra
