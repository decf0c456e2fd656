// SYNTHETIC boundaries for the benches (issue 21): a set's clips `copies` times, copy 0 as it is
// and every other copy's start and end features jittered by Gaussian noise of 5% of each
// dimension's spread (the larger of its standard deviation over starts and over ends), from a
// fixed seed. mogra_bench_transitions and mogra_bench_synth --library-scale both use it, so their
// libraries grow the same way. Not real captures.
#pragma once

#include <cstdint>
#include <functional>

#include "synth/transition_index.h"

namespace mogra::bench {

// `id(copy, clip)` gives the clip id of `clip`'s copy number `copy` (0 … copies − 1); the ids
// must be distinct. Symbols, feature options and the catalog revision are kept.
BoundarySet JitteredBoundaries(const BoundarySet& base, uint32_t copies, uint32_t seed,
                               const std::function<int64_t(uint32_t, const BoundaryClip&)>& id);

}  // namespace mogra::bench
