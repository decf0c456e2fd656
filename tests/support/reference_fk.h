// An independent forward-kinematics reference for tests: double precision, 4×4 matrices built
// from explicit per-axis rotation matrices, working on RawBvh (file units) and knowing nothing of
// the library's quaternion code. Tests compare the library's FK against it.
#pragma once

#include <array>
#include <vector>

#include "importers/bvh_reader.h"

namespace mogra::test {

using Mat4 = std::array<double, 16>;  // row-major

// Global positions (file units × scale) of skeleton `root` of `bvh` at `frame`, one per joint.
std::vector<std::array<double, 3>> ReferencePositions(const RawBvh& bvh, size_t root,
                                                      uint32_t frame, double scale = 1.0);

}  // namespace mogra::test
