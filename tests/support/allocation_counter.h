#pragma once
// Replaces the global allocation functions with versions that count
// allocations while g_counting is set, so a test can assert that a path
// allocates nothing.
//
// Eigen's dynamic matrices allocate with std::malloc (Eigen/src/Core/util/
// Memory.h, aligned_malloc), not operator new, so on glibc malloc, calloc and
// realloc are counted too, forwarding to glibc's own (the same heap, so free
// stays glibc's), and operator new goes straight to glibc so that nothing is
// counted twice. Under AddressSanitizer, whose runtime owns malloc, only
// operator new is counted (CLEARANCE_COUNTS_MALLOC is 0 there); the same
// under ThreadSanitizer, whose runtime owns malloc too (a replaced malloc
// crashed its start-up).
//
// This header DEFINES the replaced global functions: include it in exactly
// one translation unit per test executable (each tests/<area>/<unit>_test.cpp
// is its own executable), or the link fails with duplicate definitions.

#include <atomic>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define CLEARANCE_COUNTS_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define CLEARANCE_COUNTS_MALLOC 0
#endif
#endif
#if !defined(CLEARANCE_COUNTS_MALLOC) && defined(__GLIBC__)
#define CLEARANCE_COUNTS_MALLOC 1
#endif
#if !defined(CLEARANCE_COUNTS_MALLOC)
#define CLEARANCE_COUNTS_MALLOC 0
#endif

namespace clearance::testing {
inline std::atomic<long> g_allocations{0};
inline std::atomic<bool> g_counting{false};
inline void count_allocation() noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace clearance::testing

#if CLEARANCE_COUNTS_MALLOC
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* malloc(std::size_t size) noexcept {
  clearance::testing::count_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  clearance::testing::count_allocation();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  clearance::testing::count_allocation();
  return __libc_realloc(p, size);
}
}
#define CLEARANCE_RAW_MALLOC __libc_malloc
#else
#define CLEARANCE_RAW_MALLOC std::malloc
#endif

// GCC pairs the inlined malloc/free of these replacements with new/delete
// expressions and warns; the pairing is the intended one.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
// Every unaligned form is replaced, so that nothing the replaced deletes free
// comes from the runtime's own operator new (AddressSanitizer reports such a
// mix, e.g. std::stable_sort's nothrow temporary buffer). The aligned forms
// stay the runtime's, new and delete alike.
namespace clearance::testing {
inline void* counted_allocation(std::size_t size) noexcept {
  count_allocation();
  return CLEARANCE_RAW_MALLOC(size == 0 ? 1 : size);
}
}  // namespace clearance::testing
void* operator new(std::size_t size) {
  if (void* p = clearance::testing::counted_allocation(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  if (void* p = clearance::testing::counted_allocation(size)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return clearance::testing::counted_allocation(size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return clearance::testing::counted_allocation(size);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop
