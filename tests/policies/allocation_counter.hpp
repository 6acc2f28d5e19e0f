#pragma once
// Counts heap allocations while enabled (allocation_counter.cpp replaces operator new for the
// whole test executable), to check that decide() and observe() do not allocate.
#include <atomic>

namespace testing_alloc {
extern std::atomic<bool> counting;
extern std::atomic<long> allocations;
}  // namespace testing_alloc
