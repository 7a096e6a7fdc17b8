#include "clearance/kernels/sphere_capsule.h"

#include <random>
#include <string>

#include "support/named_case.h"
#include "support/random_motion.h"

namespace clearance {
namespace {

using Eigen::Vector3d;
using testing::expect_case;

const Capsule kRod({-1, 0, 0}, {1, 0, 0}, 0.25);  // core along x from -1 to 1

TEST(SphereCapsule, BesideTheCore) {
  // Centre 2 m above the core's interior: gap 2 - 0.5 - 0.25.
  expect_case({"beside", Sphere({0.3, 2, 0}, 0.5), kRod, 1.25, Vector3d(0, -1, 0), Vector3d(0.3, 1.5, 0),
               Vector3d(0.3, 0.25, 0)});
}

TEST(SphereCapsule, BeyondAnEndpoint) {
  // Centre at (4, 4, 0): closest core point is the endpoint (1, 0, 0), 5 m away.
  expect_case({"beyond-endpoint", Sphere({4, 4, 0}, 1.0), kRod, 5.0 - 1.25, Vector3d(-0.6, -0.8, 0),
               Vector3d(4 - 0.6, 4 - 0.8, 0), Vector3d(1 + 0.15, 0.2, 0)});
}

TEST(SphereCapsule, Penetrating) {
  expect_case({"penetrating", Sphere({0, 0.5, 0}, 0.5), kRod, -0.25, Vector3d(0, -1, 0), Vector3d(0, 0, 0),
               Vector3d(0, 0.25, 0)});
}

TEST(SphereCapsule, CentreANanometreFromALongCoreGetsAPerpendicularNormal) {
  // 1e-9 m off a 100 m core, 80 m from its start, under random rigid
  // motions: the rounding along the core (~1e-14 m) would tilt the normal by
  // ~1e-5 rad unless it is removed. The motion's own rounding moves the true
  // normal as much, so what is checked is what holds whatever the rounding:
  // the normal is perpendicular to the core, the witnesses lie on the
  // surfaces, and the distance is 1e-9 - 0.75 m.
  std::mt19937_64 rng(20261222);
  for (int m = 0; m < 50; ++m) {
    SCOPED_TRACE("motion " + std::to_string(m));
    const Eigen::Isometry3d X = testing::random_isometry(rng, 10.0);
    const Capsule rod(X * Vector3d(-50, 0, 0), X * Vector3d(50, 0, 0), 0.25);
    const Sphere ball(X * Vector3d(30, 1e-9, 0), 0.5);
    const SignedDistanceResult r = signed_distance(ball, rod);
    const Vector3d axis = (rod.p_WQ - rod.p_WP).normalized();
    EXPECT_NEAR(r.distance, 1e-9 - 0.75, 1e-12);
    EXPECT_LE(std::abs(r.n_AB_W.dot(axis)), 1e-12);
    const Vector3d from_core = (r.p_WB - rod.p_WP) - (r.p_WB - rod.p_WP).dot(axis) * axis;
    EXPECT_NEAR(from_core.norm(), rod.radius, 1e-12);
    EXPECT_NEAR((r.p_WA - ball.p_WC).norm(), ball.radius, 1e-12);
  }
}

TEST(SphereCapsule, CentreOnTheCore) {
  // Depth r_A + r_B along a fixed perpendicular of the core: only the value
  // and the invariant are hand-derived.
  expect_case({"centre-on-core", Sphere({0.4, 0, 0}, 0.5), kRod, -0.75, {}, {}, {}});
  const SignedDistanceResult r = signed_distance(Sphere({0.4, 0, 0}, 0.5), kRod);
  EXPECT_NEAR(r.n_AB_W.dot(Vector3d::UnitX()), 0.0, 1e-15);
}

TEST(SphereCapsule, ZeroLengthCoreIsASphere) {
  // Same answer as sphere-sphere with centres 3 m apart.
  expect_case({"zero-length", Sphere({0, 0, 0}, 1.0), Capsule({0, 3, 0}, {0, 3, 0}, 0.5), 1.5, Vector3d::UnitY(),
               Vector3d(0, 1, 0), Vector3d(0, 2.5, 0)});
}

TEST(SphereCapsule, ZeroLengthCoreOnTheCentreUsesWorldZ) {
  expect_case({"zero-length-coincident", Sphere({1, 1, 1}, 1.0), Capsule({1, 1, 1}, {1, 1, 1}, 0.5), -1.5,
               Vector3d::UnitZ(), Vector3d(1, 1, 2), Vector3d(1, 1, 0.5)},
              20, /*ties_checked_unmoved_only=*/true);
}

}  // namespace
}  // namespace clearance
