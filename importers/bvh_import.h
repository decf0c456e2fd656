// RawBvh → Takes: one Take per ROOT, with units detected (or forced) and positions in metres.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"
#include "core/take.h"
#include "importers/bvh_reader.h"

namespace mogra {

struct BvhImportOptions {
  std::optional<double> metres_per_unit;  // forces the unit (--scale); detection otherwise
};
// Each Take gets the RawBvh's warnings (lenient reading) in Take::warnings.

// `stem` names the takes: "walk" for a single root, "walk#Performer2" for the second ROOT.
Result<std::vector<Take>> BuildTakes(const RawBvh& raw, std::string_view stem,
                                     const BvhImportOptions& options = {});
// The same, taking the frame values from `raw` instead of copying them (raw.values is left empty).
Result<std::vector<Take>> BuildTakes(RawBvh&& raw, std::string_view stem,
                                     const BvhImportOptions& options = {});

}  // namespace mogra
