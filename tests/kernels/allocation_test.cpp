// The kernels allocate nothing: global operator new is replaced by one that
// counts, and every pair type is queried with the counter armed.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <variant>
#include <vector>

#include "clearance/kernels/batch.h"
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

// The batched capsule-box kernel, penetrating pairs included, on every
// instruction set.
TEST(Kernels, BatchCapsuleBoxesAllocateNothing) {
  std::vector<Capsule> capsules;
  BoxColumns boxes;
  boxes.reserve(500);
  for (std::uint64_t i = 0; i < 500; ++i) {
    const validation::GeneratedPair p = validation::generate_pair(validation::PairType::kCapsuleBox, 5, i);
    capsules.push_back(std::get<Capsule>(p.a));
    boxes.push_back(std::get<Box>(p.b));
  }
  std::vector<double> out(boxes.size());
  for (const char* target : batch_targets()) {
    ASSERT_TRUE(force_batch_target(target));
    double sum = 0.0;
    g_allocations = 0;
    g_counting = true;
    for (std::size_t i = 0; i < 20; ++i) {
      batch_distances(capsules[i], boxes, 0, boxes.size(), out.data());
      sum += out[i] + batch_closest(capsules[i], boxes, i, boxes.size()).result.distance;
    }
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0) << target;
    EXPECT_TRUE(std::isfinite(sum)) << target;
    EXPECT_GT(std::count_if(out.begin(), out.end(), [](double d) { return d < 0.0; }), 0) << "none penetrating";
  }
  ASSERT_TRUE(force_batch_target(nullptr));
}

}  // namespace
}  // namespace clearance
