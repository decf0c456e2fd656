// BVH reader and take builder on arbitrary bytes.
#include <string_view>

#include "fuzz/fuzz_targets.h"
#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "importers/bvh_writer.h"

namespace mogra::fuzz {

int Bvh(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto strict = ParseBvh(text, "fuzz.bvh");
  auto lenient = ParseBvh(text, "fuzz.bvh", BvhReadOptions{.lenient = true});
  if (strict.ok()) {
    // Lenient reading only ever adds acceptances.
    Check(lenient.ok(), "a strict BVH reads leniently");
    Check(lenient->warnings.empty(), "a strict BVH gives no lenient warnings");
    Check(lenient->values == strict->values, "lenient reading of a strict BVH keeps its values");
  }
  if (!lenient.ok()) return 0;
  Check(
      lenient->values.size() == static_cast<size_t>(lenient->frame_count) * lenient->channel_count,
      "frames × channels values");
  auto takes = BuildTakes(std::move(lenient.value()), "fuzz");
  if (!takes.ok()) return 0;
  for (const Take& take : *takes) {
    // What mogra writes, mogra reads back strictly, with the same shape.
    const std::string written = WriteBvh(take.skeleton, take.motion, take.units.metres_per_unit);
    auto again = ParseBvh(written, "written.bvh");
    Check(again.ok(), "a written BVH reads back");
    Check(again->frame_count == take.motion.frame_count(), "written frames read back");
    Check(again->channel_count == take.skeleton.channel_count(), "written channels read back");
  }
  return 0;
}

}  // namespace mogra::fuzz
