// Pushing overlapping players apart after post-processing (issue 13). The sampler keeps bodies
// apart on the clips' own poses; seam blending, the root-path correction and the settles move
// limbs by a few centimetres, which can make two bodies overlap again. Each pass measures every
// pair's deepest overlap at every frame (body_capsules.h) and moves both roots apart along the
// ground by half of it plus a margin, spread over the neighbouring frames by a smooth window so
// that the added speed stays small; a few passes settle it.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/motion.h"
#include "core/skeleton.h"
#include "synth/body_capsules.h"
#include "synth/scene_motion.h"

namespace mogra {

struct SeparationOptions {
  float tolerance_m = 0.01f;  // overlaps up to this are left alone
  float margin_m = 0.01f;     // pushed this much farther than the overlap
  uint32_t half_window = 8;   // frames either side the push is spread over
  uint32_t passes = 4;
};

// Motions all on `skeleton`, one per player, the same length; `reports` (one per player)
// receive the displacement. Returns the deepest overlap left.
double SeparateBodies(const BodyModel& model, const Skeleton& skeleton,
                      std::vector<Motion>& motions, std::vector<PostProcessReport>& reports,
                      const SeparationOptions& options = {});

}  // namespace mogra
