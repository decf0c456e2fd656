#include "fuzz/fuzz_targets.h"

#include <cstdio>
#include <cstdlib>

namespace mogra::fuzz {

std::span<const Target> Targets() {
  static constexpr Target kTargets[] = {
      {"bvh", Bvh},
      {"grammar", Grammar},
      {"diagram", Diagram},
      {"label_track", LabelTrack},
      {"weights", Weights},
      {"api", Api},
      {"take_file", TakeFile},
      {"gltf", Gltf},
      {"fbx", Fbx},
  };
  return kTargets;
}

void Check(bool condition, const char* what) {
  if (condition) return;
  std::fprintf(stderr, "fuzz check failed: %s\n", what);
  std::abort();
}

}  // namespace mogra::fuzz
