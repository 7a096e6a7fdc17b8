// FCL adapter against hand-derived answers. Only separated or touching pairs
// are sent through fcl::distance here: FCL's signed path can crash on
// penetrating ones (those are exercised through the pool, fcl_pool_test).

#include "clearance/adapters/fcl_adapter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace clearance::fcl_adapter {
namespace {

using Eigen::Vector3d;

// FCL's closed forms (sphere–sphere, sphere–capsule, capsule–capsule,
// sphere–box) are exact up to rounding of a few operations.
constexpr double kClosedFormTol = 1e-12;
// The libccd signed path is GJK stopped at distance_tolerance 1e-9: the
// distance is that close, but on curved surfaces the witnesses are only
// within about sqrt(1e-9 · scale) (measured up to 3e-5 m here).
constexpr double kGjkDistanceTol = 1e-8;
constexpr double kGjkWitnessTol = 1e-4;

struct Mode {
  const char* name;
  Solver solver;
  bool signed_distance;
  double distance_tol;
  double witness_tol;
};
const std::vector<Mode> kUnsignedModes = {
    {"libccd unsigned", Solver::kLibccd, false, kClosedFormTol, 10 * kClosedFormTol},
    {"indep unsigned", Solver::kIndep, false, kClosedFormTol, 10 * kClosedFormTol}};
const std::vector<Mode> kAllModes = {{"libccd unsigned", Solver::kLibccd, false, kClosedFormTol, 10 * kClosedFormTol},
                                     {"indep unsigned", Solver::kIndep, false, kClosedFormTol, 10 * kClosedFormTol},
                                     {"libccd signed", Solver::kLibccd, true, kGjkDistanceTol, kGjkWitnessTol}};

struct Expected {
  double distance;
  Vector3d p_WA;
  Vector3d p_WB;
  Vector3d n_AB_W;
};

void expect_result(const SignedDistanceResult& r, const Expected& e, const Mode& m, const std::string& what) {
  SCOPED_TRACE(what + " / " + m.name);
  EXPECT_NEAR(r.distance, e.distance, m.distance_tol);
  EXPECT_LT((r.p_WA - e.p_WA).norm(), m.witness_tol) << r.p_WA.transpose();
  EXPECT_LT((r.p_WB - e.p_WB).norm(), m.witness_tol) << r.p_WB.transpose();
  EXPECT_LT((r.n_AB_W - e.n_AB_W).norm(), m.witness_tol) << r.n_AB_W.transpose();
}

void check_all_modes(const Shape& a, const Shape& b, const Expected& e, const std::vector<Mode>& modes,
                     const std::string& name) {
  FclPair pair(a, b);
  FclPair reverse(b, a);
  const Expected swapped{e.distance, e.p_WB, e.p_WA, -e.n_AB_W};
  for (const Mode& m : modes) {
    expect_result(pair.distance(m.solver, m.signed_distance), e, m, name);
    expect_result(reverse.distance(m.solver, m.signed_distance), swapped, m, name + " reversed");
    // A second call must not see the first one's result.
    expect_result(pair.distance(m.solver, m.signed_distance), e, m, name + " again");
  }
  EXPECT_FALSE(pair.collide()) << name;
}

TEST(FclAdapter, SphereSphereSeparated) {
  // Centres 3.5 apart along u, radii 1 and 0.5: gap 2.
  const Vector3d u = Vector3d(2.0, -1.0, 2.0) / 3.0;
  const Vector3d c(0.3, -0.7, 1.1);
  const Sphere a(c, 1.0);
  const Sphere b(c + 3.5 * u, 0.5);
  check_all_modes(a, b, {2.0, c + u, c + 3.0 * u, u}, kAllModes, "sphere-sphere");
}

TEST(FclAdapter, CapsuleFullLengthAlongAxis) {
  // Segment length 2 on the z axis, radius 0.5; sphere of radius 0.5 at
  // z = 3 on the axis. With FULL length the cap ends at z = 1.5: gap 1.
  // (A half-length reading would put it at z = 2.5 and give 0.)
  const Capsule cap(Vector3d(0, 0, -1), Vector3d(0, 0, 1), 0.5);
  const Sphere s(Vector3d(0, 0, 3), 0.5);
  check_all_modes(cap, s, {1.0, Vector3d(0, 0, 1.5), Vector3d(0, 0, 2.5), Vector3d::UnitZ()}, kAllModes, "capsule z");
}

TEST(FclAdapter, CapsuleArbitraryAxis) {
  // Segment P–Q of length 2 along u = (1,1,1)/√3; sphere radius 0.25 on the
  // axis 2 beyond Q: gap 2 − 0.5 − 0.25 = 1.25. The reverse segment (Q–P)
  // must give the same answer (antiparallel pose).
  const Vector3d u = Vector3d::Ones().normalized();
  const Vector3d p(1, 2, 3);
  const Vector3d q = p + 2.0 * u;
  const Sphere s(q + 2.0 * u, 0.25);
  const Expected e{1.25, q + 0.5 * u, q + 1.75 * u, u};
  check_all_modes(Capsule(p, q, 0.5), s, e, kAllModes, "capsule P-Q");
  check_all_modes(Capsule(q, p, 0.5), s, e, kAllModes, "capsule Q-P");
  // Beside the midpoint, perpendicular w to u: gap 1 − 0.5 − 0.25.
  const Vector3d w = Vector3d(1, -1, 0).normalized();
  const Vector3d m = p + u;
  check_all_modes(Capsule(p, q, 0.5), Sphere(m + w, 0.25), {0.25, m + 0.5 * w, m + 0.75 * w, w}, kAllModes,
                  "capsule side");
}

TEST(FclAdapter, CapsuleDownwardAxis) {
  // Segment pointing along −z (the antiparallel case of the pose).
  const Capsule cap(Vector3d(0, 0, 1), Vector3d(0, 0, -1), 0.5);
  const Sphere s(Vector3d(0, 0, -3), 0.5);
  check_all_modes(cap, s, {1.0, Vector3d(0, 0, -1.5), Vector3d(0, 0, -2.5), -Vector3d::UnitZ()}, kAllModes,
                  "capsule -z");
}

TEST(FclAdapter, ZeroLengthCapsuleIsSphere) {
  const Capsule cap(Vector3d(1, 1, 1), Vector3d(1, 1, 1), 0.5);
  const Sphere s(Vector3d(1, 1, 4), 0.5);
  check_all_modes(cap, s, {2.0, Vector3d(1, 1, 1.5), Vector3d(1, 1, 3.5), Vector3d::UnitZ()}, kAllModes,
                  "point capsule");
}

TEST(FclAdapter, CapsuleCapsuleClosedForms) {
  // Crossing segments: A on the x axis, B along y at z = 1; gap 1 − 0.1 − 0.2.
  const Capsule a(Vector3d(-1, 0, 0), Vector3d(1, 0, 0), 0.1);
  const Capsule b(Vector3d(0, -1, 1), Vector3d(0, 1, 1), 0.2);
  check_all_modes(a, b, {0.7, Vector3d(0, 0, 0.1), Vector3d(0, 0, 0.8), Vector3d::UnitZ()}, kAllModes, "crossing");
  // End to end along x: A ends at 1, B starts at 3; gap 2 − 0.1 − 0.2.
  const Capsule c(Vector3d(3, 0, 0), Vector3d(5, 0, 0), 0.2);
  check_all_modes(a, c, {1.7, Vector3d(1.1, 0, 0), Vector3d(2.8, 0, 0), Vector3d::UnitX()}, kAllModes, "end to end");
}

TEST(FclAdapter, BoxFullSides) {
  // Half extents (1, 0.5, 0.25): faces at x = 1, y = 0.5, z = 0.25.
  const Eigen::Isometry3d X_WB(Eigen::Translation3d(1, 2, 3));
  const Box box(X_WB, Vector3d(1.0, 0.5, 0.25));
  const Vector3d c(1, 2, 3);
  check_all_modes(box, Sphere(c + Vector3d(3, 0, 0), 0.5),
                  {1.5, c + Vector3d(1, 0, 0), c + Vector3d(2.5, 0, 0), Vector3d::UnitX()}, kAllModes, "box +x");
  check_all_modes(box, Sphere(c + Vector3d(0, 2, 0), 0.5),
                  {1.0, c + Vector3d(0, 0.5, 0), c + Vector3d(0, 1.5, 0), Vector3d::UnitY()}, kAllModes, "box +y");
  check_all_modes(box, Sphere(c - Vector3d(0, 0, 1), 0.5),
                  {0.25, c - Vector3d(0, 0, 0.25), c - Vector3d(0, 0, 0.5), -Vector3d::UnitZ()}, kAllModes, "box -z");
  // Rotated 90° about z: the box's x extent now lies along W's y.
  Eigen::Isometry3d X_WR = X_WB;
  X_WR.linear() = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()).toRotationMatrix();
  const Box rotated(X_WR, Vector3d(1.0, 0.5, 0.25));
  check_all_modes(rotated, Sphere(c + Vector3d(3, 0, 0), 0.5),
                  {2.0, c + Vector3d(0.5, 0, 0), c + Vector3d(2.5, 0, 0), Vector3d::UnitX()}, kAllModes,
                  "rotated box +x");
  // Vertex region: sphere beyond corner (1, 0.5, 0.25) along (1,1,1)/√3.
  const Vector3d corner = c + Vector3d(1, 0.5, 0.25);
  const Vector3d u = Vector3d::Ones().normalized();
  check_all_modes(box, Sphere(corner + 2.0 * u, 0.5), {1.5, corner, corner + 1.5 * u, u}, kAllModes, "box corner");
}

TEST(FclAdapter, DegenerateBoxes) {
  // A point box and a square plate (zero z extent).
  const Box point(Eigen::Isometry3d::Identity(), Vector3d::Zero());
  check_all_modes(point, Sphere(Vector3d(2, 0, 0), 0.5),
                  {1.5, Vector3d::Zero(), Vector3d(1.5, 0, 0), Vector3d::UnitX()}, kUnsignedModes, "point box");
  const Box plate(Eigen::Isometry3d::Identity(), Vector3d(1, 1, 0));
  check_all_modes(plate, Sphere(Vector3d(0.5, 0.5, 2), 0.5),
                  {1.5, Vector3d(0.5, 0.5, 0), Vector3d(0.5, 0.5, 1.5), Vector3d::UnitZ()}, kUnsignedModes, "plate");
}

TEST(FclAdapter, TouchingNormalFallsBackToCentres) {
  // Touching spheres: FCL's unsigned distance calls this a collision (−1,
  // no witnesses), so the normal comes from the centres (A to B).
  const Vector3d u = Vector3d(0, 3, 4) / 5.0;
  FclPair pair(Sphere(Vector3d::Zero(), 1.0), Sphere(2.0 * u, 1.0));
  for (const Mode& m : kUnsignedModes) {
    const SignedDistanceResult r = pair.distance(m.solver, m.signed_distance);
    EXPECT_LE(r.distance, 0.0) << m.name;
    EXPECT_GE(r.distance, -1.0) << m.name;
    EXPECT_TRUE(r.n_AB_W.allFinite()) << m.name;
    EXPECT_NEAR(r.n_AB_W.norm(), 1.0, 1e-12) << m.name;
    EXPECT_GT(r.n_AB_W.dot(u), 1.0 - 1e-9) << m.name;
  }
}

TEST(FclAdapter, PoseMapsCapsuleEndpoints) {
  const Vector3d p(0.5, -1, 2);
  const Vector3d q(-1, 3, 0.25);
  const Capsule cap(p, q, 0.3);
  const Eigen::Isometry3d X = make_pose(cap);
  const double half = 0.5 * (q - p).norm();
  EXPECT_LT((X * Vector3d(0, 0, half) - q).norm(), 1e-12);
  EXPECT_LT((X * Vector3d(0, 0, -half) - p).norm(), 1e-12);
  EXPECT_NEAR(X.linear().determinant(), 1.0, 1e-12);
}

TEST(FclAdapter, HalfspaceCollide) {
  // Floor {z <= 0}.
  const Halfspace floor(Vector3d::UnitZ(), 0.0);
  EXPECT_TRUE(FclPair(floor, Sphere(Vector3d(3, -2, 0.5), 1.0)).collide());
  EXPECT_FALSE(FclPair(floor, Sphere(Vector3d(3, -2, 1.5), 1.0)).collide());
  EXPECT_FALSE(FclPair(Sphere(Vector3d(3, -2, 1.5), 1.0), floor).collide());
  // Raised floor {z <= 1}: a box of half height 0.5 reaches down to z − 0.5.
  const Halfspace raised(Vector3d::UnitZ(), 1.0);
  EXPECT_TRUE(
      FclPair(raised, Box(Eigen::Isometry3d(Eigen::Translation3d(0, 0, 1.4)), Vector3d::Constant(0.5))).collide());
  EXPECT_FALSE(
      FclPair(raised, Box(Eigen::Isometry3d(Eigen::Translation3d(0, 0, 1.6)), Vector3d::Constant(0.5))).collide());
  // Tilted plane through the origin, n = (1,1,0)/√2: the sphere centre at
  // (1,1,0) is √2 from the plane.
  const Halfspace tilted(Vector3d(1, 1, 0), 0.0);
  EXPECT_FALSE(FclPair(tilted, Sphere(Vector3d(1, 1, 0), 1.3)).collide());
  EXPECT_TRUE(FclPair(tilted, Sphere(Vector3d(1, 1, 0), 1.5)).collide());
  // Capsule lying 0.2 above the floor, radius 0.3 dips in; radius 0.1 does not.
  EXPECT_TRUE(FclPair(floor, Capsule(Vector3d(0, 0, 0.2), Vector3d(1, 1, 0.2), 0.3)).collide());
  EXPECT_FALSE(FclPair(floor, Capsule(Vector3d(0, 0, 0.2), Vector3d(1, 1, 0.2), 0.1)).collide());
}

TEST(FclAdapter, OverlapCollide) {
  EXPECT_TRUE(FclPair(Sphere(Vector3d::Zero(), 1.0), Sphere(Vector3d(1.5, 0, 0), 1.0)).collide());
  EXPECT_TRUE(FclPair(Box(Eigen::Isometry3d::Identity(), Vector3d::Ones()),
                      Capsule(Vector3d(1.2, 0, 0), Vector3d(3, 0, 0), 0.3))
                  .collide());
}

TEST(FclAdapter, UnsupportedDistanceThrows) {
  const Halfspace floor;
  const Sphere s(Vector3d(0, 0, 2), 1.0);
  EXPECT_FALSE(is_distance_supported(floor, s, Solver::kLibccd, false));
  EXPECT_FALSE(is_distance_supported(s, s, Solver::kIndep, true));
  EXPECT_TRUE(is_distance_supported(s, s, Solver::kIndep, false));
  EXPECT_TRUE(is_distance_supported(s, s, Solver::kLibccd, true));
  FclPair half(floor, s);
  EXPECT_THROW(half.distance(Solver::kLibccd, false), std::invalid_argument);
  EXPECT_THROW(half.distance(Solver::kIndep, false), std::invalid_argument);
  FclPair spheres(s, Sphere(Vector3d(0, 0, 5), 1.0));
  EXPECT_THROW(spheres.distance(Solver::kIndep, true), std::invalid_argument);
}

TEST(FclAdapter, InvalidShapeThrows) {
  Sphere bad;
  bad.radius = -1.0;
  EXPECT_THROW(FclPair(bad, Sphere()), std::invalid_argument);
  EXPECT_THROW(make_geometry(bad), std::invalid_argument);
}

}  // namespace
}  // namespace clearance::fcl_adapter
