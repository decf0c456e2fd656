// Issue 21, point 5: the sampler's inner loop on a library N times the curated one.
//
// ScaleResources copies every clip of the clip library N times (copy c of clip id X gets id
// X + c · kCopyStride and plays the same poses) and builds the transition index over every
// indexed clip's copies, each copy's boundary features jittered (bench/jittered_boundaries.h, as
// mogra_bench_transitions' SYNTHETIC rows), so that the index's queries and the
// sampler's candidate lists grow as a studio library's would. Only for the bench: the copies are
// not real captures.
#pragma once

#include <cstdint>

#include "core/result.h"
#include "synth/synthesis.h"

namespace mogra::bench {

inline constexpr int64_t kCopyStride = int64_t{1} << 40;

Result<SynthesisResources> ScaleResources(const SynthesisResources& base, uint32_t copies,
                                          uint32_t seed);

}  // namespace mogra::bench
