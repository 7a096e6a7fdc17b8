// Properties every kernel must have, checked on every pair type over random
// and degenerate configurations from the validation generators.
#include "clearance/kernels/signed_distance.h"

#include <gtest/gtest.h>

#include <algorithm>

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
  return std::string(validation::pair_type_name(type)) + " index " + std::to_string(index) + " family '" +
         pair.family + "'";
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
    EXPECT_LE(std::abs(static_cast<double>(validation::reference_point_signed_distance(pair.a, r.p_WA.cast<long double>()))), tol);
    EXPECT_LE(std::abs(static_cast<double>(validation::reference_point_signed_distance(pair.b, r.p_WB.cast<long double>()))), tol);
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

TEST_P(EveryPair, SwappingTheShapesMirrorsTheResult) {
  for (std::uint64_t i = 0; i < kPairsPerType; ++i) {
    const GeneratedPair pair = validation::generate_pair(GetParam(), kSeed, i);
    SCOPED_TRACE(describe(GetParam(), i, pair));
    const SignedDistanceResult ab = signed_distance(pair.a, pair.b);
    const SignedDistanceResult ba = signed_distance(pair.b, pair.a);
    EXPECT_NEAR(ab.distance, ba.distance, kRelativeTolerance * pair.scale);
    EXPECT_LE((ba.p_WB - ba.p_WA - ba.distance * ba.n_AB_W).norm(), kRelativeTolerance * pair.scale);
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

TEST_P(EveryPair, OverlapTestAgreesWithTheSign) {
  for (std::uint64_t i = 0; i < kPairsPerType; ++i) {
    const GeneratedPair pair = validation::generate_pair(GetParam(), kSeed, i);
    SCOPED_TRACE(describe(GetParam(), i, pair));
    const double d = signed_distance(pair.a, pair.b).distance;
    EXPECT_EQ(overlaps(pair.a, pair.b), d < 0.0);
    const double margin = 0.1 * pair.scale;
    EXPECT_EQ(overlaps(pair.a, pair.b, margin), d < margin);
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

INSTANTIATE_TEST_SUITE_P(AllPairTypes, EveryPair, ::testing::ValuesIn(validation::kAllPairTypes),
                         [](const auto& info) {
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
