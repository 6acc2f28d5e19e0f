#include "allocation_counter.hpp"

#include <cstdlib>
#include <new>

namespace testing_alloc {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace testing_alloc

// GCC flags free() of memory from a replaced operator new as mismatched; here both are malloc's.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  if (testing_alloc::counting) ++testing_alloc::allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
