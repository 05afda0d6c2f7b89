// Counting global allocation functions, for the tests that check that per-frame work allocates
// nothing. Include in exactly one source file of a test binary (it replaces operator new/delete
// for the whole binary).
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace standee::test {
/// Number of operator new calls so far in this binary.
inline std::atomic<long long> gAllocations{0};
}  // namespace standee::test

// GCC's -Wmismatched-new-delete cannot see that these replace the standard pair (malloc with
// free is matched), and fires in optimised sanitizer builds where it inlines them.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t size) {
  standee::test::gAllocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
