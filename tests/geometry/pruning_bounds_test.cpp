// The broad-phase prune tests (geometry/aabb.h, geometry/bounding_sphere.h)
// for bounds whose squares underflow: touching or overlapping shapes must
// pass against any positive bound, however small. Hand-derived cases.

#include <gtest/gtest.h>

#include "clearance/geometry/aabb.h"
#include "clearance/geometry/bounding_sphere.h"

namespace clearance {
namespace {

TEST(PruningBounds, TouchingBoxesPassTinyPositiveBounds) {
  const Aabb a{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)};
  const Aabb overlapping{Eigen::Vector3d(0.5, 0.5, 0.5), Eigen::Vector3d(2, 2, 2)};
  for (const double bound : {1.0, 1e-100, 1e-160, 6.7282563200664561e-287, 4.9e-324}) {
    EXPECT_TRUE(may_be_closer_than(a, overlapping, bound)) << bound;
    EXPECT_TRUE(may_be_within(a, overlapping, bound)) << bound;
  }
  EXPECT_TRUE(may_be_closer_than(a, overlapping, -0.1));  // penetration bound: the boxes touch
  // Squared gaps near the bottom of the double range: a gap of 1e-161 m
  // (g2 = 1e-322) is below a bound of 1e-160 m, a gap of 2e-160 m
  // (g2 = 4e-320) is not.
  EXPECT_TRUE(gap_may_be_closer_than(1e-322, 1e-160));
  EXPECT_FALSE(gap_may_be_closer_than(4e-320, 1e-160));
  const Aabb apart{Eigen::Vector3d(1 + 1e-15, 0, 0), Eigen::Vector3d(2, 1, 1)};
  EXPECT_TRUE(may_be_closer_than(a, apart, 1e-14));
  EXPECT_FALSE(may_be_closer_than(a, apart, 1e-16));
}

TEST(PruningBounds, CoincidentBallsPassTinyReach) {
  const BoundingSphere tiny{Eigen::Vector3d(1, 2, 3), 1e-200};
  EXPECT_TRUE(may_be_closer_than(tiny, tiny, 1e-200));  // centres coincide: distance -2e-200
  const Capsule point_capsule(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 3), 0.0);
  EXPECT_TRUE(may_be_closer_than(point_capsule, tiny, 1e-250));
  const BoundingSphere far{Eigen::Vector3d(1, 2, 4), 1e-200};
  EXPECT_FALSE(may_be_closer_than(tiny, far, 1e-200));  // 1 m apart
}

}  // namespace
}  // namespace clearance
