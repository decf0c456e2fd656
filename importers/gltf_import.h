// glTF 2.0 import (.glb and .gltf) through tinygltf: skins and their animations → Takes.
//
//   - Every skin is a skeleton: its joints (skin.joints), in parents-first order, each joint's
//     parent the nearest ancestor node that is a joint of the same skin. Joints with no joint
//     above them hang from their lowest common ancestor node, which becomes the root joint
//     (named as that node); the transforms of every node above the root, and of non-joint nodes
//     between two joints, are folded in, so that global joint positions are the file's.
//   - Every animation with a channel on a skin's joint (or on a node above its root) is a take
//     of that skin, named after the animation ("<animation>#<skin>" when the file has several
//     skins; the file stem, or "<stem>#<index>", for an animation without a name). A skin that
//     no animation drives is one take of one frame, its rest pose, named after the skin.
//   - Channels: translation, rotation and scale, STEP, LINEAR and CUBICSPLINE (evaluated, not
//     reduced to its keys), sampled at the take's frame rate (importers/node_animation.h:
//     --fps, else the file's own key rate when its keys are evenly spaced, else 30 fps) from the
//     animation's first key to its last. "weights" (morph targets) are ignored.
//   - Scale: mogra stores no scale, so a uniform scale is folded into the translations below it;
//     a non-uniform one is replaced by its mean with a warning.
//   - Units are metres (glTF's), Y up; --scale (metres_per_unit) overrides that.
//
// Every error names the file and a JSON pointer to what is wrong ("walk.glb:/animations/2/
// channels/0: sampler 7 does not exist"). Images are never decoded, external files (buffers of
// a .gltf) are read only from the .gltf's folder, and every accessor is bounds-checked here.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/take.h"

namespace mogra {

struct GltfImportOptions {
  std::optional<double> fps;              // resampling rate; see above when absent
  std::optional<double> metres_per_unit;  // --scale; glTF's metres when absent
  bool read_external_files = true;        // false: a .gltf may only embed its buffers (fuzzing)
};

// `bytes` are the file's contents; `path` names it in messages and locates external buffers.
// The takes' warnings say what was approximated (a non-uniform scale, a renamed joint).
Result<std::vector<Take>> ImportGltf(std::span<const unsigned char> bytes, const std::string& path,
                                     const GltfImportOptions& options = {});

// Whether `bytes` start like a binary glTF ("glTF" magic).
bool LooksLikeGlb(std::span<const unsigned char> bytes);

}  // namespace mogra
