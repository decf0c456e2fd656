// The lossy mode of the take store (`mogra import --precision`): quantization steps per channel
// that keep every joint within an FK error bound, and the measure of that error.
//
// Bound: the largest distance, over every joint and frame, between the joint's global position
// from the stored channels and from the original ones (metres, forward kinematics in double,
// core/fk.h). The steps come from a worst case: a rotation error of e radians at joint j moves a
// descendant by at most e × (path length from j to it); three Euler angles each rounded by at
// most step / 2; a position rounded by step / 2 per axis; and the errors of the joints along one
// chain add up, so each channel-bearing joint of the deepest chain gets an equal share of the
// bound. That worst case is far from what real motion reaches, so the importer tries coarser
// multiples first and keeps the coarsest whose *measured* error, on the stored file read back,
// is within the bound (db/import.cpp); if none is, the take is stored losslessly.
#pragma once

#include <vector>

#include "core/motion.h"
#include "core/result.h"
#include "core/skeleton.h"

namespace mogra {

// The default bound of `--precision lossy`: 0.1 mm.
inline constexpr double kDefaultPrecisionMetres = 1e-4;
// The multiples of the worst-case steps the importer tries, coarsest first.
inline constexpr double kPrecisionStepFactors[] = {8.0, 4.0, 2.0, 1.0};

// One step per column of `skeleton` (degrees for rotations, metres for positions) guaranteeing
// `bound` metres by the worst case above, times `factor`. `bound` > 0.
std::vector<double> PrecisionSteps(const Skeleton& skeleton, double bound, double factor = 1.0);

// The largest FK position error (metres) over every joint and frame between two motions of
// `skeleton` with the same frame count.
double MaxFkError(const Skeleton& skeleton, const Motion& reference, const Motion& stored);

// "lossless" → 0; "lossy" → kDefaultPrecisionMetres; a length "0.1mm", "0.05cm", "1e-4m",
// "0.0001" (metres) → that many metres. Errors name what was expected.
Result<double> ParsePrecision(const std::string& text);

}  // namespace mogra
