// Pushing overlapping players apart after post-processing (issue 13). The sampler keeps bodies
// apart on the clips' own poses; seam blending, the root-path correction and the settles move
// limbs by a few centimetres, which can make two bodies overlap again. Each pass measures every
// pair's deepest overlap at every frame (body_capsules.h) and moves both roots apart along the
// ground by half of it plus a margin. The push is spread over the neighbouring frames so that
// the root speed it adds stays under SeparationOptions::max_added_speed_mps: each frame takes the
// largest push within a half window w (so an overlapping frame is pushed in full), then a
// normalised raised cosine of the same half width smooths that, which bounds the change from one
// frame to the next by 2 × push / (w + 1); w is chosen from the player's largest push and the
// frame time. A few passes settle it.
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
  // The root speed one pass may add (m/s). Issue 13 allows post-processing 1 m/s in all; the
  // sampler leaves at most 0.8 m/s to the root-path correction (SamplerOptions), and the two
  // rarely meet at one frame. Slower is not better: a slower push is spread over more frames and
  // cancels slow motions there (at 0.2 m/s, Give and Go seed 1's shuffling D3 stood still for
  // 3.8 % of the scene, where issue 13 allows 2 %).
  float max_added_speed_mps = 0.5f;
  uint32_t min_half_window = 8;   // frames either side the push is spread over, at least...
  uint32_t max_half_window = 90;  // ... and at most (then the speed bound gives way)
  uint32_t passes = 4;
};

// Motions all on `skeleton`, one per player, the same length; `reports` (one per player)
// receive the displacement. Returns the deepest overlap left.
double SeparateBodies(const BodyModel& model, const Skeleton& skeleton,
                      std::vector<Motion>& motions, std::vector<PostProcessReport>& reports,
                      const SeparationOptions& options = {});

}  // namespace mogra
