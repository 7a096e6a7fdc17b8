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
#include <limits>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "clearance/kernels/signed_distance.h"
#include "clearance/validation/generators.h"
#include "clearance/validation/reference.h"
#include "support/named_case.h"
#include "support/random_motion.h"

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
      scale +=
          std::max(s.p_WP.cwiseAbs().maxCoeff(), s.p_WQ.cwiseAbs().maxCoeff()) + (s.p_WQ - s.p_WP).norm() + s.radius;
    } else if constexpr (std::is_same_v<T, Box>) {
      scale += s.X_WB.translation().cwiseAbs().maxCoeff() + s.half_extents.norm();
    }
  };
  std::visit(add, a);
  std::visit(add, b);
  return scale;
}

bool same(const Sphere& a, const Sphere& b) { return a.p_WC == b.p_WC && a.radius == b.radius; }
bool same(const Capsule& a, const Capsule& b) { return a.p_WP == b.p_WP && a.p_WQ == b.p_WQ && a.radius == b.radius; }
bool same(const Box& a, const Box& b) { return a.X_WB.matrix() == b.X_WB.matrix() && a.half_extents == b.half_extents; }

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
      ASSERT_LE(std::abs(batch - scalar), kRelative * c.scales[i])
          << "pair " << i << ": batch " << batch << ", scalar " << scalar;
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
    std::printf("%s on %s: worst |batch - scalar| / scale %.3g over %zu pairs\n", validation::pair_type_name(type),
                batch_target_name(), worst, kPairs);
  });
}

TEST(Batch, SphereSpheres) { check_one_to_many<Sphere, Sphere, SphereColumns>(PairType::kSphereSphere, false); }
TEST(Batch, CapsuleSpheres) { check_one_to_many<Capsule, Sphere, SphereColumns>(PairType::kSphereCapsule, true); }
TEST(Batch, BoxSpheres) { check_one_to_many<Box, Sphere, SphereColumns>(PairType::kSphereBox, true); }
TEST(Batch, CapsuleCapsules) { check_one_to_many<Capsule, Capsule, CapsuleColumns>(PairType::kCapsuleCapsule, false); }

TEST(Batch, CapsuleBoxes) { check_one_to_many<Capsule, Box, BoxColumns>(PairType::kCapsuleBox, false); }

// The generated capsule-box pairs against the exact long-double reference
// (an oracle independent of both kernels), penetrating and touching pairs
// included (the batch computes every lane itself).
TEST(Batch, CapsuleBoxesAgainstTheReference) {
  const Cases<Capsule, Box> c = cases_of<Capsule, Box>(PairType::kCapsuleBox, false);
  const BoxColumns columns = columns_of<BoxColumns>(c.elements);
  std::vector<double> exact(kPairs), core(kPairs);
  std::vector<std::string> families(kPairs);
  for (std::size_t i = 0; i < kPairs; ++i) {
    const long double d = validation::reference_signed_distance(c.singles[i], c.elements[i]).distance;
    exact[i] = static_cast<double>(d);
    core[i] = static_cast<double>(d + c.singles[i].radius);  // signed core distance
    families[i] = generate_pair(PairType::kCapsuleBox, kSeed, i).family;
  }
  for_each_target([&] {
    std::size_t apart = 0, inside = 0;
    double worst = 0.0;
    for (std::size_t i = 0; i < kPairs; ++i) {
      double batch = NAN;
      batch_distances(c.singles[i], columns, i, i + 1, &batch);
      const double scale = c.scales[i];
      worst = std::max(worst, std::abs(batch - exact[i]) / scale);
      ASSERT_LE(std::abs(batch - exact[i]), kRelative * scale)
          << "pair " << i << " (" << families[i] << "): batch " << batch << ", exact " << exact[i];
      apart += core[i] > 0.0 ? 1 : 0;
      inside += core[i] < 0.0 ? 1 : 0;
    }
    // Both branches ran: the generator's mix has cores apart and inside.
    EXPECT_GT(apart, kPairs / 5);
    EXPECT_GT(inside, kPairs / 10);
    std::printf("capsule-box on %s: worst |batch - exact| / scale %.3g; %zu cores apart, %zu inside\n",
                batch_target_name(), worst, apart, inside);
  });
}

// Random pairs built to hit the kink logic's special cases: boxes aligned
// (exactly or to a tilt of 1e-14 to 1e-8 rad) or not, some half extents
// zero, cores along a box axis, in a box coordinate plane, of zero length or
// anywhere; against the exact reference.
TEST(Batch, CapsuleBoxStructuredRandom) {
  using Eigen::Vector3d;
  std::mt19937_64 rng(kSeed + 1);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal;
  const auto random_unit = [&] { return Vector3d(normal(rng), normal(rng), normal(rng)).normalized(); };
  constexpr std::size_t kCases = 20000;
  std::vector<Capsule> capsules;
  BoxColumns boxes;
  std::vector<double> exact, scales;
  for (std::size_t i = 0; i < kCases; ++i) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    const double pick = uniform(rng);
    if (pick < 0.3) {
      X.linear() = testing::random_isometry(rng, 0.0).linear();
    } else if (pick < 0.6) {
      const double tilt = std::pow(10.0, -14.0 + 6.0 * uniform(rng));
      X.linear() = Eigen::AngleAxisd(tilt, random_unit()).toRotationMatrix();
    }
    X.translation() = 2.0 * Vector3d(normal(rng), normal(rng), normal(rng));
    Vector3d h;
    for (int k = 0; k < 3; ++k) h[k] = uniform(rng) < 0.2 ? 0.0 : 0.01 + 2.0 * uniform(rng);
    const Box box(X, h);
    // The core in the box frame.
    const Vector3d p_B = 2.5 * Vector3d(normal(rng), normal(rng), normal(rng));
    Vector3d dir = random_unit();
    const double shape = uniform(rng);
    if (shape < 0.3) {
      dir = Vector3d::Unit(static_cast<int>(3 * uniform(rng)));
    } else if (shape < 0.5) {
      dir[static_cast<int>(3 * uniform(rng))] = 0.0;
    } else if (shape < 0.6) {
      dir.setZero();
    }
    const double length = 4.0 * uniform(rng);
    const Vector3d q_B = p_B + length * dir;
    const double radius = uniform(rng) < 0.1 ? 0.0 : 0.5 * uniform(rng);
    const Capsule capsule(X * p_B, X * q_B, radius);
    capsules.push_back(capsule);
    boxes.push_back(box);
    exact.push_back(static_cast<double>(validation::reference_signed_distance(capsule, box).distance));
    scales.push_back(scale_of(capsule, box));
  }
  for_each_target([&] {
    double worst = 0.0;
    for (std::size_t i = 0; i < kCases; ++i) {
      double batch = NAN;
      batch_distances(capsules[i], boxes, i, i + 1, &batch);
      worst = std::max(worst, std::abs(batch - exact[i]) / scales[i]);
      ASSERT_LE(std::abs(batch - exact[i]), kRelative * scales[i])
          << "case " << i << ": batch " << batch << ", exact " << exact[i] << ", capsule "
          << capsules[i].p_WP.transpose() << " / " << capsules[i].p_WQ.transpose() << " r " << capsules[i].radius;
    }
    std::printf("capsule-box structured on %s: worst |batch - exact| / scale %.3g over %zu\n", batch_target_name(),
                worst, kCases);
  });
}

// Hand-derived capsule-box configurations (box half extents (1, 2, 3) at the
// origin unless named otherwise), each moved by random rigid motions; the
// batch holds the case's box in every other slot (every lane position, and
// lanes the scalar kernel finishes next to lanes it does not) between boxes
// far away.
TEST(Batch, CapsuleBoxNamedCases) {
  using Eigen::Vector3d;
  using testing::axis_box;
  const Box box = axis_box(Vector3d::Zero(), Vector3d(1, 2, 3));
  const auto capsule = [](const Vector3d& p, const Vector3d& q, double r) { return Capsule(p, q, r); };
  struct Case {
    const char* name;
    Capsule a;
    Box b;
    double distance;
  };
  const std::vector<Case> cases = {
      {"parallel-above-face", capsule({-0.5, 0.5, 4}, {0.5, -0.5, 4}, 0.25), box, 0.75},
      {"nearly-parallel-above-face", capsule({-0.5, 0, 4}, {0.5, 0, 4 + 1e-9}, 0.25), box, 0.75},
      // Beside the edge x = 1, y = 2 over its whole length.
      {"parallel-to-edge", capsule({2, 3, -1}, {2, 3, 1}, 0.5), box, std::sqrt(2.0) - 0.5},
      {"parallel-to-edge-past-corner", capsule({2, 3, 4}, {2, 3, 6}, 0.5), box, std::sqrt(3.0) - 0.5},
      {"endpoint-off-corner", capsule({2, 3, 4}, {5, 6, 7}, 0.1), box, std::sqrt(3.0) - 0.1},
      // (4 − 3t, 1 + 3t, 0): f = (3 − 3t)² + (3t − 1)² on [1/3, 1], least 2 at t = 2/3.
      {"across-edge", capsule({4, 1, 0}, {1, 4, 0}, 0.2), box, std::sqrt(2.0) - 0.2},
      {"far-long-core", capsule({-100, 50, 40}, {100, 50, 40}, 1.0), box, std::sqrt(48.0 * 48 + 37 * 37) - 1.0},
      {"touching-face", capsule({-0.5, 0, 3.25}, {0.5, 0, 3.25}, 0.25), box, 0.0},
      {"core-on-face", capsule({-0.5, 0, 3}, {0.5, 0, 3}, 0.0), box, 0.0},
      // Through the edge y = 2, z = 3 at x = 0: depth exactly r.
      {"core-through-edge", capsule({0, 1, 4}, {0, 3, 2}, 0.3), box, -0.3},
      // Shortest sideways move min(h_y, h_z) (capsule_box.h).
      {"axis-through-centre", capsule({-5, 0, 0}, {5, 0, 0}, 0.5), box, -2.5},
      // P 0.5 under the top face: the box moves down by 0.5.
      {"endpoint-inside", capsule({0, 0, 2.5}, {0, 0, 10}, 0.1), box, -0.6},
      {"zero-length-core-outside", capsule({3, 0, 0}, {3, 0, 0}, 1.0), box, 1.0},
      {"zero-length-core-inside", capsule({0.5, 0, 0}, {0.5, 0, 0}, 0.25), box, -0.75},
      {"point-box", capsule({1, -1, 0}, {1, 1, 0}, 0.5), axis_box(Vector3d::Zero(), Vector3d::Zero()), 0.5},
      {"segment-box", capsule({0, 1, -1}, {0, 1, 1}, 0.1), axis_box(Vector3d::Zero(), Vector3d(2, 0, 0)), 0.9},
      {"rectangle-box-parallel", capsule({-0.5, 0, 2}, {0.5, 0, 2}, 0.5), axis_box(Vector3d::Zero(), Vector3d(1, 1, 0)),
       1.5},
      // Through the unit square's centre: the box moves by 1 sideways or along z.
      {"rectangle-box-crossing", capsule({0, 0, -1}, {0, 0, 1}, 0.1), axis_box(Vector3d::Zero(), Vector3d(1, 1, 0)),
       -1.1},
  };
  const Box far = axis_box(Vector3d(1000, 0, 0), Vector3d(1, 1, 1));
  constexpr std::size_t kSlots = 2 * kBatchPadding + 3;
  std::mt19937_64 rng(kSeed);
  for_each_target([&] {
    for (const Case& c : cases) {
      SCOPED_TRACE(c.name);
      for (int m = 0; m <= 10; ++m) {
        const Eigen::Isometry3d X = m == 0 ? Eigen::Isometry3d::Identity() : testing::random_isometry(rng, 3.0);
        const Capsule a = std::get<Capsule>(testing::transformed(c.a, X));
        const Box b = std::get<Box>(testing::transformed(c.b, X));
        const Box f = std::get<Box>(testing::transformed(far, X));
        BoxColumns columns;
        for (std::size_t k = 0; k < kSlots; ++k) columns.push_back(k % 2 == 0 ? b : f);
        const double tol = kRelative * scale_of(a, b);
        const double far_distance = signed_distance(a, f).distance;
        double out[kSlots];
        for (const std::size_t begin : {std::size_t{0}, std::size_t{1}, std::size_t{3}}) {
          batch_distances(a, columns, begin, kSlots, out);
          for (std::size_t k = begin; k < kSlots; ++k) {
            const double expected = k % 2 == 0 ? c.distance : far_distance;
            ASSERT_NEAR(out[k - begin], expected, k % 2 == 0 ? tol : kRelative * 1000.0)
                << "motion " << m << ", slot " << k << " from " << begin;
          }
        }
        const BatchClosest closest = batch_closest(a, columns, 1, kSlots);
        EXPECT_EQ(closest.index % 2, 0u) << "motion " << m;
        EXPECT_NEAR(closest.result.distance, c.distance, tol) << "motion " << m;
        const SignedDistanceResult scalar = signed_distance(a, b);
        EXPECT_EQ(closest.result.distance, scalar.distance);
        EXPECT_EQ(closest.result.p_WA, scalar.p_WA);
        EXPECT_EQ(closest.result.n_AB_W, scalar.n_AB_W);
      }
    }
  });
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
      const std::size_t begin = static_cast<std::size_t>(trial) * 7,
                        end = boxes.size() - static_cast<std::size_t>(trial);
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

// The pairs of two blocks below a limit against a plain filter on
// gap_squared, for random pair masks (the last block partial), and their
// gaps bit for bit against batch_gap_squared.
TEST(Batch, BlockBoxGaps) {
  std::mt19937_64 rng(kSeed + 1);
  std::uniform_real_distribution<double> centre(-1.0, 1.0), half(0.0, 0.4);
  std::vector<Aabb> boxes(45);
  for (Aabb& b : boxes) {
    const Eigen::Vector3d c(centre(rng), centre(rng), centre(rng));
    const Eigen::Vector3d h(half(rng), half(rng), half(rng));
    b = Aabb{c - h, c + h};
  }
  boxes[3] = Aabb{Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(3, 1, 1)};  // touches boxes[12] at x = 3
  boxes[12] = Aabb{Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(4, 1, 1)};
  AabbColumns columns;
  for (const Aabb& b : boxes) columns.push_back(b);
  const std::size_t blocks = (boxes.size() + kPairBlock - 1) / kPairBlock;
  for_each_target([&] {
    for (int trial = 0; trial < 40; ++trial) {
      const double limit2 = trial == 0 ? std::numeric_limits<double>::infinity() : 0.02 * trial;
      for (std::size_t rows = 0; rows < blocks; ++rows) {
        for (std::size_t cols = rows; cols < blocks; ++cols) {
          std::uint64_t pairs = 0;
          for (std::size_t r = 0; r < kPairBlock; ++r) {
            for (std::size_t c = 0; c < kPairBlock; ++c) {
              const bool exists = kPairBlock * cols + c < boxes.size() && (rows < cols || r < c);
              if (exists && rng() % 3 != 0) pairs |= std::uint64_t{1} << (kPairBlock * r + c);
            }
          }
          double gaps[64];
          std::uint8_t codes[64];
          const std::size_t count =
              batch_block_gaps_below(columns, kPairBlock * rows, kPairBlock * cols, pairs, limit2, gaps, codes);
          std::vector<int> expected;
          for (int code = 0; code < 64; ++code) {
            if (((pairs >> code) & 1u) == 0) continue;
            const Aabb& a = boxes[kPairBlock * rows + static_cast<std::size_t>(code) / kPairBlock];
            const Aabb& b = boxes[kPairBlock * cols + static_cast<std::size_t>(code) % kPairBlock];
            if (gap_squared(a, b) < limit2) expected.push_back(code);
          }
          ASSERT_EQ(std::vector<int>(codes, codes + count), expected)
              << "trial " << trial << ", blocks " << rows << ", " << cols;
          for (std::size_t i = 0; i < count; ++i) {
            const std::size_t a = kPairBlock * rows + codes[i] / kPairBlock;
            const std::size_t b = kPairBlock * cols + codes[i] % kPairBlock;
            double batch = 0.0;
            batch_gap_squared(boxes[a], columns, b, b + 1, &batch);
            ASSERT_EQ(gaps[i], batch) << a << ", " << b;
          }
        }
      }
    }
    // The touching pair: a gap of exactly 0 is below any positive limit.
    double gaps[64];
    std::uint8_t codes[64];
    const std::uint64_t touching = std::uint64_t{1} << (kPairBlock * 3 + 4);  // boxes 3 and 8 + 4
    ASSERT_EQ(batch_block_gaps_below(columns, 0, kPairBlock, touching, 1e-300, gaps, codes), 1u);
    EXPECT_EQ(gaps[0], 0.0);
    EXPECT_EQ(batch_block_gaps_below(columns, 0, kPairBlock, touching, 0.0, gaps, codes), 0u);
  });
}

// Sines and cosines against glibc's within 3 ULP, from tiny angles (exact
// x and 1) through the vector range to beyond it (glibc's own values).
TEST(Batch, SinCos) {
  std::vector<double> x = {
      0.0,     -0.0,     1e-300,  -1e-20, 9.9e-9, 1e-8, 3.14159265358979323846, -1.5707963267948966,
      38999.9, -39000.0, 39000.5, 1e6,    -1e15};
  std::mt19937_64 rng(kSeed + 2);
  std::uniform_real_distribution<double> turn(-10.0, 10.0), wide(-39000.0, 39000.0);
  for (int i = 0; i < 20000; ++i) x.push_back(i % 2 == 0 ? turn(rng) : wide(rng));
  const auto ulps = [](double got, double want) {
    const double ulp =
        std::max(std::abs(std::nextafter(want, INFINITY) - want), std::numeric_limits<double>::denorm_min());
    return std::abs(got - want) / ulp;
  };
  for_each_target([&] {
    for (const std::size_t n : {x.size(), std::size_t{1}, std::size_t{5}}) {
      std::vector<double> sine(n + 1, 7.0), cosine(n + 1, 7.0);
      batch_sin_cos(x.data(), n, sine.data(), cosine.data());
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_LE(ulps(sine[i], std::sin(x[i])), 3.0) << "sin " << x[i];
        ASSERT_LE(ulps(cosine[i], std::cos(x[i])), 3.0) << "cos " << x[i];
        if (std::abs(x[i]) < 1e-8) {
          EXPECT_EQ(sine[i], x[i]);
          EXPECT_EQ(std::signbit(sine[i]), std::signbit(x[i]));
          EXPECT_EQ(cosine[i], 1.0);
        }
        if (std::abs(x[i]) > 39000.0) {
          EXPECT_EQ(sine[i], std::sin(x[i]));
          EXPECT_EQ(cosine[i], std::cos(x[i]));
        }
      }
      EXPECT_EQ(sine[n], 7.0) << "written past n";
      EXPECT_EQ(cosine[n], 7.0) << "written past n";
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
