// FBX import (assimp, then mogra's conversion) on arbitrary bytes.
#include "fuzz/fuzz_targets.h"
#include "importers/fbx_import.h"

namespace mogra::fuzz {

int Fbx(const uint8_t* data, size_t size) {
  auto takes = ImportFbx({data, size}, "fuzz.fbx");
  if (!takes.ok()) return 0;
  Check(!takes->empty(), "an imported FBX has a take");
  for (const Take& take : *takes) CheckImportedTake(take);
  return 0;
}

}  // namespace mogra::fuzz
