// glTF import (.glb and .gltf) on arbitrary bytes.
#include <string>

#include "fuzz/fuzz_targets.h"
#include "importers/bvh_reader.h"
#include "importers/bvh_writer.h"
#include "importers/gltf_import.h"
#include "importers/gltf_writer.h"

namespace mogra::fuzz {

// What every imported take must satisfy, whatever its format: a consistent motion, a BVH that
// reads back with the same shape.
void CheckImportedTake(const Take& take) {
  Check(take.motion.frame_count() > 0, "an imported take has frames");
  Check(take.motion.channel_count() == take.skeleton.channel_count(),
        "an imported take's motion matches its skeleton");
  Check(take.motion.frame_time() > 0.0, "an imported take has a positive frame time");
  const std::string written = WriteBvh(take.skeleton, take.motion);
  auto again = ParseBvh(written, "written.bvh");
  Check(again.ok(), "an imported take written as BVH reads back");
  Check(again->frame_count == take.motion.frame_count(), "written frames read back");
  Check(again->channel_count == take.skeleton.channel_count(), "written channels read back");
}

int Gltf(const uint8_t* data, size_t size) {
  GltfImportOptions options;
  options.read_external_files = false;  // a fuzz input names no file to read
  auto takes =
      ImportGltf({data, size}, LooksLikeGlb({data, size}) ? "fuzz.glb" : "fuzz.gltf", options);
  if (!takes.ok()) return 0;
  Check(!takes->empty(), "an imported glTF has a take");
  for (const Take& take : *takes) CheckImportedTake(take);
  return 0;
}

}  // namespace mogra::fuzz
