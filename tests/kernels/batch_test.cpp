// Batched kernels against the scalar kernels (themselves checked against the
// exact reference by the validation), on the validation's generated pairs
// (random, degenerate and near-touching), for every instruction set compiled
// in that this CPU runs: each is forced in turn.

#include "clearance/kernels/batch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "clearance/kernels/signed_distance.h"
#include "clearance/validation/generators.h"

namespace clearance {
namespace {

using validation::generate_pair;
using validation::PairType;

constexpr std::uint64_t kSeed = 20261218;
constexpr std::size_t kPairs = 10000;
// Same bound as the validation's: agreement to 1e-12 of the query's scale.
constexpr double kRelative = 1e-12;

// Sizes plus coordinates: the magnitude rounding is relative to.
double scale_of(const Shape& a, const Shape& b) {
  double scale = 1.0;
  const auto add = [&scale](const auto& s) {
    using T = std::decay_t<decltype(s)>;
    if constexpr (std::is_same_v<T, Sphere>) {
      scale += s.p_WC.cwiseAbs().maxCoeff() + s.radius;
    } else if constexpr (std::is_same_v<T, Capsule>) {
      scale += std::max(s.p_WP.cwiseAbs().maxCoeff(), s.p_WQ.cwiseAbs().maxCoeff()) + (s.p_WQ - s.p_WP).norm() +
               s.radius;
    } else if constexpr (std::is_same_v<T, Box>) {
      scale += s.X_WB.translation().cwiseAbs().maxCoeff() + s.half_extents.norm();
    }
  };
  std::visit(add, a);
  std::visit(add, b);
  return scale;
}

bool same(const Sphere& a, const Sphere& b) { return a.p_WC == b.p_WC && a.radius == b.radius; }
bool same(const Capsule& a, const Capsule& b) {
  return a.p_WP == b.p_WP && a.p_WQ == b.p_WQ && a.radius == b.radius;
}

// Every target this CPU runs, forced in turn; restores the default after.
template <class Body>
void for_each_target(const Body& body) {
  const std::vector<const char*> targets = batch_targets();
  // At least the portable fallback; on x86-64 also SSSE3 and up.
  ASSERT_FALSE(targets.empty());
  for (const char* target : targets) {
    ASSERT_TRUE(force_batch_target(target));
    SCOPED_TRACE(target);
    EXPECT_STREQ(batch_target_name(), target);
    body();
  }
  EXPECT_FALSE(force_batch_target("no such target"));
  ASSERT_TRUE(force_batch_target(nullptr));
  EXPECT_STREQ(batch_target_name(), targets.front());
}

// The generated pairs of `type` as (single, batch element) with A's and B's
// roles as the batch functions take them.
template <class A, class B>
struct Cases {
  std::vector<A> singles;
  std::vector<B> elements;
  std::vector<double> scales;
};

template <class A, class B>
Cases<A, B> cases_of(PairType type, bool swap) {
  Cases<A, B> out;
  for (std::size_t i = 0; i < kPairs; ++i) {
    const validation::GeneratedPair pair = generate_pair(type, kSeed, i);
    const Shape& single = swap ? pair.b : pair.a;
    const Shape& element = swap ? pair.a : pair.b;
    out.singles.push_back(std::get<A>(single));
    out.elements.push_back(std::get<B>(element));
    out.scales.push_back(std::max(pair.scale, scale_of(pair.a, pair.b)));
  }
  return out;
}

template <class Columns, class B>
Columns columns_of(const std::vector<B>& elements) {
  Columns columns;
  for (const B& b : elements) columns.push_back(b);
  return columns;
}

// Each generated pair as a one-element range of the batch (begin = i: every
// alignment and the masked tail), then the first single against every
// element, then batch_closest on sub-ranges against brute force.
template <class A, class B, class Columns>
void check_one_to_many(PairType type, bool swap) {
  const Cases<A, B> c = cases_of<A, B>(type, swap);
  const Columns columns = columns_of<Columns>(c.elements);
  ASSERT_EQ(columns.size(), kPairs);
  for (std::size_t i = 0; i < kPairs; ++i) ASSERT_TRUE(same(columns[i], c.elements[i])) << i;
  for_each_target([&] {
    double worst = 0.0;
    for (std::size_t i = 0; i < kPairs; ++i) {
      double batch = NAN;
      batch_distances(c.singles[i], columns, i, i + 1, &batch);
      const double scalar = signed_distance(c.singles[i], c.elements[i]).distance;
      worst = std::max(worst, std::abs(batch - scalar) / c.scales[i]);
      ASSERT_LE(std::abs(batch - scalar), kRelative * c.scales[i]) << "pair " << i << ": batch " << batch
                                                                    << ", scalar " << scalar;
    }
    std::vector<double> all(kPairs, NAN);
    const A& single = c.singles[0];
    batch_distances(single, columns, 0, kPairs, all.data());
    for (std::size_t i = 0; i < kPairs; ++i) {
      const double scalar = signed_distance(single, c.elements[i]).distance;
      const double scale = std::max({c.scales[0], c.scales[i], std::abs(scalar)});
      ASSERT_LE(std::abs(all[i] - scalar), kRelative * scale) << "element " << i;
    }
    for (const auto& [begin, end] : std::vector<std::pair<std::size_t, std::size_t>>{
             {0, kPairs}, {3, 21}, {5, 6}, {kPairs - 9, kPairs}, {17, 17 + 64}}) {
      for (std::size_t s = 0; s < 40; ++s) {
        const A& a = c.singles[s];
        std::size_t brute = begin;
        double brute_distance = INFINITY;
        for (std::size_t i = begin; i < end; ++i) {
          const double d = signed_distance(a, c.elements[i]).distance;
          if (d < brute_distance) {
            brute_distance = d;
            brute = i;
          }
        }
        const BatchClosest closest = batch_closest(a, columns, begin, end);
        ASSERT_GE(closest.index, begin);
        ASSERT_LT(closest.index, end);
        const SignedDistanceResult scalar = signed_distance(a, c.elements[closest.index]);
        EXPECT_EQ(closest.result.distance, scalar.distance);
        EXPECT_EQ(closest.result.p_WA, scalar.p_WA);
        EXPECT_EQ(closest.result.p_WB, scalar.p_WB);
        // The winner may differ from brute force only among distances equal to rounding.
        EXPECT_LE(closest.result.distance - brute_distance, kRelative * std::max(c.scales[s], c.scales[brute]))
            << "range [" << begin << ", " << end << "), single " << s << ": batch picked " << closest.index
            << ", brute force " << brute;
      }
    }
    const BatchClosest empty = batch_closest(c.singles[0], columns, 7, 7);
    EXPECT_EQ(empty.index, static_cast<std::size_t>(-1));
    EXPECT_EQ(empty.result.distance, INFINITY);
    std::printf("%s on %s: worst |batch - scalar| / scale %.3g over %zu pairs\n",
                validation::pair_type_name(type), batch_target_name(), worst, kPairs);
  });
}

TEST(Batch, SphereSpheres) { check_one_to_many<Sphere, Sphere, SphereColumns>(PairType::kSphereSphere, false); }
TEST(Batch, CapsuleSpheres) { check_one_to_many<Capsule, Sphere, SphereColumns>(PairType::kSphereCapsule, true); }
TEST(Batch, BoxSpheres) { check_one_to_many<Box, Sphere, SphereColumns>(PairType::kSphereBox, true); }
TEST(Batch, CapsuleCapsules) {
  check_one_to_many<Capsule, Capsule, CapsuleColumns>(PairType::kCapsuleCapsule, false);
}

TEST(Batch, PairDistances) {
  const Cases<Capsule, Capsule> cc = cases_of<Capsule, Capsule>(PairType::kCapsuleCapsule, false);
  const Cases<Capsule, Sphere> cs = cases_of<Capsule, Sphere>(PairType::kSphereCapsule, true);
  const CapsuleColumns cc_a = columns_of<CapsuleColumns>(cc.singles);
  const CapsuleColumns cc_b = columns_of<CapsuleColumns>(cc.elements);
  const CapsuleColumns cs_a = columns_of<CapsuleColumns>(cs.singles);
  const SphereColumns cs_b = columns_of<SphereColumns>(cs.elements);
  for_each_target([&] {
    // n = kPairs - 3: the last vector is partial on every width.
    const std::size_t n = kPairs - 3;
    std::vector<double> out(kPairs, 123.0);
    batch_pair_distances(cc_a, cc_b, n, out.data());
    for (std::size_t i = 0; i < n; ++i) {
      const double scalar = signed_distance(cc.singles[i], cc.elements[i]).distance;
      ASSERT_LE(std::abs(out[i] - scalar), kRelative * cc.scales[i]) << "capsule pair " << i;
    }
    for (std::size_t i = n; i < kPairs; ++i) EXPECT_EQ(out[i], 123.0) << "written past n";
    batch_pair_distances(cs_a, cs_b, n, out.data());
    for (std::size_t i = 0; i < n; ++i) {
      const double scalar = signed_distance(cs.singles[i], cs.elements[i]).distance;
      ASSERT_LE(std::abs(out[i] - scalar), kRelative * cs.scales[i]) << "capsule-sphere pair " << i;
    }
  });
}

// Box gaps against geometry/aabb.h's gap_squared, and the candidate list
// against a plain filter, on random boxes (some overlapping, some apart).
TEST(Batch, BoxGaps) {
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> centre(-2.0, 2.0), half(0.0, 0.6);
  const auto random_box = [&] {
    const Eigen::Vector3d c(centre(rng), centre(rng), centre(rng));
    const Eigen::Vector3d h(half(rng), half(rng), half(rng));
    return Aabb{c - h, c + h};
  };
  std::vector<Aabb> boxes(1000);
  for (Aabb& b : boxes) b = random_box();
  AabbColumns columns;
  for (const Aabb& b : boxes) columns.push_back(b);
  for_each_target([&] {
    std::vector<double> out(boxes.size() + kBatchPadding);
    std::vector<std::uint16_t> candidates(boxes.size());
    for (int trial = 0; trial < 20; ++trial) {
      const Aabb box = random_box();
      const std::size_t begin = static_cast<std::size_t>(trial) * 7, end = boxes.size() - static_cast<std::size_t>(trial);
      batch_gap_squared(box, columns, begin, end, out.data());
      // Equal to rounding (the sum's order and fused multiply-adds differ).
      for (std::size_t i = begin; i < end; ++i) {
        const double g2 = gap_squared(box, boxes[i]);
        ASSERT_NEAR(out[i - begin], g2, 1e-15 * (1.0 + g2)) << i;
      }
      const double limit2 = 0.25 * trial * 0.1;
      const std::size_t count = batch_gaps_below(box, columns, begin, end, limit2, out.data(), candidates.data());
      // The plain filter on gap_squared; random boxes leave no gap within
      // rounding of a limit (disjoint boxes' gaps are continuous, touching
      // ones exactly 0 on both sides).
      std::vector<std::uint16_t> expected;
      for (std::size_t i = begin; i < end; ++i) {
        if (gap_squared(box, boxes[i]) < limit2) expected.push_back(static_cast<std::uint16_t>(i - begin));
      }
      ASSERT_EQ(std::vector<std::uint16_t>(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(count)),
                expected)
          << "trial " << trial;
    }
  });
}

// Hand-derived: unit spheres on the x axis at 0, 3, 10, -2.5; a capsule
// along z from (0,0,0) to (0,0,2) of radius 0.5.
TEST(Batch, HandDerived) {
  SphereColumns spheres;
  spheres.reserve(4);
  for (const double x : {0.0, 3.0, 10.0, -2.5}) spheres.push_back(Sphere(Eigen::Vector3d(x, 0, 0), 1.0));
  const Capsule capsule(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 2), 0.5);
  const Sphere probe(Eigen::Vector3d(0, 0, 5), 0.25);
  for_each_target([&] {
    double out[4];
    batch_distances(capsule, spheres, 0, 4, out);
    EXPECT_DOUBLE_EQ(out[0], -1.5);  // centre on the core
    EXPECT_DOUBLE_EQ(out[1], 1.5);
    EXPECT_DOUBLE_EQ(out[2], 8.5);
    EXPECT_DOUBLE_EQ(out[3], 1.0);
    batch_distances(probe, spheres, 1, 3, out);
    EXPECT_DOUBLE_EQ(out[0], std::sqrt(34.0) - 1.25);
    EXPECT_DOUBLE_EQ(out[1], std::sqrt(125.0) - 1.25);
    const BatchClosest closest = batch_closest(capsule, spheres, 1, 4);
    EXPECT_EQ(closest.index, 3u);
    EXPECT_DOUBLE_EQ(closest.result.distance, 1.0);
    EXPECT_TRUE(closest.result.p_WB.isApprox(Eigen::Vector3d(-1.5, 0, 0)));
    const Box box(Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0)), Eigen::Vector3d(1, 2, 3));
    batch_distances(box, spheres, 0, 4, out);
    EXPECT_DOUBLE_EQ(out[0], -2.0);  // centre at the box's centre: depth 1 plus radius 1
    EXPECT_DOUBLE_EQ(out[1], 1.0);
    EXPECT_DOUBLE_EQ(out[2], 8.0);
    EXPECT_DOUBLE_EQ(out[3], 0.5);
  });
}

}  // namespace
}  // namespace clearance
