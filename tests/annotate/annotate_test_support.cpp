#include "tests/annotate/annotate_test_support.h"

#include <utility>

#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "tests/support/test_support.h"

namespace mogra::test {

Result<Take> LoadTake(const std::filesystem::path& path) {
  auto raw = ReadBvhFile(path.string());
  if (!raw.ok()) return raw.error();
  auto takes = BuildTakes(std::move(*raw), path.stem().string());
  if (!takes.ok()) return takes.error();
  if (takes->empty()) return MakeError(ErrorCode::kInvalidInput, path.string() + ": no take");
  return std::move(takes->front());
}

std::filesystem::path SamplePath(const std::string& relative) {
  return SamplesDir() / relative;
}

}  // namespace mogra::test
