// glTF 2.0 writer: a built Skeleton + Motion as a binary .glb with a skinned stand-in mesh.
//
// Layout of the written file (tests and the CLI rely on it):
//   nodes [0, joint_count)   one node per joint, node i = joint i, named as the joint, rest
//                            translation = Skeleton::offset, rest rotation identity;
//   node  joint_count        the skinned mesh node (no transform);
//   node  joint_count + 1    the skeleton's root node, named GltfOptions::name, parent of
//                            joint 0 (no transform).
// The scene's roots are node joint_count + 1, then the mesh node: a skinned mesh node sits at
// the top level because glTF ignores its parents' transforms (the validator warns otherwise).
// One skin lists every joint node; its inverse bind matrices undo the rest pose (offsets only,
// no rotation). The mesh is one tapered box per bone (parent → child, and joint → end site),
// rigidly skinned to the bone's parent joint, so any viewer shows a moving stick figure. A
// skeleton without bones gets one small box at the root instead.
//
// One animation, named GltfOptions::name, with LINEAR samplers sharing a time accessor
// (frame f at f × frame_time seconds): a rotation channel per joint and a translation channel per
// joint with position channels. Local transforms come from mogra::LocalRotation and
// mogra::LocalTranslation, so glTF and FK agree by construction. A motion without frames has no
// animation.
//
// Units: metres, Y up, seconds — glTF's own conventions, so no conversion happens here.
// Nothing recurses over the hierarchy; a 10,000-joint chain is fine.
#pragma once

#include <string>
#include <vector>

#include "core/motion.h"
#include "core/result.h"
#include "core/skeleton.h"

namespace mogra {

struct GltfOptions {
  std::string name = "take";  // animation and scene-root node name (usually the take's name)
};

// The .glb bytes. Fails with kInvalidInput when the motion does not match the skeleton, and with
// kUnsupported when frame times cannot be told apart in 32-bit floats.
Result<std::vector<unsigned char>> WriteGlb(const Skeleton& skeleton, const Motion& motion,
                                            const GltfOptions& options = {});

// WriteGlb, then an atomic write to `path` (temp file, fsync, rename).
Status WriteGltfFile(const std::string& path, const Skeleton& skeleton, const Motion& motion,
                     const GltfOptions& options = {});

}  // namespace mogra
