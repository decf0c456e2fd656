#include "db/relate.h"

#include "annotate/partner_pose.h"

namespace mogra {

Result<Relation> RelateClips(ClipStore& store, const RelateRequest& request) {
  if (request.clip_a == request.clip_b) {
    Relation self;  // AddRelation words the refusal; nothing is loaded first
    self.kind = request.kind;
    self.clip_a = request.clip_a;
    self.clip_b = request.clip_b;
    return store.AddRelation(self);
  }
  auto a = store.Get(request.clip_a);
  if (!a) return a.error();
  auto b = store.Get(request.clip_b);
  if (!b) return b.error();
  MOGRA_TRY(CheckRelationTakes(store.library(), *a, *b));
  auto anchor_a = RelationEventFrame(store, *a, request.frame_a ? int64_t{*request.frame_a} : -1);
  if (!anchor_a) return anchor_a.error();
  auto anchor_b = RelationEventFrame(store, *b, request.frame_b ? int64_t{*request.frame_b} : -1);
  if (!anchor_b) return anchor_b.error();
  auto take_a = store.library().LoadTake(a->take_id);
  if (!take_a) return take_a.error();
  auto take_b = store.library().LoadTake(b->take_id);
  if (!take_b) return take_b.error();
  auto pose = ComputePartnerPose(*take_a, anchor_a->first, *take_b, anchor_b->first);
  if (!pose) return pose.error();
  Relation relation;
  relation.kind = request.kind;
  relation.clip_a = a->id;
  relation.clip_b = b->id;
  relation.event_a = anchor_a->second;
  relation.event_b = anchor_b->second;
  relation.frame_a = anchor_a->first;
  relation.frame_b = anchor_b->first;
  relation.dt = pose->dt;
  relation.rel_x = pose->x;
  relation.rel_z = pose->z;
  relation.rel_heading = pose->heading;
  return store.AddRelation(relation);
}

}  // namespace mogra
