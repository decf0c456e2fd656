#include "db/records_json.h"

#include <cstdio>
#include <cstdlib>

namespace mogra {
namespace {

using nlohmann::json;

template <class T>
json Nullable(const std::optional<T>& value) {
  return value ? json(*value) : json();
}

}  // namespace

double RoundedFps(double frame_time) {
  if (!(frame_time > 0)) return 0.0;
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", 1.0 / frame_time);
  return std::strtod(text, nullptr);
}

json TakeJson(const TakeRecord& take) {
  return {{"id", take.id},
          {"ref", "take:" + std::to_string(take.id)},
          {"name", take.name},
          {"source_path", take.source_path},
          {"source_root", take.source_root},
          {"sha256", take.sha256},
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
          {"data_sha256", take.data_sha256},
          {"exr_bytes", take.exr_bytes},
          {"imported_at", take.imported_at}};
}

json ClipJson(const Clip& clip) {
  return {{"id", clip.id},
          {"ref", "clip:" + std::to_string(clip.id)},
          {"take", clip.take_id},
          {"first", clip.first},
          {"end", clip.end},
          {"frames", clip.frames()},
          {"symbol", clip.symbol},
          {"status", clip.status},
          {"confidence", Nullable(clip.confidence)},
          {"performer", Nullable(clip.Performer())},
          {"performer_from", clip.performer ? json("clip") : clip.take_performer ? json("take") : json()},
          {"tags", clip.tags},
          {"origin", Nullable(clip.origin)},
          {"row_version", clip.row_version},
          {"created_at", clip.created_at},
          {"updated_at", clip.updated_at}};
}

json EventJson(const Event& event) {
  return {{"id", event.id},
          {"ref", "event:" + std::to_string(event.id)},
          {"take", event.take_id},
          {"frame", event.frame},
          {"kind", event.kind},
          {"origin", Nullable(event.origin)},
          {"row_version", event.row_version}};
}

json RelationJson(const Relation& relation) {
  return {{"id", relation.id},
          {"ref", "relation:" + std::to_string(relation.id)},
          {"kind", relation.kind},
          {"clip_a", relation.clip_a},
          {"clip_b", relation.clip_b},
          {"event_a", Nullable(relation.event_a)},
          {"event_b", Nullable(relation.event_b)},
          {"frame_a", Nullable(relation.frame_a)},
          {"frame_b", Nullable(relation.frame_b)},
          {"dt", relation.dt},
          {"rel_x", relation.rel_x},
          {"rel_z", relation.rel_z},
          {"rel_heading", relation.rel_heading}};
}

}  // namespace mogra
