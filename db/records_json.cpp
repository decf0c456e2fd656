#include "db/records_json.h"

#include "core/label_choice.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mogra {
namespace {

using json = nlohmann::json;

json Nullable(const std::optional<std::string>& value) {
  return value ? json(*value) : json();
}

template <typename T>
json NullableNumber(const std::optional<T>& value) {
  return value ? json(*value) : json();
}

json NullableRef(std::string_view kind, const std::optional<int64_t>& id) {
  return id ? json(RecordRef(kind, *id)) : json();
}

}  // namespace

double RoundedFps(double frame_time) {
  if (!(frame_time > 0)) return 0.0;
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", 1.0 / frame_time);
  return std::strtod(text, nullptr);
}

std::string RecordRef(std::string_view kind, int64_t id) {
  return std::string(kind) + ":" + std::to_string(id);
}

std::optional<int64_t> RefFromJson(const nlohmann::json& value, std::string_view kind) {
  if (value.is_number_integer()) {
    const int64_t id = value.get<int64_t>();
    return id >= 1 ? std::optional<int64_t>(id) : std::nullopt;
  }
  if (!value.is_string()) return std::nullopt;
  std::string_view text = value.get_ref<const std::string&>();
  if (text.size() > kind.size() && text.substr(0, kind.size()) == kind &&
      text[kind.size()] == ':') {
    text.remove_prefix(kind.size() + 1);
  }
  int64_t id = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || id < 1)
    return std::nullopt;
  return id;
}

const char* ImportOutcomeName(ImportOutcome outcome) {
  switch (outcome) {
    case ImportOutcome::kImported:
      return "imported";
    case ImportOutcome::kUnchanged:
      return "unchanged";
    case ImportOutcome::kFailed:
      return "failed";
    case ImportOutcome::kSkipped:
      return "skipped";
  }
  return "?";
}

json ImportReportJson(const ImportReport& report) {
  json files = json::array();
  for (const ImportedFile& file : report.files) {
    json takes = json::array();
    for (int64_t id : file.take_ids) takes.push_back(RecordRef("take", id));
    json entry = {{"path", file.path},
                  {"outcome", ImportOutcomeName(file.outcome)},
                  {"takes", takes},
                  {"bytes", file.bytes},
                  {"frames", file.frames}};
    if (!file.message.empty()) entry["error"] = file.message;
    if (!file.warnings.empty()) entry["warnings"] = file.warnings;
    files.push_back(std::move(entry));
  }
  return {{"imported", report.imported},
          {"unchanged", report.unchanged},
          {"failed", report.failed},
          {"skipped", report.skipped},
          {"bytes", report.bytes},
          {"frames", report.frames},
          {"exr_bytes", report.exr_bytes},
          {"lossy_takes", report.lossy_takes},
          {"max_fk_error_m", report.max_fk_error},
          {"seconds", report.seconds},
          {"interrupted", report.interrupted},
          {"debris_removed", report.debris_removed},
          {"files", files}};
}

json TakeJson(const TakeRecord& take) {
  return {{"id", take.id},
          {"ref", RecordRef("take", take.id)},
          {"name", take.name},
          {"source_path", take.source_path},
          {"source_root", take.source_root},
          {"sha256", take.sha256},
          {"format", take.format},
          {"source_bytes", take.source_bytes},
          {"skeleton_id", take.skeleton_id},
          {"joints", take.joint_count},
          {"channels", take.channel_count},
          {"frames", take.frames},
          {"frame_time", take.frame_time},
          {"fps", RoundedFps(take.frame_time)},
          {"duration_s", take.frames * take.frame_time},
          {"unit", take.unit},
          {"unit_scale", take.unit_scale},
          {"unit_method", take.unit_method},
          {"performer", Nullable(take.performer)},
          {"session", Nullable(take.session)},
          {"date", Nullable(take.date)},
          {"data_sha256", take.data_sha256},
          {"exr_bytes", take.exr_bytes},
          {"layout", take.layout},
          // A lossy take's FK error bound and measured largest error, in metres; null if exact.
          {"precision_m", take.precision_m > 0.0 ? json(take.precision_m) : json(nullptr)},
          {"fk_error_m", take.precision_m > 0.0 ? json(take.fk_error_m) : json(nullptr)},
          {"imported_at", take.imported_at}};
}

json TakeListRowJson(const TakeListRow& row) {
  json out = TakeJson(row.take);
  out["status"] = TakeStatusName(row.status);
  out["clips"] = row.clips;
  out["confirmed_clips"] = row.confirmed;
  out["parses"] = row.parses ? json(*row.parses) : json();
  return out;
}

json TakeStatusCountsJson(const TakeStatusCounts& counts) {
  return {{"unlabelled", counts.unlabelled},
          {"proposed", counts.proposed},
          {"confirmed", counts.confirmed},
          {"invalid", counts.invalid},
          {"total", counts.total()}};
}

json TakeListPageJson(const TakeListPage& page, size_t offset, size_t limit) {
  json takes = json::array();
  for (const TakeListRow& row : page.rows) takes.push_back(TakeListRowJson(row));
  json groups = json::array();
  for (const TakeGroup& g : page.groups) {
    groups.push_back({{"session", Nullable(g.session)},
                      {"performer", Nullable(g.performer)},
                      {"counts", TakeStatusCountsJson(g.counts)}});
  }
  return {{"total", page.total},
          {"offset", offset},
          {"limit", limit == 0 ? json() : json(limit)},
          {"takes", takes},
          {"counts", TakeStatusCountsJson(page.counts)},
          {"groups", groups}};
}

json ClipJson(const Clip& clip) {
  json out = {{"id", clip.id},
              {"ref", RecordRef("clip", clip.id)},
              {"take", RecordRef("take", clip.take_id)},
              {"first", clip.first},
              {"end", clip.end},
              {"frames", clip.frames()},
              {"symbol", clip.symbol},
              {"status", clip.status},
              {"confidence", NullableNumber(clip.confidence)},
              {"performer", Nullable(clip.Performer())},
              {"performer_from", clip.performer        ? json("clip")
                                 : clip.take_performer ? json("take")
                                                       : json()},
              {"tags", clip.tags},
              {"origin", Nullable(clip.origin)},
              {"track", TrackName(clip.annotator)},
              {"row_version", clip.row_version},
              {"created_at", clip.created_at},
              {"updated_at", clip.updated_at}};
  // An undecided label ("run/dash?", core/label_choice.h): the symbols it is undecided between.
  if (IsUndecidedLabel(clip.symbol)) out["candidates"] = LabelCandidates(clip.symbol);
  return out;
}

json EventJson(const Event& event) {
  return {{"id", event.id},
          {"ref", RecordRef("event", event.id)},
          {"take", RecordRef("take", event.take_id)},
          {"frame", event.frame},
          {"kind", event.kind},
          {"origin", Nullable(event.origin)},
          {"row_version", event.row_version}};
}

json RelationJson(const Relation& relation) {
  return {{"id", relation.id},
          {"ref", RecordRef("relation", relation.id)},
          {"kind", relation.kind},
          {"clip_a", RecordRef("clip", relation.clip_a)},
          {"clip_b", RecordRef("clip", relation.clip_b)},
          {"event_a", NullableRef("event", relation.event_a)},
          {"event_b", NullableRef("event", relation.event_b)},
          {"frame_a", NullableNumber(relation.frame_a)},
          {"frame_b", NullableNumber(relation.frame_b)},
          {"dt", relation.dt},
          {"rel_x", relation.rel_x},
          {"rel_z", relation.rel_z},
          {"rel_heading", relation.rel_heading},
          {"rel_heading_deg", relation.rel_heading * 180.0 / M_PI}};
}

}  // namespace mogra
