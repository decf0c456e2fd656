// Relating two clips: the one rule behind `mogra relate`, label tracks and the annotator.
//
// A relation of `kind` goes from clip A (the passer, shooter, screener) to clip B (the partner).
// Each side is measured at a frame: the one given, else the clip's first event that is not a foot
// contact or lift (release, catch, impact, …: contacts come first in most clips and are not what
// a pass is timed by), else the clip's first frame. At those frames dt = t(B) − t(A) and B's
// pose in A's root frame are computed from the motion (annotate/partner_pose.h) and stored.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/result.h"
#include "db/clips.h"

namespace mogra {

struct RelateRequest {
  int64_t clip_a = 0, clip_b = 0;
  std::string kind;
  std::optional<uint32_t> frame_a,
      frame_b;  // take frames inside each clip; nullopt: the rule above
};

// Measures and stores the relation (one batch). The errors of ClipStore::AddRelation (a clip
// related to itself, a duplicate, …), "frame N is outside clip:ID [first, end)" for a given frame
// that is not in its clip, and the motion's (no legs found, …).
Result<Relation> RelateClips(ClipStore& store, const RelateRequest& request);

}  // namespace mogra
