// Sphere, capsule and box against a half-space.
#include <cmath>
#include <string>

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
  expect_case(
      {"touching", Sphere({1, 2, 1}, 1.0), kFloor, 0.0, Vector3d(0, 0, -1), Vector3d(1, 2, 0), Vector3d(1, 2, 0)});
  expect_case(
      {"sunk", Sphere({1, 2, -0.5}, 1.0), kFloor, -1.5, Vector3d(0, 0, -1), Vector3d(1, 2, -1.5), Vector3d(1, 2, 0)});
}

TEST(SphereHalfspace, OffsetIsADistanceAlongTheUnitNormal) {
  // Normal (0, 0, 2) normalises to +z; offset 1 puts the boundary at z = 1.
  expect_case({"offset", Sphere({0, 0, 3}, 0.5), Halfspace({0, 0, 2}, 1.0), 1.5, Vector3d(0, 0, -1),
               Vector3d(0, 0, 2.5), Vector3d(0, 0, 1)});
}

TEST(CapsuleHalfspace, TiltedAndParallel) {
  expect_case({"tilted", Capsule({0, 0, 1}, {1, 0, 3}, 0.25), kFloor, 0.75, Vector3d(0, 0, -1), Vector3d(0, 0, 0.75),
               Vector3d(0, 0, 0)});
  // Parallel core: the witnesses are at the core's midpoint.
  expect_case({"parallel", Capsule({-1, 0, 0.2}, {1, 0, 0.2}, 0.5), kFloor, -0.3, Vector3d(0, 0, -1),
               Vector3d(0, 0, -0.3), Vector3d(0, 0, 0)},
              20, /*ties_checked_unmoved_only=*/false);
}

TEST(BoxHalfspace, VertexEdgeAndFaceDown) {
  // Half extents (1, 0.5, 0.5) rotated 45 deg about x: the lowest points form
  // the edge along x at z = 2 - 0.5 * sqrt(2); the witness is its midpoint.
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI / 4, Vector3d::UnitX()).toRotationMatrix();
  X.translation() = Vector3d(0, 0, 2);
  expect_case({"edge-down", Box(X, {1, 0.5, 0.5}), kFloor, 2 - 0.5 * std::sqrt(2.0), Vector3d(0, 0, -1),
               Vector3d(0, 0, 2 - 0.5 * std::sqrt(2.0)), Vector3d(0, 0, 0)},
              20, /*ties_checked_unmoved_only=*/false);
  // Face down: witness at the face centre.
  expect_case({"face-down", axis_box({1, 1, 0.2}, {1, 0.5, 0.25}), kFloor, -0.05, Vector3d(0, 0, -1),
               Vector3d(1, 1, -0.05), Vector3d(1, 1, 0)},
              20, /*ties_checked_unmoved_only=*/false);
}

// A forearm lying on a table at a yaw: the core is parallel to the plane only
// to rounding, and a further 1e-16 rad tilt either way must not move the
// witnesses from the core's midpoint (hand algebra) to an end.
TEST(CapsuleHalfspace, ParallelToRoundingWitnessAtMidpoint) {
  for (double yaw : {0.3, 1.1, 2.5}) {
    for (double tilt : {-1e-16, 0.0, 1e-16, 3e-15}) {
      SCOPED_TRACE("yaw " + std::to_string(yaw) + " tilt " + std::to_string(tilt));
      const Vector3d half = 0.4 * Vector3d(std::cos(yaw), std::sin(yaw), tilt);
      const Vector3d mid(0.7, -0.2, 0.05);
      const Capsule forearm(mid - half, mid + half, 0.04);
      const SignedDistanceResult r = signed_distance(forearm, kFloor);
      const double tol = 1e-15;  // rounding of coordinates of about 1 m
      EXPECT_NEAR(r.distance, 0.05 - 0.04 - 0.4 * std::abs(tilt), tol);
      EXPECT_LT((r.p_WA - Vector3d(0.7, -0.2, 0.01)).norm(), tol);
      // p_WB = p_WA + distance · n_AB_W: off the plane by the tied height.
      EXPECT_LT((r.p_WB - Vector3d(0.7, -0.2, 0.0)).norm(), tol + 0.4 * std::abs(tilt));
    }
  }
}

// A box face parallel to the plane only to rounding: the witness stays at
// the face centre (hand algebra) under a 1e-16 rad tilt about any yaw.
TEST(BoxHalfspace, FaceParallelToRoundingWitnessAtFaceCentre) {
  for (double yaw : {0.3, 1.1, 2.5}) {
    for (double tilt : {-1e-16, 0.0, 1e-16}) {
      SCOPED_TRACE("yaw " + std::to_string(yaw) + " tilt " + std::to_string(tilt));
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() =
          (Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) * Eigen::AngleAxisd(tilt, Vector3d::UnitX())).toRotationMatrix();
      X.translation() = Vector3d(0.4, 0.2, 0.3);
      const SignedDistanceResult r = signed_distance(Box(X, {0.5, 0.25, 0.2}), kFloor);
      const double tol = 1e-15;  // rounding of coordinates of about 1 m
      EXPECT_NEAR(r.distance, 0.1, tol);
      EXPECT_LT((r.p_WA - Vector3d(0.4, 0.2, 0.1)).norm(), tol);
      EXPECT_LT((r.p_WB - Vector3d(0.4, 0.2, 0.0)).norm(), tol);
    }
  }
}

}  // namespace
}  // namespace clearance
