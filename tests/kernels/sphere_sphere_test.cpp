#include "clearance/kernels/sphere_sphere.h"

#include "support/named_case.h"

namespace clearance {
namespace {

using Eigen::Vector3d;
using testing::expect_case;

TEST(SphereSphere, Separated) {
  // Centres 5 m apart along (3, 4, 0); radii 1 and 1.5: gap 2.5 m.
  expect_case({"separated", Sphere({0, 0, 0}, 1.0), Sphere({3, 4, 0}, 1.5), 2.5, Vector3d(0.6, 0.8, 0),
               Vector3d(0.6, 0.8, 0), Vector3d(3 - 0.9, 4 - 1.2, 0)});
}

TEST(SphereSphere, Penetrating) {
  // Centres 1 m apart, radii 1 and 0.5: depth 0.5 m.
  expect_case({"penetrating", Sphere({0, 0, 0}, 1.0), Sphere({1, 0, 0}, 0.5), -0.5, Vector3d::UnitX(),
               Vector3d(1, 0, 0), Vector3d(0.5, 0, 0)});
}

TEST(SphereSphere, Touching) {
  expect_case({"touching", Sphere({0, 0, 0}, 1.0), Sphere({0, 2, 0}, 1.0), 0.0, Vector3d::UnitY(), Vector3d(0, 1, 0),
               Vector3d(0, 1, 0)});
}

TEST(SphereSphere, CoincidentCentresUseWorldZ) {
  // Documented fallback: normal +z of the world, depth the sum of the radii.
  expect_case({"coincident", Sphere({1, 2, 3}, 1.0), Sphere({1, 2, 3}, 0.25), -1.25, Vector3d::UnitZ(),
               Vector3d(1, 2, 4), Vector3d(1, 2, 2.75)},
              20, /*ties_checked_unmoved_only=*/true);
}

TEST(SphereSphere, PointsAreSpheresOfRadiusZero) {
  expect_case({"points", Sphere({0, 0, 0}, 0.0), Sphere({0, 0, 2}, 0.0), 2.0, Vector3d::UnitZ(), Vector3d::Zero(),
               Vector3d(0, 0, 2)});
}

}  // namespace
}  // namespace clearance
