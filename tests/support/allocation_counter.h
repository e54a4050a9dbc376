// Counts calls of the global operator new in a test program, to prove that a frame loop
// allocates nothing. Link tests/support/allocation_counter.cpp into the program: it replaces the
// global operator new (a separate file, so that the compiler cannot inline it into callers).
#pragma once

#include <cstddef>

namespace mien::test {
std::size_t allocationCount();
}
