// The relative pose of an interacting partner, for reciprocal relations (pass→catch,
// shoot→block, screen→push): where clip B's performer stands and faces in clip A's root frame at
// A's event, and the time between the two events. The paper places a catcher relative to a
// passer with it, and a shooter relative to the rim.
//
// Frames of two takes of one session are on one clock: take-relative seconds. The root frame is
// the pelvis on the ground plane, facing forward (FacingDirection): +z forward, +x to the left.
#pragma once

#include <cstdint>

#include "core/result.h"
#include "core/take.h"

namespace mogra {

struct PartnerPose {
  double dt = 0.0;       // t(B's event) - t(A's event), seconds
  double x = 0.0;        // B's pelvis, metres to A's left
  double z = 0.0;        // B's pelvis, metres ahead of A
  double heading = 0.0;  // B's facing relative to A's, radians, positive towards A's left
};

// A's event at `frame_a` of take `a`, B's at `frame_b` of take `b` (take frames). B's pose is
// taken at A's event time.
Result<PartnerPose> ComputePartnerPose(const Take& a, uint32_t frame_a, const Take& b,
                                       uint32_t frame_b);

}  // namespace mogra
