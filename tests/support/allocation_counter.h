#pragma once
// Replaces global operator new/delete with versions that count allocations
// while g_counting is set, so a test can assert that a path allocates nothing.
//
// This header DEFINES the replaced global operators: include it in exactly one
// translation unit per test executable (each tests/<area>/<unit>_test.cpp is
// its own executable), or the link fails with duplicate definitions.

#include <atomic>
#include <cstdlib>
#include <new>

namespace clearance::testing {
inline std::atomic<long> g_allocations{0};
inline std::atomic<bool> g_counting{false};
}  // namespace clearance::testing

// GCC pairs the inlined malloc/free of these replacements with new/delete
// expressions and warns; the pairing is the intended one.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  if (clearance::testing::g_counting.load(std::memory_order_relaxed)) {
    clearance::testing::g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
