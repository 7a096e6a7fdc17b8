// The kernels allocate nothing: global operator new is replaced by one that
// counts, and every pair type is queried with the counter armed.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "clearance/kernels/signed_distance.h"
#include "clearance/validation/generators.h"
#include "support/allocation_counter.h"

namespace clearance {
namespace {

using testing::g_allocations;
using testing::g_counting;

TEST(Kernels, AllocateNothing) {
  std::vector<validation::GeneratedPair> pairs;
  for (auto type : validation::kAllPairTypes) {
    for (std::uint64_t i = 0; i < 500; ++i) pairs.push_back(validation::generate_pair(type, 5, i));
  }
  double sum = 0.0;
  int overlapping = 0;
  g_allocations = 0;
  g_counting = true;
  for (const auto& p : pairs) {
    sum += signed_distance(p.a, p.b).distance;
    overlapping += overlaps(p.a, p.b, 0.01) ? 1 : 0;
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_GT(overlapping, 0);
}

}  // namespace
}  // namespace clearance
