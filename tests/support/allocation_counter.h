// Counts every global operator new in an executable built with allocation_counter.cpp (it
// replaces the global allocation functions), so that a test or a benchmark can count the
// allocations of a phase: read AllocationCount() before and after. Relaxed atomic increments;
// thread-safe. Compile the .cpp into the executable itself (not a shared library of tests):
// the replacement must be the only one in the program.
#pragma once

#include <cstdint>

namespace mogra::test {

uint64_t AllocationCount();

}  // namespace mogra::test
