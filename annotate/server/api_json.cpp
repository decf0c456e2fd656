#include "annotate/server/api_json.h"

namespace mogra::annotate_http {

static json Nullable(const std::optional<std::string>& value) {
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
          {"origin", Nullable(e.origin)},
          {"row_version", e.row_version}};
}

json RelationJson(const Relation& r) {
  return {{"id", r.id},
          {"kind", r.kind},
          {"clip_a", r.clip_a},
          {"clip_b", r.clip_b},
          {"event_a", r.event_a ? json(*r.event_a) : json()},
          {"event_b", r.event_b ? json(*r.event_b) : json()},
          {"frame_a", r.frame_a ? json(*r.frame_a) : json()},
          {"frame_b", r.frame_b ? json(*r.frame_b) : json()},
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

}  // namespace mogra::annotate_http
