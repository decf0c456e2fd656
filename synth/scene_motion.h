// From a sampled scene to animation: each character's clips spliced into one Motion on the
// character skeleton, seams blended, then post-processed (paper §5 "post-processing").
//
// Splicing: every frame of clip k gets the planar rigid transform G_k of its placement (the root
// joint's translation and rotation are transformed; the other joints are untouched).
// Seam blending (inertialization-style offset decay): at the seam into clip k, the difference
// between where the previous clip's pose was going (its last frame) and clip k's first pose is
// added to clip k's first `blend_frames` frames, decaying smoothly to zero, per joint rotation
// and for the root height. Timing is unchanged, so events stay where the sampler put them.
//
// Root-path correction: the residual between each positional constraint's target and the
// spliced root at its frame is spread over the motion as a displacement field d(t) on the ground
// plane: the natural cubic spline through the residuals at the constraint frames (the minimiser
// of Σ|d''|² that hits every constraint exactly), held constant before the first and after the
// last. Applied to the root joint's translation, so the whole body follows.
//
// Foot locking: during each foot contact (body/contacts.h on the final motion) the ankle is
// pinned at its mean ground position over the contact, and the leg's hip-knee-ankle chain is
// solved by analytic two-bone IK. Sliding (cm of ankle travel per contact frame) is measured
// before and after.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec2.hpp>

#include "core/motion.h"
#include "core/result.h"
#include "synth/clip_library.h"
#include "synth/clip_tracks.h"
#include "synth/scene.h"

namespace mogra {

struct SpliceOptions {
  uint32_t blend_frames = 6;
};

// Character `c`'s spliced motion (state.total_frames frames). Allocates the result only.
Motion SpliceCharacter(const ClipLibrary& library, const CharacterState& state,
                       const SpliceOptions& options = {});

// Decays the pose difference between frames seam − 1 and seam over the `frames` frames from
// seam (joint rotations and root height); `offsets` is scratch.
void BlendSeam(const Skeleton& skeleton, uint32_t seam, uint32_t frames,
               std::vector<glm::quat>& offsets, Motion& motion);

// The clip a player settles into after its last action: the library's longest idle clip, or -1
// when it has none.
int32_t SettleClip(const ClipLibrary& library, const Grammar& grammar);

// Extends `motion` by `frames` frames of `clip` (SettleClip), placed where the motion ends
// (`position`, the pelvis on the ground, and `heading`), played forward and back as long as
// needed, its seam blended over twice a clip seam's frames: a player whom the grammar gives no
// further action (a shooter after the shot), or who ends within the 2-frame tolerance, stands
// on instead of freezing.
void AppendSettle(const ClipLibrary& library, const ClipTracks& tracks, uint32_t clip,
                  glm::vec2 position, float heading, uint32_t frames, Motion& motion,
                  const SpliceOptions& options = {});

struct RootTarget {
  uint32_t frame = 0;
  glm::vec2 position{0.0f};  // where the pelvis (on the ground) must be at that frame
};

// The targets of character `c`: its positional constraints at the frames the scene placed them.
std::vector<RootTarget> RootTargets(const SynthesisProblem& problem,
                                    const SceneEvaluator& evaluator, const ClipLibrary& library,
                                    const Scene& scene, uint32_t c);

struct PostProcessReport {
  double max_target_error_before_m = 0, max_target_error_after_m = 0;
  double sliding_before_cm = 0, sliding_after_cm = 0;  // per contact frame, both feet
  uint32_t contact_frames = 0;
  // The root displacement post-processing added at each frame (root-path correction, bodies
  // pushed apart), and the largest speed it adds at any frame, m/s.
  std::vector<glm::vec2> added;
  double max_added_speed_mps = 0;
};

// Ankle travel on the ground during the foot contacts that body/contacts.h finds in
// `motion`, cm per contact frame over both feet (`contact_frames` receives their number). Fails
// (kUnsupported) when the skeleton has no legs.
Result<double> FootSliding(const Skeleton& skeleton, const Motion& motion,
                           uint32_t* contact_frames = nullptr);

// Corrects the root path to hit `targets` exactly and locks the feet during contacts:
// CorrectRootPath then LockFeet. Fails (kUnsupported) when the skeleton has no legs.
Result<PostProcessReport> PostProcess(const Skeleton& skeleton, Motion& motion,
                                      const std::vector<RootTarget>& targets,
                                      bool lock_feet = true);
// The root path through `targets` (the spline below); fills the target errors and `added`.
Result<PostProcessReport> CorrectRootPath(const Skeleton& skeleton, Motion& motion,
                                          const std::vector<RootTarget>& targets);
// Pins the feet during their contacts (with `lock_feet`; without, only measures the sliding).
Status LockFeet(const Skeleton& skeleton, Motion& motion, bool lock_feet,
                PostProcessReport& report);
// Adds d[f] to the root's ground position at every frame, recording it in report.added and
// updating report.max_added_speed_mps.
void AddRootDisplacement(const Skeleton& skeleton, std::span<const glm::vec2> d, Motion& motion,
                         PostProcessReport& report);

// The displacement field of the root correction (exposed for tests): d at every frame.
std::vector<glm::vec2> SplineDisplacement(
    uint32_t frames, const std::vector<std::pair<uint32_t, glm::vec2>>& residuals);

}  // namespace mogra
