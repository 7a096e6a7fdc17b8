#include "clearance/kernels/capsule_capsule.h"

#include "support/named_case.h"

namespace clearance {
namespace {

using Eigen::Vector3d;
using testing::expect_case;

const Capsule kRod({-1, 0, 0}, {1, 0, 0}, 0.25);  // core along x from -1 to 1

TEST(CapsuleCapsule, SkewSeparated) {
  // Core along y at height z = 2, crossing above x = 0.5: gap 2 - 0.25 - 0.5.
  expect_case({"skew", kRod, Capsule({0.5, -1, 2}, {0.5, 1, 2}, 0.5), 1.25, Vector3d::UnitZ(), Vector3d(0.5, 0, 0.25),
               Vector3d(0.5, 0, 1.5)});
}

TEST(CapsuleCapsule, EndpointToEndpoint) {
  // Cores (-1..1, 0, 0) and from (4, 4, 0) onward: endpoints 5 m apart.
  expect_case({"endpoints", kRod, Capsule({4, 4, 0}, {7, 8, 0}, 0.75), 4.0, Vector3d(0.6, 0.8, 0),
               Vector3d(1.15, 0.2, 0), Vector3d(4 - 0.45, 4 - 0.6, 0)});
}

TEST(CapsuleCapsule, ParallelSeparated) {
  // Parallel cores 1 m apart, overlapping along x: closest points not unique,
  // the distance is.
  expect_case({"parallel", kRod, Capsule({0, 1, 0}, {3, 1, 0}, 0.25), 0.5, Vector3d::UnitY(), {}, {}});
}

TEST(CapsuleCapsule, PenetratingWithDisjointCores) {
  expect_case({"shallow", kRod, Capsule({0.5, -1, 0.4}, {0.5, 1, 0.4}, 0.25), -0.1, Vector3d::UnitZ(),
               Vector3d(0.5, 0, 0.25), Vector3d(0.5, 0, 0.15)});
}

TEST(CapsuleCapsule, CrossingCoresSeparateAlongThePlaneNormal) {
  // Cores cross at (0.5, 0, 0) in the plane z = 0: depth r_A + r_B along z,
  // signed from A's centre to B's centre (B's centre is at y = 0.5 > 0... the
  // centres differ in x and y only, so the tie picks +cross(d_A, d_B) = +z).
  expect_case({"crossing", kRod, Capsule({0.5, -1, 0}, {0.5, 2, 0}, 0.5), -0.75, Vector3d::UnitZ(),
               Vector3d(0.5, 0, 0.25), Vector3d(0.5, 0, -0.5)},
              20, /*ties_checked_unmoved_only=*/true);
}

TEST(CapsuleCapsule, TJunction) {
  // B's core starts on A's core: depth r_A + r_B, normal perpendicular to both.
  const SignedDistanceResult r = signed_distance(kRod, Capsule({0.3, 0, 0}, {0.3, 1, 0}, 0.1));
  EXPECT_NEAR(r.distance, -0.35, 1e-15);
  EXPECT_NEAR(std::abs(r.n_AB_W.z()), 1.0, 1e-15);
}

TEST(CapsuleCapsule, CollinearOverlapping) {
  // Cores on the same line, overlapping: depth r_A + r_B along a perpendicular.
  const SignedDistanceResult r = signed_distance(kRod, Capsule({0.5, 0, 0}, {2.5, 0, 0}, 0.1));
  EXPECT_NEAR(r.distance, -0.35, 1e-15);
  EXPECT_NEAR(r.n_AB_W.dot(Vector3d::UnitX()), 0.0, 1e-15);
  EXPECT_NEAR(r.n_AB_W.norm(), 1.0, 1e-15);
}

TEST(CapsuleCapsule, CollinearSeparated) {
  expect_case({"collinear-gap", kRod, Capsule({2, 0, 0}, {3, 0, 0}, 0.25), 0.5, Vector3d::UnitX(),
               Vector3d(1.25, 0, 0), Vector3d(1.75, 0, 0)});
}

TEST(CapsuleCapsule, ZeroLengthCoresAreSpheres) {
  expect_case({"points", Capsule({0, 0, 0}, {0, 0, 0}, 1.0), Capsule({0, 0, 3}, {0, 0, 3}, 1.0), 1.0, Vector3d::UnitZ(),
               Vector3d(0, 0, 1), Vector3d(0, 0, 2)});
  // Zero-length core on the other core: depth r_A + r_B.
  const SignedDistanceResult r = signed_distance(kRod, Capsule({0.2, 0, 0}, {0.2, 0, 0}, 0.5));
  EXPECT_NEAR(r.distance, -0.75, 1e-15);
  EXPECT_NEAR(r.n_AB_W.dot(Vector3d::UnitX()), 0.0, 1e-15);
}

TEST(CapsuleCapsule, NearlyParallelCrossingAbove) {
  // B lies in the plane z = 0.3 at angle θ to A's core in z = 0: the cores'
  // distance is 0.3 whatever θ, with the closest points ill-located along x.
  for (double angle : {1e-4, 1e-6, 1e-7, 1e-9}) {
    const Vector3d dir(std::cos(angle), std::sin(angle), 0.0);
    const Vector3d mid(0.1, 0.0, 0.3);
    expect_case({"nearly-parallel-" + std::to_string(angle), kRod, Capsule(mid - dir, mid + dir, 0.05), 0.0,
                 Vector3d::UnitZ(), {}, {}},
                // Moved, rounding of the inputs turns the true normal by up
                // to ε / θ: checked in the written pose only.
                20, /*ties_checked_unmoved_only=*/true);
  }
}

// A capsule far shorter than the other (1e-28 m, a point to it) sitting on
// the other's core end: every direction suits the point, but B's witness
// p_WB = end - r n is on B's surface only for n across B's core (by hand:
// the rim circle at the end). kernels_fuzzer found n across A's own core,
// B's witness then 0.32 m inside B.
TEST(CapsuleCapsule, PointLikeCapsuleOnTheOthersCoreEnd) {
  const Capsule point({1e-28, 3e-28, 0}, {2e-28, 1e-28, 0}, 0.0);
  const Capsule b({24, 0.5, 22.5}, {0, 0, 0}, 1.0);
  for (const bool swap : {false, true}) {
    const SignedDistanceResult r = swap ? signed_distance(b, point) : signed_distance(point, b);
    EXPECT_NEAR(r.distance, -1.0, 1e-15);
    EXPECT_NEAR(r.n_AB_W.norm(), 1.0, 1e-15);
    const Vector3d axis = (b.p_WP - b.p_WQ).normalized();
    const Vector3d on_b = swap ? r.p_WA : r.p_WB;
    EXPECT_NEAR(on_b.dot(axis), 0.0, 1e-14) << "B's witness on the rim at its end";
    EXPECT_NEAR(on_b.norm(), 1.0, 1e-14);
  }
}

TEST(CapsuleCapsule, IdenticalCapsules) {
  const SignedDistanceResult r = signed_distance(kRod, kRod);
  EXPECT_NEAR(r.distance, -0.5, 1e-15);
  EXPECT_NEAR(r.n_AB_W.dot(Vector3d::UnitX()), 0.0, 1e-15);
}

}  // namespace
}  // namespace clearance
