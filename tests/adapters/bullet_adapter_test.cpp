// Bullet adapter against hand-derived answers, replayed under rigid motions
// (a wrong capsule axis, a box margin left at Bullet's default or a swapped
// normal would each fail a case).

#include "clearance/adapters/bullet_adapter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

#include "support/allocation_counter.h"
#include "support/random_motion.h"

namespace clearance::bullet_adapter {
namespace {

using Eigen::Vector3d;

// GJK and EPA run to 1e-12 in Bullet's double build; on these unit-size
// configurations the answers are within 1e-9 m (distance, witnesses) and the
// normals within 1e-6 (EPA's face normal on curved cores is a chord).
constexpr double kDistanceTol = 1e-9;
constexpr double kNormalTol = 1e-6;

struct Case {
  std::string name;
  Shape a;
  Shape b;
  double distance;  ///< m, by hand
  std::optional<Vector3d> n_AB_W;
  std::optional<Vector3d> p_WA;
  std::optional<Vector3d> p_WB;
};

Eigen::Isometry3d pose(const Eigen::AngleAxisd& rotation, const Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = rotation.toRotationMatrix();
  X.translation() = p;
  return X;
}

std::vector<Case> cases() {
  const Eigen::AngleAxisd none(0.0, Vector3d::UnitZ());
  return {
      // Centres 3 apart along x, radii 1 and 0.5.
      {"sphere-sphere separated", Sphere(Vector3d::Zero(), 1.0), Sphere(Vector3d(3, 0, 0), 0.5), 1.5, Vector3d::UnitX(),
       Vector3d(1, 0, 0), Vector3d(2.5, 0, 0)},
      // Centres 1.2 apart: depth 0.3; deepest points at x = 1 (A) and 0.7 (B).
      {"sphere-sphere penetrating", Sphere(Vector3d::Zero(), 1.0), Sphere(Vector3d(1.2, 0, 0), 0.5), -0.3,
       Vector3d::UnitX(), Vector3d(1, 0, 0), Vector3d(0.7, 0, 0)},
      // Crossing segments 1 apart along z, radii 0.1 and 0.2.
      {"capsule-capsule crossing", Capsule(Vector3d(-1, 0, 0), Vector3d(1, 0, 0), 0.1),
       Capsule(Vector3d(0, -1, 1), Vector3d(0, 1, 1), 0.2), 0.7, Vector3d::UnitZ(), Vector3d(0, 0, 0.1),
       Vector3d(0, 0, 0.8)},
      // A tilted capsule's end cap against a sphere on its axis: |(1,1,1)| − 0.2.
      {"capsule end cap", Capsule(Vector3d::Zero(), Vector3d(1, 1, 1), 0.1), Sphere(Vector3d(2, 2, 2), 0.1),
       std::sqrt(3.0) - 0.2, Vector3d(1, 1, 1).normalized(), Vector3d(1, 1, 1) * (1 + 0.1 / std::sqrt(3.0)),
       Vector3d(2, 2, 2) - Vector3d(1, 1, 1) * (0.1 / std::sqrt(3.0))},
      // The sphere beside the middle of a tilted capsule: the axis direction
      // matters (a capsule mirrored along local x or y would be off).
      {"capsule side", Capsule(Vector3d(0, 0, 0), Vector3d(2, 0, 2), 0.25), Sphere(Vector3d(1 + 1, 0, 1 - 1), 0.5),
       std::sqrt(2.0) - 0.75, Vector3d(1, 0, -1).normalized(),
       Vector3d(1, 0, 1) + 0.25 * Vector3d(1, 0, -1).normalized(),
       Vector3d(2, 0, 0) - 0.5 * Vector3d(1, 0, -1).normalized()},
      // Box half extents (1, 2, 3) turned 90° about z: its x extent is 2.
      {"rotated box and sphere",
       Box(pose(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()), Vector3d::Zero()), Vector3d(1, 2, 3)),
       Sphere(Vector3d(3, 0, 0), 0.5), 0.5, Vector3d::UnitX(), Vector3d(2, 0, 0), Vector3d(2.5, 0, 0)},
      // A corner of the box against a sphere: Bullet's default 0.04 m margin
      // would round the corner and move the answer by 0.04 (√3 − 1) m.
      {"box corner and sphere", Box(pose(none, Vector3d::Zero()), Vector3d(1, 1, 1)), Sphere(Vector3d(2, 2, 2), 0.5),
       std::sqrt(3.0) - 0.5, Vector3d(1, 1, 1).normalized(), Vector3d(1, 1, 1),
       Vector3d(2, 2, 2) - 0.5 * Vector3d(1, 1, 1).normalized()},
      // Face to face, B turned about x (keeps its x extent): gap 1; the
      // witnesses are not unique.
      {"box-box face separated", Box(pose(none, Vector3d::Zero()), Vector3d(1, 1, 1)),
       Box(pose(Eigen::AngleAxisd(0.5, Vector3d::UnitX()), Vector3d(3, 0.2, 0.1)), Vector3d(1, 1, 1)), 1.0,
       Vector3d::UnitX(), std::nullopt, std::nullopt},
      // Unit cubes 1.5 apart along x: depth 0.5 along x (the y and z
      // overlaps, 2, are deeper).
      {"box-box face penetrating", Box(pose(none, Vector3d::Zero()), Vector3d(1, 1, 1)),
       Box(pose(none, Vector3d(1.5, 0.1, -0.2)), Vector3d(1, 1, 1)), -0.5, Vector3d::UnitX(), std::nullopt,
       std::nullopt},
      // A capsule whose segment lies inside the box, 0.1 below its top face:
      // the cores overlap (EPA), depth 0.1 + radius 0.05.
      {"capsule core inside box", Box(pose(none, Vector3d::Zero()), Vector3d(1, 1, 1)),
       Capsule(Vector3d(-0.5, 0, 0.9), Vector3d(0.5, 0, 0.9), 0.05), -0.15, Vector3d::UnitZ(), std::nullopt,
       std::nullopt},
  };
}

Shape moved(const Shape& s, const Eigen::Isometry3d& X) { return testing::transformed(s, X); }

void expect_answer(const Case& c, const SignedDistanceResult& r, const Eigen::Isometry3d& X) {
  EXPECT_NEAR(r.distance, c.distance, kDistanceTol);
  if (c.n_AB_W) {
    EXPECT_LE((r.n_AB_W - X.linear() * *c.n_AB_W).norm(), kNormalTol) << r.n_AB_W.transpose();
  }
  if (c.p_WA) {
    EXPECT_LE((r.p_WA - X * *c.p_WA).norm(), kDistanceTol) << r.p_WA.transpose();
  }
  if (c.p_WB) {
    EXPECT_LE((r.p_WB - X * *c.p_WB).norm(), kDistanceTol) << r.p_WB.transpose();
  }
  // Our invariant: p_WB − p_WA = distance · n_AB_W.
  EXPECT_LE((r.p_WB - r.p_WA - r.distance * r.n_AB_W).norm(), kDistanceTol);
}

TEST(BulletPair, HandDerivedCasesUnderMotions) {
  std::mt19937_64 rng(7);
  for (const Case& c : cases()) {
    for (int m = 0; m <= 10; ++m) {
      SCOPED_TRACE(c.name + ", motion " + std::to_string(m));
      const Eigen::Isometry3d X = m == 0 ? Eigen::Isometry3d::Identity() : testing::random_isometry(rng, 3.0);
      const BulletPair pair(moved(c.a, X), moved(c.b, X));
      {
        SCOPED_TRACE("btGjkEpaSolver2::SignedDistance");
        expect_answer(c, pair.signed_distance(), X);
      }
      {
        SCOPED_TRACE("btGjkPairDetector");
        expect_answer(c, pair.pair_detector(), X);
      }
    }
  }
}

// Swapping the shapes negates the normal and exchanges the witnesses.
TEST(BulletPair, SwappedOrder) {
  const Sphere a(Vector3d(0.1, 0.2, 0.3), 0.4);
  const Capsule b(Vector3d(1, -1, 0), Vector3d(1, 1, 0.5), 0.2);
  const SignedDistanceResult ab = BulletPair(a, b).signed_distance();
  const SignedDistanceResult ba = BulletPair(b, a).signed_distance();
  EXPECT_NEAR(ab.distance, ba.distance, kDistanceTol);
  EXPECT_LE((ab.n_AB_W + ba.n_AB_W).norm(), kNormalTol);
  EXPECT_LE((ab.p_WA - ba.p_WB).norm(), kDistanceTol);
}

// A zero-length capsule is mirrored as a sphere.
TEST(BulletPair, ZeroLengthCapsule) {
  const Capsule point_capsule(Vector3d(1, 1, 1), Vector3d(1, 1, 1), 0.5);
  const BulletPair pair(point_capsule, Sphere(Vector3d(1, 1, 3), 0.5));
  EXPECT_NEAR(pair.signed_distance().distance, 1.0, kDistanceTol);
  EXPECT_NEAR(pair.pair_detector().distance, 1.0, kDistanceTol);
}

// GJK and EPA (btGjkEpaSolver2 and btGjkPairDetector) keep their state on
// the stack: a query allocates nothing, apart or overlapping.
TEST(BulletPair, QueriesAllocateNothing) {
  const Box box(Eigen::Isometry3d::Identity(), Vector3d(1, 1, 1));
  const BulletPair overlapping(box, Capsule(Vector3d(-0.5, 0, 0.9), Vector3d(0.5, 0, 0.9), 0.05));
  const BulletPair apart(box, Sphere(Vector3d(3, 0.5, 0.2), 0.5));
  testing::g_allocations = 0;
  testing::g_counting = true;
  const SignedDistanceResult r[] = {overlapping.signed_distance(), overlapping.pair_detector(), apart.signed_distance(),
                                    apart.pair_detector()};
  testing::g_counting = false;
  EXPECT_EQ(testing::g_allocations.load(), 0);
  for (const SignedDistanceResult& x : r) EXPECT_TRUE(std::isfinite(x.distance));
}

TEST(BulletPair, RefusesHalfspacesAndInvalidShapes) {
  EXPECT_FALSE(is_supported(Shape(Halfspace())));
  EXPECT_TRUE(is_supported(Shape(Box())));
  EXPECT_THROW(BulletPair(Halfspace(), Sphere()), std::invalid_argument);
  EXPECT_THROW(BulletPair(Sphere(), Halfspace()), std::invalid_argument);
  Sphere bad;
  bad.radius = -1.0;
  try {
    BulletPair pair(bad, Sphere());
    ADD_FAILURE() << "a negative radius was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace clearance::bullet_adapter
