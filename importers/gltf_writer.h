// glTF 2.0 writer: a built Skeleton + Motion as a binary .glb (or a text .gltf) with a skinned
// stand-in body.
//
// Layout of the written file (tests and the CLI rely on it):
//   nodes [0, joint_count)   one node per joint, node i = joint i, named as the joint, rest
//                            translation = Skeleton::offset, rest rotation identity;
//   node  joint_count        the skinned mesh node "body" (no transform);
//   node  joint_count + 1    the skeleton's root node, named GltfOptions::name, parent of
//                            joint 0 (no transform).
// The scene's roots are node joint_count + 1, then the mesh node: a skinned mesh node sits at
// the top level because glTF ignores its parents' transforms (the validator warns otherwise).
// One skin lists every joint node. The mesh is the skeleton's body (BuildBodyMesh,
// body/body_mesh.h: limbs, torso, neck and head as skinned tubes blended across joints, boxes for
// hands and feet; per-bone capsules for a skeleton without a body), one primitive per surface
// (materials "skin", "jersey", "shorts", "shoes", only those shown) sharing one set of vertex
// accessors. The inverse bind matrices undo each joint's global transform in the body's bind
// pose: the rest pose when it stands upright (pure translations then), else a standing frame of
// the motion (Bandai Namco's rest pose lays every bone along +X).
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

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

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

// Whether `path` names a text .gltf (its extension is .gltf, any case) rather than a .glb.
bool IsGltfTextPath(const std::string& path);

// WriteGlb, then an atomic write to `path` (temp file, fsync, rename). A path ending in .gltf
// gets the same model as a text .gltf instead: JSON with the buffer embedded as a base64 data
// URI (one self-contained file, a third larger than the .glb).
Status WriteGltfFile(const std::string& path, const Skeleton& skeleton, const Motion& motion,
                     const GltfOptions& options = {});

// ---- Scenes: several characters and props in one file (issue 6, scene.glb) -------------------
//
// Layout: for each character in order, its joint nodes (named "<name>:<joint>"), its skinned
// body mesh node ("<name>:body", a scene root) and its root node (named <name>, parent of its first
// joint, a scene root, carrying the character's extras); then one node per prop (named as the
// prop, a scene root, an unskinned UV-sphere mesh "<name>:sphere" with the orange "prop"
// material, rest translation = positions[0], carrying the prop's extras). Materials: the body
// surfaces the characters show, in order of first use: "skin" and "shoes" shared by all of them,
// "jersey" and "shorts" shared by the characters without a kit, "<name>:jersey" and
// "<name>:shorts" for each character with one (GltfCharacter::kit); then "prop" (when there are
// props). Skin i and mesh i belong to
// character i; the prop meshes follow.
//
// One animation named GltfSceneOptions::name; every channel shares one time accessor of F keys,
// F = the longest of the character motions and prop tracks, at f × frame_time seconds. Shorter
// motions and tracks hold their last frame until F (so every viewer agrees on the pose after
// a character's end), unless options.hold_shorter is false, which refuses them. Characters
// get the channels WriteGlb writes; props a translation channel.
// A character whose motion has no frames keeps its rest pose (no channels). The scene (named
// options.name) carries options.extras_json.
//
// Extras: JSON texts that must hold one object each (empty text = no extras); glTF has no
// standard event channel, so symbols and events travel there.
struct GltfKit {  // a character's own colours, linear RGB in [0, 1] (glTF's baseColorFactor)
  glm::vec3 jersey{0.72f}, shorts{0.22f};
};

struct GltfCharacter {
  std::string name;                    // root-node name and prefix of its other nodes, e.g. "A1"
  const Skeleton* skeleton = nullptr;  // metres
  const Motion* motion = nullptr;      // its frame_time must equal the scene's (when > 1 frame)
  std::string extras_json;             // JSON object stored as the root node's extras; may be empty
  std::optional<GltfKit> kit;          // none: the shared stand-in jersey and shorts
};

struct GltfProp {  // e.g. the ball: a sphere mesh node with a translation track
  std::string name;
  float radius = 0.12f;              // metres
  std::vector<glm::vec3> positions;  // one per frame, metres, the scene's frame_time
  std::string extras_json;
};

struct GltfSceneOptions {
  std::string name = "scene";  // scene and animation name
  std::string extras_json;     // JSON object stored as the scene's extras; may be empty
  // false: every motion and prop track must have F frames (kInvalidInput otherwise), so that no
  // held last pose is written (a synthesised scene has every player act to its end).
  bool hold_shorter = true;
};

// The .glb bytes. kInvalidInput for: no characters and no props, frame_time not positive and
// finite, a null skeleton or motion, a motion that does not match its skeleton (or has another
// frame time), an empty or non-finite prop track, a radius not positive, extras that are not a
// JSON object. kUnsupported as WriteGlb.
Result<std::vector<unsigned char>> WriteSceneGlb(std::span<const GltfCharacter> characters,
                                                 std::span<const GltfProp> props, double frame_time,
                                                 const GltfSceneOptions& options = {});

// WriteSceneGlb, then an atomic write to `path`.
Status WriteSceneGltfFile(const std::string& path, std::span<const GltfCharacter> characters,
                          std::span<const GltfProp> props, double frame_time,
                          const GltfSceneOptions& options = {});

}  // namespace mogra
