// Length units of capture files and their detection.
//
// The database stores metres. A BVH file does not say its unit, so the importer measures the
// skeleton: the length of a leg chain (hip to toe tip, averaged over the take) is close to one
// metre for any adult, and the known units are far enough apart (m, ft, in, cm, mm, and the CMU
// ASF unit of 1/0.45 inch ≈ 5.64 cm) that the nearest plausible one is unambiguous. The CMU
// conversions are recognised by their joint names first, since their unit is only a factor of
// 2.2 from the inch.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/motion.h"
#include "core/skeleton.h"

namespace mogra {

struct LengthUnit {
  std::string_view name;
  double metres;  // metres per unit
};

inline constexpr LengthUnit kLengthUnits[] = {
    {"m", 1.0},     {"cm", 0.01},   {"mm", 0.001},
    {"in", 0.0254}, {"ft", 0.3048}, {"cmu", 0.0254 / 0.45},  // CMU ASF "length 0.45" with inches
};

// "cm", "cmu", … or a positive number of metres per unit ("0.01").
std::optional<double> ParseLengthUnit(std::string_view text);
// The unit's name when `metres_per_unit` is one of kLengthUnits, else "custom".
std::string_view LengthUnitName(double metres_per_unit);

struct UnitDetection {
  double metres_per_unit = 1.0;
  std::string unit;         // "cm", "cmu", "custom", …
  std::string method;       // how it was decided, for the catalog and for people
  double leg_length = 0.0;  // leg chain length in file units (0 when not measured)
};

// Leg chain length in the skeleton's own units: from the pelvis branch to the lowest leaf
// (mean over up to 32 evenly spaced frames). Returns 0 when there is no leg: no leaf below a
// branch (a single chain, say), fewer than two joints between them (a thigh and a shin) unless
// one is named like a leg joint, or a leaf that does not hang below the branch by a quarter of
// the chain's length.
double MeasureLegChain(const Skeleton& skeleton, const Motion& motion);

// `skeleton` and `motion` in file units (built with metres_per_unit = 1).
UnitDetection DetectUnit(const Skeleton& skeleton, const Motion& motion);

}  // namespace mogra
