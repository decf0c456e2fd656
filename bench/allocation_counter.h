// Counts every global operator new in the executable that links allocation_counter.cpp (it
// replaces the global allocation functions), so that a benchmark can report the allocations of
// a phase: read AllocationCount() before and after. Relaxed atomic increments; thread-safe.
#pragma once

#include <cstdint>

namespace mogra::bench {

uint64_t AllocationCount();

}  // namespace mogra::bench
