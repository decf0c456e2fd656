// A T-pose humanoid in metres whose joints carry a dialect's names, for the body tests.
#pragma once

#include "body/dialects.h"
#include "core/skeleton.h"

namespace mogra::test {

// Pelvis (the root, 6 channels) at 0.95 m, the trunk up to the head, arms along ±X and legs
// down, left at +X, facing +Z; every joint has 3 rotation channels, leaves an end site. Parts the
// dialect does not name are left out (their children hang from the nearest named ancestor, the
// offsets summed), so each dialect's humanoid has exactly the dialect's joints. `scale` sizes it
// (0.7: a child).
Skeleton Humanoid(const JointDialect& dialect, double scale = 1.0);

}  // namespace mogra::test
