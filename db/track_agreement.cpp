#include "db/track_agreement.h"

#include <algorithm>
#include <map>
#include <set>

#include "db/clips.h"
#include "db/records_json.h"

namespace mogra {
namespace {

using json = nlohmann::json;

// Every clip of a track, grouped by take.
Result<std::map<int64_t, std::vector<LabelledSpan>>> TrackSpans(
    Library& library, const std::optional<std::string>& track, bool confirmed_only) {
  ClipQuery query;
  if (confirmed_only) query.status = kConfirmed;
  auto clips = ClipStore(library, "", track).Find(query);
  if (!clips) return clips.error();
  std::map<int64_t, std::vector<LabelledSpan>> spans;
  for (const Clip& clip : *clips) {
    spans[clip.take_id].push_back(
        LabelledSpan{clip.first, clip.end, clip.symbol, clip.status == kConfirmed});
  }
  return spans;
}

json KappaJson(const Kappa& kappa) {
  json out = {{"kappa", kappa.kappa ? json(*kappa.kappa) : json()},
              {"observed", kappa.observed},
              {"chance", kappa.chance}};
  if (!kappa.kappa) out["kappa_undefined"] = kappa.undefined_reason;
  return out;
}

json Optional(const std::optional<double>& value) {
  return value ? json(*value) : json();
}

json Label(const std::string& symbol) {
  return symbol.empty() ? json() : json(symbol);
}

}  // namespace

Result<TrackAgreement> CompareTracks(Library& library, const TrackAgreementQuery& query) {
  if (query.track_a == query.track_b) {
    return MakeError(ErrorCode::kInvalidInput, "agreement compares two different tracks, found " +
                                                   TrackName(query.track_a) + " twice");
  }
  auto spans_a = TrackSpans(library, query.track_a, query.confirmed_only);
  if (!spans_a) return spans_a.error();
  auto spans_b = TrackSpans(library, query.track_b, query.confirmed_only);
  if (!spans_b) return spans_b.error();
  TrackAgreement out;
  out.track_a = query.track_a;
  out.track_b = query.track_b;
  out.confirmed_only = query.confirmed_only;
  if (!query.takes.empty()) {
    const std::set<int64_t> unique(query.takes.begin(), query.takes.end());
    out.takes.assign(unique.begin(), unique.end());
  } else {
    for (const auto& [take, spans] : *spans_a) {
      if (spans_b->count(take)) {
        out.takes.push_back(take);
      } else {
        out.only_a.push_back(take);
      }
    }
    for (const auto& [take, spans] : *spans_b) {
      if (!spans_a->count(take)) out.only_b.push_back(take);
    }
  }
  std::vector<TakeTracks> takes;
  takes.reserve(out.takes.size());
  for (int64_t take_id : out.takes) {
    auto take = library.GetTake(take_id);
    if (!take) return take.error();
    TakeTracks tracks;
    tracks.take_id = take_id;
    tracks.frames = static_cast<uint32_t>(take->frames);
    if (auto found = spans_a->find(take_id); found != spans_a->end())
      tracks.a = std::move(found->second);
    if (auto found = spans_b->find(take_id); found != spans_b->end())
      tracks.b = std::move(found->second);
    takes.push_back(std::move(tracks));
  }
  out.report = ComputeAgreement(takes, query.options);
  return out;
}

json TracksJson(const std::vector<TrackUse>& tracks) {
  json out = json::array();
  for (const TrackUse& t : tracks) {
    out.push_back({{"track", TrackName(t.annotator)},
                   {"default", !t.annotator},
                   {"clips", t.clips},
                   {"confirmed", t.confirmed},
                   {"takes", t.takes}});
  }
  return out;
}

json TrackAgreementJson(const TrackAgreement& agreement) {
  const AgreementReport& report = agreement.report;
  auto refs = [](const std::vector<int64_t>& ids) {
    json list = json::array();
    for (int64_t id : ids) list.push_back(RecordRef("take", id));
    return list;
  };
  json categories = json::array();
  for (const CategoryAgreement& category : report.categories) {
    json entry = KappaJson(category.kappa);
    entry["symbol"] = Label(category.symbol);
    entry["frames_a"] = category.frames_a;
    entry["frames_b"] = category.frames_b;
    entry["frames_both"] = category.frames_both;
    categories.push_back(std::move(entry));
  }
  const BoundaryAgreement& boundaries = report.boundaries;
  json disagreements = json::array();
  for (const Disagreement& d : report.disagreements) {
    disagreements.push_back({{"take", RecordRef("take", d.take_id)},
                             {"first", d.first},
                             {"end", d.end},
                             {"frames", d.frames()},
                             {"a", Label(d.label_a)},
                             {"b", Label(d.label_b)}});
  }
  json overall = KappaJson(report.overall);
  overall["frames"] = report.frames;
  overall["agreed_frames"] = report.agreed_frames;
  return {
      {"a", TrackName(agreement.track_a)},
      {"b", TrackName(agreement.track_b)},
      {"clips", agreement.confirmed_only ? "confirmed" : "all"},
      {"takes", refs(agreement.takes)},
      {"only_a", refs(agreement.only_a)},
      {"only_b", refs(agreement.only_b)},
      {"unlabelled", "a category of its own (symbol null): frames no clip of that track covers"},
      {"overall", overall},
      {"overlap_frames_a", report.overlap_frames_a},
      {"overlap_frames_b", report.overlap_frames_b},
      {"categories", categories},
      {"boundaries",
       {{"tolerance_frames", boundaries.tolerance},
        {"a", boundaries.boundaries_a},
        {"b", boundaries.boundaries_b},
        {"matched", boundaries.matched},
        {"unmatched_a", boundaries.unmatched_a},
        {"unmatched_b", boundaries.unmatched_b},
        {"mean_frames", Optional(boundaries.mean_frames)},
        {"p90_frames", boundaries.p90_frames ? json(*boundaries.p90_frames) : json()},
        {"mean_signed_frames", Optional(boundaries.mean_signed_frames)}}},
      {"disagreements", disagreements},
      {"disagreement_frames", report.disagreement_frames},
      {"unlisted_disagreements", report.unlisted_disagreements},
  };
}

}  // namespace mogra
