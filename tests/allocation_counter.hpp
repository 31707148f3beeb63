#pragma once
// Counts every allocation of the test program that includes it (include it from one file of a
// test binary only: it replaces the global operator new and delete), so a test can check that a
// warm hot path allocates nothing.
#include <atomic>
#include <cstdlib>
#include <new>

// AddressSanitizer has its own operator new/delete; replacing them there mixes allocators.
// GCC says so with __SANITIZE_ADDRESS__, clang with __has_feature(address_sanitizer).
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FLEETFORM_ASAN_BUILD 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(FLEETFORM_ASAN_BUILD)
#define FLEETFORM_COUNT_ALLOCATIONS 0
#else
#define FLEETFORM_COUNT_ALLOCATIONS 1
#endif

namespace {
std::atomic<long> g_allocations{0};
}

#if FLEETFORM_COUNT_ALLOCATIONS
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
#endif
