#include "allocation_counter.h"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#include <Eigen/Core>

#if defined(__SANITIZE_ADDRESS__)
#define STANDEE_CLI_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define STANDEE_CLI_COUNT_MALLOC 0
#endif
#endif
#ifndef STANDEE_CLI_COUNT_MALLOC
#define STANDEE_CLI_COUNT_MALLOC 1
#endif

namespace {
std::atomic<long long> gAllocations{0};
inline void counted() { gAllocations.fetch_add(1, std::memory_order_relaxed); }
}  // namespace

// [SECTION] malloc family (glibc supports replacing it in the program; forward to its own) ------

#if STANDEE_CLI_COUNT_MALLOC
extern "C" {
// glibc's own names. NOLINTBEGIN(readability-identifier-naming)
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);
// NOLINTEND(readability-identifier-naming)

void* malloc(std::size_t size) noexcept {
  counted();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  counted();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  counted();
  return __libc_realloc(p, size);
}
void free(void* p) noexcept { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  counted();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  counted();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return 22;  // EINVAL
  counted();
  void* p = __libc_memalign(alignment, size);
  if (!p && size) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}
#endif

// [SECTION] operator new / delete ----------------------------------------------------------------

namespace {
// Without malloc counting, operator new counts itself; with it, the malloc below counts.
inline void* allocate(std::size_t size) {
#if !STANDEE_CLI_COUNT_MALLOC
  counted();
#endif
  return std::malloc(size ? size : 1);
}
inline void* allocateAligned(std::size_t size, std::align_val_t alignment) {
#if !STANDEE_CLI_COUNT_MALLOC
  counted();
#endif
  const auto a = static_cast<std::size_t>(alignment);
  return std::aligned_alloc(a, (size + a - 1) / a * a);
}
}  // namespace

// GCC's -Wmismatched-new-delete cannot see that these replace the standard pair.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t size) {
  if (void* p = allocate(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return allocate(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return allocate(size); }
void* operator new(std::size_t size, std::align_val_t alignment) {
  if (void* p = allocateAligned(size, alignment)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t alignment) { return operator new(size, alignment); }
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return allocateAligned(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return allocateAligned(size, alignment);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

// [SECTION] Queries ------------------------------------------------------------------------------

namespace standee::cli {

long long allocationCount() { return gAllocations.load(std::memory_order_relaxed); }

bool countsMalloc() { return STANDEE_CLI_COUNT_MALLOC != 0; }

namespace {
// Stores that the optimiser must keep, so the allocations below cannot be elided.
void* volatile gSink = nullptr;
}  // namespace

bool allocationCounterWorks() {
  auto counts = [](auto&& allocation) {
    const long long before = allocationCount();
    allocation();
    return allocationCount() > before;
  };
  const bool viaNew = counts([] {
    int* p = new int(1);
    gSink = p;
    delete static_cast<int*>(gSink);
  });
  const bool viaAlignedNew = counts([] {
    struct alignas(64) Wide {
      double x[8];
    };
    Wide* p = new Wide{};
    gSink = p;
    delete static_cast<Wide*>(gSink);
  });
  bool viaMalloc = true, viaEigen = true;
  if (countsMalloc()) {
    viaMalloc = counts([] {
      gSink = std::malloc(24);
      std::free(gSink);
    });
    viaEigen = counts([] {
      Eigen::VectorXd v = Eigen::VectorXd::Constant(100, 1.0);
      gSink = v.data();
    });
  }
  return viaNew && viaAlignedNew && viaMalloc && viaEigen;
}

}  // namespace standee::cli
