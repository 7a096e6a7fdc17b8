// libccd adapter against hand-derived answers.

#include "clearance/adapters/ccd_adapter.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace clearance::ccd_adapter {
namespace {

using Eigen::Vector3d;

// Support mappings are a few flops: exact up to rounding.
constexpr double kSupportTol = 1e-14;
// EPA stops at kEpaTolerance on a squared gap: on unit-size curved shapes
// the depth is within 1e-6 m and the direction within 1e-3 (measured 2.6e-7
// and 1e-4 orders); MPR is tighter.
constexpr double kCurvedDepthTol = 1e-6;
constexpr double kCurvedDirectionTol = 1e-3;
// On polytopes EPA terminates on an exact face.
constexpr double kPolytopeTol = 1e-9;

TEST(CcdSupport, Sphere) {
  const Sphere s(Vector3d(1, 2, 3), 0.5);
  EXPECT_LT((support(s, Vector3d(0, 0, 2)) - Vector3d(1, 2, 3.5)).norm(), kSupportTol);
  EXPECT_LT((support(s, Vector3d(-3, 4, 0)) - Vector3d(1 - 0.3, 2 + 0.4, 3)).norm(), kSupportTol);
  EXPECT_LT((support(s, Vector3d::Zero()) - s.p_WC).norm(), kSupportTol);
}

TEST(CcdSupport, Capsule) {
  const Capsule c(Vector3d(0, 0, 0), Vector3d(2, 0, 0), 0.25);
  EXPECT_LT((support(c, Vector3d(1, 0, 0)) - Vector3d(2.25, 0, 0)).norm(), kSupportTol);
  EXPECT_LT((support(c, Vector3d(-1, 0, 0)) - Vector3d(-0.25, 0, 0)).norm(), kSupportTol);
  // Perpendicular direction: tie, endpoint P.
  EXPECT_LT((support(c, Vector3d(0, 5, 0)) - Vector3d(0, 0.25, 0)).norm(), kSupportTol);
}

TEST(CcdSupport, RotatedBox) {
  // 90° about z: box x extent (1) along W's y, y extent (0.5) along −x.
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Vector3d(1, 1, 1);
  X_WB.linear() = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()).toRotationMatrix();
  const Box b(X_WB, Vector3d(1.0, 0.5, 0.25));
  EXPECT_LT((support(b, Vector3d(1, 1, 1)) - Vector3d(1.5, 2, 1.25)).norm(), kSupportTol);
  EXPECT_LT((support(b, Vector3d(-1, -1, -1)) - Vector3d(0.5, 0, 0.75)).norm(), kSupportTol);
}

TEST(CcdSupport, HalfspaceNotSupported) {
  const Halfspace h;
  EXPECT_FALSE(is_supported(h));
  EXPECT_FALSE(support(Shape(h), Vector3d::UnitX()).has_value());
  EXPECT_FALSE(centre(Shape(h)).has_value());
  EXPECT_TRUE(is_supported(Shape(Sphere())));
  EXPECT_THROW(CcdPair(h, Sphere()), std::invalid_argument);
  EXPECT_THROW(CcdPair(Sphere(), h), std::invalid_argument);
}

// Overlapping spheres: centres 1.5 apart along u, radii 1 and 1 → depth 0.5;
// B must move along +u to separate; deepest points c + u (on A) and
// c + 0.5 u (on B), midpoint c + 0.75 u.
TEST(CcdPair, OverlappingSpheres) {
  const Vector3d u = Vector3d(2, -1, 2) / 3.0;
  const Vector3d c(0.5, 1.5, -2);
  const CcdPair pair(Sphere(c, 1.0), Sphere(c + 1.5 * u, 1.0));
  EXPECT_TRUE(pair.gjk_intersect());
  for (const auto& [name, p] :
       {std::pair{"gjk/epa", pair.gjk_penetration()}, std::pair{"mpr", pair.mpr_penetration()}}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(p.intersect);
    EXPECT_NEAR(p.depth, 0.5, kCurvedDepthTol);
    EXPECT_NEAR(p.direction.norm(), 1.0, 1e-12);
    EXPECT_LT((p.direction - u).norm(), kCurvedDirectionTol) << p.direction.transpose();
    EXPECT_LT((p.position - (c + 0.75 * u)).norm(), kCurvedDirectionTol) << p.position.transpose();
  }
}

// Axis-aligned unit cubes (half extent 1), B offset (1.8, 0.5, 0): overlaps
// 0.2 in x, 1.5 in y, 2 in z → depth 0.2 along +x.
TEST(CcdPair, OverlappingBoxes) {
  const Box a(Eigen::Isometry3d::Identity(), Vector3d::Ones());
  const Box b(Eigen::Isometry3d(Eigen::Translation3d(1.8, 0.5, 0)), Vector3d::Ones());
  const CcdPair pair(a, b);
  EXPECT_TRUE(pair.gjk_intersect());
  const CcdPair::Penetration p = pair.gjk_penetration();
  ASSERT_TRUE(p.intersect);
  EXPECT_NEAR(p.depth, 0.2, kPolytopeTol);
  EXPECT_LT((p.direction - Vector3d::UnitX()).norm(), kPolytopeTol) << p.direction.transpose();
  // The position is not unique for a face contact; no check.
}

// Capsule lying across a sphere: segment on the x axis radius 0.5, sphere
// radius 1 centred 1.2 above → depth 0.3 along +z.
TEST(CcdPair, CapsuleSphere) {
  const CcdPair pair(Capsule(Vector3d(-2, 0, 0), Vector3d(2, 0, 0), 0.5), Sphere(Vector3d(0.3, 0, 1.2), 1.0));
  EXPECT_TRUE(pair.gjk_intersect());
  for (const auto& [name, p] :
       {std::pair{"gjk/epa", pair.gjk_penetration()}, std::pair{"mpr", pair.mpr_penetration()}}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(p.intersect);
    EXPECT_NEAR(p.depth, 0.3, kCurvedDepthTol);
    EXPECT_LT((p.direction - Vector3d::UnitZ()).norm(), kCurvedDirectionTol) << p.direction.transpose();
  }
}

TEST(CcdPair, SeparatedReportsNoIntersection) {
  const CcdPair pair(Sphere(Vector3d::Zero(), 1.0),
                     Box(Eigen::Isometry3d(Eigen::Translation3d(3, 0, 0)), Vector3d::Ones()));
  EXPECT_FALSE(pair.gjk_intersect());
  for (const CcdPair::Penetration& p : {pair.gjk_penetration(), pair.mpr_penetration()}) {
    EXPECT_FALSE(p.intersect);
    EXPECT_TRUE(std::isnan(p.depth));
    EXPECT_TRUE(p.direction.array().isNaN().all());
  }
}

}  // namespace
}  // namespace clearance::ccd_adapter
