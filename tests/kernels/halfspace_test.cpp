// Sphere, capsule and box against a half-space.
#include "clearance/kernels/box_halfspace.h"
#include "clearance/kernels/capsule_halfspace.h"
#include "clearance/kernels/sphere_halfspace.h"

#include "support/named_case.h"

namespace clearance {
namespace {

using Eigen::Vector3d;
using testing::axis_box;
using testing::expect_case;

const Halfspace kFloor(Vector3d::UnitZ(), 0.0);  // z <= 0

TEST(SphereHalfspace, AboveTouchingAndSunk) {
  expect_case({"above", Sphere({1, 2, 3}, 1.0), kFloor, 2.0, Vector3d(0, 0, -1), Vector3d(1, 2, 2), Vector3d(1, 2, 0)});
  expect_case({"touching", Sphere({1, 2, 1}, 1.0), kFloor, 0.0, Vector3d(0, 0, -1), Vector3d(1, 2, 0), Vector3d(1, 2, 0)});
  expect_case({"sunk", Sphere({1, 2, -0.5}, 1.0), kFloor, -1.5, Vector3d(0, 0, -1), Vector3d(1, 2, -1.5),
               Vector3d(1, 2, 0)});
}

TEST(SphereHalfspace, OffsetIsADistanceAlongTheUnitNormal) {
  // Normal (0, 0, 2) normalises to +z; offset 1 puts the boundary at z = 1.
  expect_case({"offset", Sphere({0, 0, 3}, 0.5), Halfspace({0, 0, 2}, 1.0), 1.5, Vector3d(0, 0, -1), Vector3d(0, 0, 2.5),
               Vector3d(0, 0, 1)});
}

TEST(CapsuleHalfspace, TiltedAndParallel) {
  expect_case({"tilted", Capsule({0, 0, 1}, {1, 0, 3}, 0.25), kFloor, 0.75, Vector3d(0, 0, -1), Vector3d(0, 0, 0.75),
               Vector3d(0, 0, 0)});
  // Parallel core: the witnesses are at the core's midpoint.
  expect_case({"parallel", Capsule({-1, 0, 0.2}, {1, 0, 0.2}, 0.5), kFloor, -0.3, Vector3d(0, 0, -1),
               Vector3d(0, 0, -0.3), Vector3d(0, 0, 0)},
              20, /*ties_checked_unmoved_only=*/true);
}

TEST(BoxHalfspace, VertexEdgeAndFaceDown) {
  // Half extents (1, 0.5, 0.5) rotated 45 deg about x: the lowest points form
  // the edge along x at z = 2 - 0.5 * sqrt(2); the witness is its midpoint.
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI / 4, Vector3d::UnitX()).toRotationMatrix();
  X.translation() = Vector3d(0, 0, 2);
  expect_case({"edge-down", Box(X, {1, 0.5, 0.5}), kFloor, 2 - 0.5 * std::sqrt(2.0), Vector3d(0, 0, -1),
               Vector3d(0, 0, 2 - 0.5 * std::sqrt(2.0)), Vector3d(0, 0, 0)},
              20, /*ties_checked_unmoved_only=*/true);
  // Face down: witness at the face centre.
  expect_case({"face-down", axis_box({1, 1, 0.2}, {1, 0.5, 0.25}), kFloor, -0.05, Vector3d(0, 0, -1),
               Vector3d(1, 1, -0.05), Vector3d(1, 1, 0)},
              20, /*ties_checked_unmoved_only=*/true);
}

}  // namespace
}  // namespace clearance
