// FBX import through assimp (Debian's libassimp, 5.2): bones and animation stacks → Takes.
//
//   - The skeleton is the bone hierarchy: every node an animation stack moves or a mesh binds as
//     a bone, and the skeleton nodes (not null, no mesh) below those, joined at their lowest
//     common ancestor, in depth-first order. assimp keeps FBX's
//     pivots, pre- and post-rotations and offsets as helper nodes ("Hips_$AssimpFbx$_PreRotation",
//     …, AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS); they are folded into the bones' local transforms
//     (importers/node_animation.h NodeSkeleton), so global joint positions are the file's.
//   - Units: the file's UnitScaleFactor (centimetres per unit) turns lengths into metres; its
//     axis system (UpAxis, FrontAxis, CoordAxis and their signs) is turned into mogra's Y up.
//   - Each animation stack is a take, sampled as glTF channels are (node_animation.h: --fps,
//     else the file's own key rate, else 30 fps), named after the file ("<stem>#<stack>" when the
//     file has several stacks). A file without a stack is one take of its rest pose.
//   - Refused, with the feature named, rather than imported with a wrong pose (docs/import.md):
//     a non-uniform scale in the bone chain (mogra stores no scale, and assimp composes it
//     without FBX's inherit types); an inherit type other than RSrs (InheritType 1) under a
//     scaled parent (assimp ignores it); a geometric transform above a bone (assimp passes it to
//     the children, FBX does not); a stack or mesh naming a bone that is not in the file, or a
//     name two nodes share; a left-handed axis system.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/take.h"

struct aiScene;

namespace mogra {

struct FbxImportOptions {
  std::optional<double> fps;              // resampling rate; see above when absent
  std::optional<double> metres_per_unit;  // --scale: replaces the file's UnitScaleFactor
};

// `bytes` are the file's contents (binary or ASCII FBX); `path` names it in messages.
Result<std::vector<Take>> ImportFbx(std::span<const unsigned char> bytes, const std::string& path,
                                    const FbxImportOptions& options = {});

// The conversion of a scene assimp has read, on its own (the refusal tests build scenes).
Result<std::vector<Take>> TakesFromAssimpScene(const aiScene& scene, const std::string& path,
                                               const FbxImportOptions& options = {});

}  // namespace mogra
