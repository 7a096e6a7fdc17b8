// Properties every kernel must have, checked on every pair type over random
// and degenerate configurations from the validation generators.
#include "clearance/kernels/signed_distance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <type_traits>

#include "clearance/validation/generators.h"
#include "clearance/validation/reference.h"
#include "support/random_motion.h"

namespace clearance {
namespace {

using validation::GeneratedPair;
using validation::PairType;

constexpr int kPairsPerType = 3000;
constexpr std::uint64_t kSeed = 7;
// Errors allowed relative to the scene scale: double rounding of the inputs
// propagated through a few dozen operations.
constexpr double kRelativeTolerance = 1e-12;

std::string describe(PairType type, std::uint64_t index, const GeneratedPair& pair) {
  return std::string(validation::pair_type_name(type)) + " index " + std::to_string(index) + " family '" + pair.family +
         "'";
}

class EveryPair : public ::testing::TestWithParam<PairType> {};

TEST_P(EveryPair, ResultIsFiniteAndKeepsItsInvariant) {
  for (std::uint64_t i = 0; i < kPairsPerType; ++i) {
    const GeneratedPair pair = validation::generate_pair(GetParam(), kSeed, i);
    const SignedDistanceResult r = signed_distance(pair.a, pair.b);
    const double tol = kRelativeTolerance * pair.scale;
    SCOPED_TRACE(describe(GetParam(), i, pair));
    ASSERT_TRUE(std::isfinite(r.distance));
    ASSERT_TRUE(r.p_WA.allFinite() && r.p_WB.allFinite() && r.n_AB_W.allFinite());
    EXPECT_NEAR(r.n_AB_W.norm(), 1.0, 1e-12);
    EXPECT_LE((r.p_WB - r.p_WA - r.distance * r.n_AB_W).norm(), tol);
    EXPECT_NEAR((r.p_WB - r.p_WA).norm(), std::abs(r.distance), tol);
    // Witnesses on the surfaces, judged by the independent reference.
    EXPECT_LE(
        std::abs(static_cast<double>(validation::reference_point_signed_distance(pair.a, r.p_WA.cast<long double>()))),
        tol);
    EXPECT_LE(
        std::abs(static_cast<double>(validation::reference_point_signed_distance(pair.b, r.p_WB.cast<long double>()))),
        tol);
  }
}

TEST_P(EveryPair, AgreesWithTheReference) {
  for (std::uint64_t i = 0; i < kPairsPerType; ++i) {
    const GeneratedPair pair = validation::generate_pair(GetParam(), kSeed, i);
    SCOPED_TRACE(describe(GetParam(), i, pair));
    const double expected = static_cast<double>(validation::reference_signed_distance(pair.a, pair.b).distance);
    EXPECT_NEAR(signed_distance(pair.a, pair.b).distance, expected, kRelativeTolerance * pair.scale);
  }
}

// The reverse order against the reference in that order (its own code, not
// the forward call swapped): the distance, and p_WA on the first argument,
// p_WB on the second, the normal from the first to the second.
TEST_P(EveryPair, ReverseOrderAgreesWithTheReference) {
  for (std::uint64_t i = 0; i < kPairsPerType; ++i) {
    const GeneratedPair pair = validation::generate_pair(GetParam(), kSeed, i);
    SCOPED_TRACE(describe(GetParam(), i, pair));
    const double tol = kRelativeTolerance * pair.scale;
    const SignedDistanceResult ba = signed_distance(pair.b, pair.a);
    const double expected = static_cast<double>(validation::reference_signed_distance(pair.b, pair.a).distance);
    EXPECT_NEAR(ba.distance, expected, tol);
    EXPECT_LE(
        std::abs(static_cast<double>(validation::reference_point_signed_distance(pair.b, ba.p_WA.cast<long double>()))),
        tol);
    EXPECT_LE(
        std::abs(static_cast<double>(validation::reference_point_signed_distance(pair.a, ba.p_WB.cast<long double>()))),
        tol);
    EXPECT_LE((ba.p_WB - ba.p_WA - ba.distance * ba.n_AB_W).norm(), tol);
  }
}

TEST_P(EveryPair, RigidMotionLeavesTheDistanceUnchanged) {
  std::mt19937_64 rng(11);
  for (std::uint64_t i = 0; i < kPairsPerType; ++i) {
    const GeneratedPair pair = validation::generate_pair(GetParam(), kSeed, i);
    SCOPED_TRACE(describe(GetParam(), i, pair));
    const Eigen::Isometry3d X = testing::random_isometry(rng, pair.scale);
    const double before = signed_distance(pair.a, pair.b).distance;
    const double after = signed_distance(testing::transformed(pair.a, X), testing::transformed(pair.b, X)).distance;
    // The motion moves the scene by up to a few scales: allow for its rounding.
    EXPECT_NEAR(before, after, 10 * kRelativeTolerance * pair.scale);
  }
}

// overlaps() against the reference's sign (and against the margin), except
// within rounding of the threshold, where either answer is right.
TEST_P(EveryPair, OverlapTestAgreesWithTheReference) {
  for (std::uint64_t i = 0; i < kPairsPerType; ++i) {
    const GeneratedPair pair = validation::generate_pair(GetParam(), kSeed, i);
    SCOPED_TRACE(describe(GetParam(), i, pair));
    const double expected = static_cast<double>(validation::reference_signed_distance(pair.a, pair.b).distance);
    const double tol = kRelativeTolerance * pair.scale;
    if (std::abs(expected) > tol) {
      EXPECT_EQ(overlaps(pair.a, pair.b), expected < 0.0);
    }
    const double margin = 0.1 * pair.scale;
    if (std::abs(expected - margin) > tol) {
      EXPECT_EQ(overlaps(pair.a, pair.b, margin), expected < margin);
    }
  }
}

// Translating B along -n by the distance makes the shapes touch: a little
// less keeps the state, a little more flips it. This checks the depth and the
// normal of penetrating results without any reference.
TEST_P(EveryPair, MovingAlongTheNormalByTheDistanceFlipsTheState) {
  constexpr double kStep = 1e-6;
  for (std::uint64_t i = 0; i < kPairsPerType; ++i) {
    const GeneratedPair pair = validation::generate_pair(GetParam(), kSeed, i);
    SCOPED_TRACE(describe(GetParam(), i, pair));
    const SignedDistanceResult r = signed_distance(pair.a, pair.b);
    if (std::abs(r.distance) < 1e-6 * pair.scale) continue;  // touching: no state to keep
    const Eigen::Vector3d step = -r.distance * r.n_AB_W;
    const double short_of = signed_distance(pair.a, testing::translated(pair.b, (1.0 - kStep) * step)).distance;
    const double beyond = signed_distance(pair.a, testing::translated(pair.b, (1.0 + kStep) * step)).distance;
    EXPECT_EQ(short_of < 0.0, r.distance < 0.0) << "distance " << r.distance << " after " << short_of;
    EXPECT_NE(beyond < 0.0, r.distance < 0.0) << "distance " << r.distance << " after " << beyond;
  }
}

TEST_P(EveryPair, InflatingARoundShapeSubtractsTheInflation) {
  for (std::uint64_t i = 0; i < kPairsPerType; ++i) {
    const GeneratedPair pair = validation::generate_pair(GetParam(), kSeed, i);
    SCOPED_TRACE(describe(GetParam(), i, pair));
    const bool round_a = std::holds_alternative<Sphere>(pair.a) || std::holds_alternative<Capsule>(pair.a);
    if (!round_a) continue;
    const double delta = 0.01 * pair.scale;
    const double d = signed_distance(pair.a, pair.b).distance;
    EXPECT_NEAR(signed_distance(testing::inflated(pair.a, delta), pair.b).distance, d - delta,
                kRelativeTolerance * pair.scale);
  }
}

// The valid range's corners (shapes.h): the generated pairs scaled to sizes
// of 1e4 m, or shrunk to 1e-6 m and moved out to coordinates near 1e5 m, or
// both large and far, or shrunk to 1e-28 m, near the floor kMinMagnitude. The distance and the witnesses keep the relative bound
// against the exact reference.
Shape scaled_and_moved(const Shape& shape, double s, const Eigen::Vector3d& t) {
  return std::visit(
      [&](const auto& x) -> Shape {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Sphere>) {
          return Sphere(s * x.p_WC + t, s * x.radius);
        } else if constexpr (std::is_same_v<T, Capsule>) {
          return Capsule(s * x.p_WP + t, s * x.p_WQ + t, s * x.radius);
        } else if constexpr (std::is_same_v<T, Box>) {
          Eigen::Isometry3d X = x.X_WB;
          X.translation() = s * X.translation() + t;
          return Box(X, s * x.half_extents);
        } else {
          return Halfspace(x.n_W, s * x.offset + x.n_W.dot(t));
        }
      },
      shape);
}

TEST_P(EveryPair, RangeCornersAgreeWithTheReference) {
  struct Corner {
    const char* name;
    double s;
    Eigen::Vector3d t;
  };
  const Corner corners[] = {
      {"sizes to 1e4 m", 1e3, Eigen::Vector3d::Zero()},
      {"1e-6 m shapes at 1e5 m", 1e-7, Eigen::Vector3d(0.999e5, -0.999e5, 0.999e5)},
      {"1e4 m shapes at 1e5 m", 1e3, Eigen::Vector3d(-4e4, 4e4, -4e4)},
      // Near the floor kMinMagnitude: the bound is relative, so it holds for
      // scenes of 1e-28 m too (values below 1e-30 are rounded to zero).
      {"1e-28 m shapes at the origin", 1e-28, Eigen::Vector3d::Zero()},
  };
  int checked = 0;
  for (const Corner& corner : corners) {
    for (std::uint64_t i = 0; i < 500; ++i) {
      const GeneratedPair pair = validation::generate_pair(GetParam(), kSeed, i);
      Shape a;
      Shape b;
      try {
        a = scaled_and_moved(pair.a, corner.s, corner.t);
        b = scaled_and_moved(pair.b, corner.s, corner.t);
      } catch (const std::invalid_argument&) {
        continue;  // this pair leaves the range at this corner
      }
      ++checked;
      SCOPED_TRACE(describe(GetParam(), i, pair) + " at corner '" + corner.name + "'");
      const double scale = std::max(corner.s * pair.scale, corner.t.cwiseAbs().maxCoeff());
      const double tol = kRelativeTolerance * scale;
      const SignedDistanceResult r = signed_distance(a, b);
      EXPECT_NEAR(r.distance, static_cast<double>(validation::reference_signed_distance(a, b).distance), tol);
      EXPECT_LE(
          std::abs(static_cast<double>(validation::reference_point_signed_distance(a, r.p_WA.cast<long double>()))),
          tol);
      EXPECT_LE(
          std::abs(static_cast<double>(validation::reference_point_signed_distance(b, r.p_WB.cast<long double>()))),
          tol);
    }
  }
  EXPECT_GT(checked, 1000);
}

INSTANTIATE_TEST_SUITE_P(AllPairTypes, EveryPair, ::testing::ValuesIn(validation::kAllPairTypes), [](const auto& info) {
  std::string name = validation::pair_type_name(info.param);
  name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
  return name;
});

TEST(SignedDistance, TwoHalfspacesAreNotAPair) {
  const Shape floor = Halfspace(Eigen::Vector3d::UnitZ(), 0.0);
  const Shape ceiling = Halfspace(-Eigen::Vector3d::UnitZ(), -3.0);  // z >= 3
  EXPECT_FALSE(is_supported_pair(floor, ceiling));
  EXPECT_TRUE(std::isnan(signed_distance(floor, ceiling).distance));
  // Facing away with a 3 m gap: disjoint, and overlapping only with a margin above 3 m.
  EXPECT_FALSE(overlaps(floor, ceiling));
  EXPECT_FALSE(overlaps(floor, ceiling, 2.9));
  EXPECT_TRUE(overlaps(floor, ceiling, 3.1));
  const Shape wall = Halfspace(Eigen::Vector3d::UnitX(), 0.0);
  EXPECT_TRUE(overlaps(floor, wall));
}

}  // namespace
}  // namespace clearance
