#include "clearance/kernels/sphere_box.h"

#include "support/named_case.h"

namespace clearance {
namespace {

using Eigen::Vector3d;
using testing::axis_box;
using testing::expect_case;

const Box kBox = axis_box({0, 0, 0}, {1.0, 0.5, 0.25});

TEST(SphereBox, FacingAFace) {
  expect_case({"face", Sphere({3, 0.1, 0.1}, 0.5), kBox, 1.5, Vector3d(-1, 0, 0), Vector3d(2.5, 0.1, 0.1),
               Vector3d(1, 0.1, 0.1)});
}

TEST(SphereBox, FacingAnEdge) {
  // Centre (2, 1.5, 0): closest box point is on the edge (1, 0.5, z=0); offset (1, 1, 0).
  const double s = std::sqrt(0.5);
  expect_case({"edge", Sphere({2, 1.5, 0}, 0.5), kBox, std::sqrt(2.0) - 0.5, Vector3d(-s, -s, 0),
               Vector3d(2 - 0.5 * s, 1.5 - 0.5 * s, 0), Vector3d(1, 0.5, 0)});
}

TEST(SphereBox, FacingACorner) {
  // Offset (2, 2, 1) from the corner (1, 0.5, 0.25): 3 m.
  expect_case({"corner", Sphere({3, 2.5, 1.25}, 1.0), kBox, 2.0, Vector3d(-2, -2, -1) / 3.0,
               Vector3d(3 - 2.0 / 3, 2.5 - 2.0 / 3, 1.25 - 1.0 / 3), Vector3d(1, 0.5, 0.25)});
}

TEST(SphereBox, CentreInsideNearestFace) {
  // Centre (0.2, 0, 0.1): nearest face is +z at 0.15 m; depth 0.15 + 0.3.
  expect_case({"inside", Sphere({0.2, 0, 0.1}, 0.3), kBox, -0.45, Vector3d(0, 0, -1), Vector3d(0.2, 0, -0.2),
               Vector3d(0.2, 0, 0.25)});
}

TEST(SphereBox, CentreAtTheBoxCentre) {
  // Nearest faces are +-z (0.25 m); the tie goes to the + side.
  expect_case({"centre", Sphere({0, 0, 0}, 0.1), kBox, -0.35, Vector3d(0, 0, -1), Vector3d(0, 0, -0.1),
               Vector3d(0, 0, 0.25)},
              20, /*ties_checked_unmoved_only=*/true);
}

TEST(SphereBox, CentreOnAnEdgeUsesTheMeanFaceNormal) {
  // Centre on the edge x = 1, y = 0.5: normal minus the mean of +x and +y.
  const double s = std::sqrt(0.5);
  expect_case({"on-edge", Sphere({1, 0.5, 0.1}, 0.2), kBox, -0.2, Vector3d(-s, -s, 0),
               Vector3d(1 - 0.2 * s, 0.5 - 0.2 * s, 0.1), Vector3d(1, 0.5, 0.1)},
              20, /*ties_checked_unmoved_only=*/true);
}

TEST(SphereBox, PointOnACorner) {
  const double s = 1.0 / std::sqrt(3.0);
  expect_case({"on-corner", Sphere({-1, 0.5, -0.25}, 0.0), kBox, 0.0, Vector3d(s, -s, s), Vector3d(-1, 0.5, -0.25),
               Vector3d(-1, 0.5, -0.25)},
              20, /*ties_checked_unmoved_only=*/true);
}

TEST(SphereBox, ZeroExtentBox) {
  // A 2 x 1 rectangle in z = 0; the sphere sits on it, centre 0.1 m above.
  expect_case({"flat-box-above", Sphere({0.3, 0.2, 0.1}, 0.3), axis_box({0, 0, 0}, {1, 0.5, 0}), -0.2,
               Vector3d(0, 0, -1), Vector3d(0.3, 0.2, -0.2), Vector3d(0.3, 0.2, 0)});
  // Centre in the rectangle's plane: on its two z faces; the + side is taken.
  expect_case({"flat-box-in-plane", Sphere({0.3, 0.2, 0}, 0.3), axis_box({0, 0, 0}, {1, 0.5, 0}), -0.3,
               Vector3d(0, 0, -1), Vector3d(0.3, 0.2, -0.3), Vector3d(0.3, 0.2, 0)},
              20, /*ties_checked_unmoved_only=*/true);
}

}  // namespace
}  // namespace clearance
