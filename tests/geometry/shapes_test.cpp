#include "clearance/geometry/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "clearance/kernels/signed_distance.h"
#include "clearance/kernels/sphere_halfspace.h"

namespace clearance {
namespace {

using Eigen::Vector3d;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The message must name the shape and the field.
template <typename F>
void expect_error_naming(F&& make, const std::string& field) {
  try {
    make();
    FAIL() << "expected std::invalid_argument naming " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(Shapes, SphereRejectsBadRadiusAndCentre) {
  expect_error_naming([] { Sphere({0, 0, 0}, -1.0); }, "Sphere.radius");
  expect_error_naming([] { Sphere({0, 0, 0}, kNaN); }, "Sphere.radius");
  expect_error_naming([] { Sphere({0, kInf, 0}, 1.0); }, "Sphere.centre");
  EXPECT_NO_THROW(Sphere({0, 0, 0}, 0.0));
}

TEST(Shapes, CapsuleRejectsBadInput) {
  expect_error_naming([] { Capsule({0, 0, 0}, {1, 0, 0}, -0.1); }, "Capsule.radius");
  expect_error_naming([] { Capsule({kNaN, 0, 0}, {1, 0, 0}, 0.1); }, "Capsule.p");
  expect_error_naming([] { Capsule({0, 0, 0}, {1, kNaN, 0}, 0.1); }, "Capsule.q");
  EXPECT_NO_THROW(Capsule({1, 1, 1}, {1, 1, 1}, 0.1));  // zero length: a sphere
}

TEST(Shapes, BoxRejectsBadExtentsAndPoses) {
  expect_error_naming([] { Box(Eigen::Isometry3d::Identity(), {1, -1, 1}); }, "Box.half_extents.y");
  expect_error_naming([] { Box(Eigen::Isometry3d::Identity(), {1, 1, kInf}); }, "Box.half_extents.z");
  Eigen::Isometry3d scaled = Eigen::Isometry3d::Identity();
  scaled.linear() *= 2.0;
  expect_error_naming([&] { Box(scaled, {1, 1, 1}); }, "Box.pose");
  Eigen::Isometry3d mirrored = Eigen::Isometry3d::Identity();
  mirrored.linear()(0, 0) = -1.0;
  expect_error_naming([&] { Box(mirrored, {1, 1, 1}); }, "Box.pose");
  Eigen::Isometry3d nan_pose = Eigen::Isometry3d::Identity();
  nan_pose.translation().x() = kNaN;
  expect_error_naming([&] { Box(nan_pose, {1, 1, 1}); }, "Box.pose");
  EXPECT_NO_THROW(Box(Eigen::Isometry3d::Identity(), {1, 0, 0}));  // zero extents allowed
}

TEST(Shapes, HalfspaceNormalises) {
  const Halfspace h({0, 0, 2}, 1.5);
  EXPECT_DOUBLE_EQ(h.n_W.z(), 1.0);
  EXPECT_DOUBLE_EQ(h.offset, 1.5);
  expect_error_naming([] { Halfspace({0, 0, 0}, 0.0); }, "Halfspace.normal");
  expect_error_naming([] { Halfspace({0, 0, 1}, kNaN); }, "Halfspace.offset");
}

TEST(Shapes, ValidateCatchesMembersChangedAfterConstruction) {
  Sphere s({0, 0, 0}, 1.0);
  s.radius = -2.0;
  expect_error_naming([&] { validate(Shape(s)); }, "Sphere.radius");
  Halfspace h({0, 0, 1}, 0.0);
  h.n_W = Vector3d(0, 0, 3);
  expect_error_naming([&] { validate(h); }, "Halfspace.normal");
}

// Normals of any finite non-zero size normalise, and the result passes
// validate() (one rule). Fuzz finding: components ~1e154 gave n_W = 0 (the
// squared norm overflowed) and a sphere at (5, 5, 0) of radius 1 answered −2
// instead of 10 / √2 − 1 − 1 = 5.0711 (hand algebra); ~1e-160 gave |n| − 1 =
// 5.6e-6.
TEST(Shapes, HalfspaceNormalisesHugeAndTinyNormals) {
  for (double magnitude : {1e-320, 1e-160, 1e-10, 1.0, 1e10, 1e154, 1e300, 1.7e308}) {
    SCOPED_TRACE("magnitude " + std::to_string(magnitude));
    const Halfspace h(Vector3d(magnitude, magnitude, 0.0), 1.0);
    EXPECT_NEAR(h.n_W.x(), std::sqrt(0.5), 1e-15);  // a few ulps of the division
    EXPECT_NEAR(h.n_W.y(), std::sqrt(0.5), 1e-15);
    EXPECT_EQ(h.n_W.z(), 0.0);
    EXPECT_NO_THROW(validate(h));
    const SignedDistanceResult r = signed_distance(Sphere({5, 5, 0}, 1.0), h);
    EXPECT_NEAR(r.distance, 10.0 / std::sqrt(2.0) - 1.0 - 1.0, 1e-14);
  }
}

TEST(Shapes, SizesAndCoordinatesHaveADocumentedRange) {
  EXPECT_NO_THROW(Sphere(Vector3d::Constant(kMaxCoordinate), kMaxShapeSize));
  EXPECT_NO_THROW(Sphere(Vector3d::Constant(-kMaxCoordinate), 0.0));
  expect_error_naming([] { Sphere({0, 0, 0}, kMaxShapeSize * (1 + 1e-15)); }, "Sphere.radius");
  expect_error_naming([] { Sphere({0, 0, 1.000001 * kMaxCoordinate}, 1.0); }, "Sphere.centre");
  // The cylinder of length 1e308 that the monitor then missed: its capsule
  // endpoints are out of range.
  expect_error_naming([] { Capsule({0, 0, -0.5e308}, {0, 0, 0.5e308}, 0.05); }, "Capsule.p");
  expect_error_naming([] { Capsule({0, 0, 0}, {0, 0, 2e5}, 0.05); }, "Capsule.q");
  expect_error_naming([] { Capsule({0, 0, 0}, {0, 0, 1}, 2e4); }, "Capsule.radius");
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation().y() = -2e5;
  expect_error_naming([&] { Box(far, {1, 1, 1}); }, "Box.pose.translation");
  expect_error_naming([] { Box(Eigen::Isometry3d::Identity(), {1, 1e5, 1}); }, "Box.half_extents.y");
  expect_error_naming([] { Halfspace({0, 0, 1}, 1e6); }, "Halfspace.offset");
  EXPECT_NO_THROW(Halfspace({0, 0, 1}, -kMaxCoordinate));
  // validate() applies the same range to members changed later.
  Capsule c({0, 0, 0}, {0, 0, 1}, 0.1);
  c.p_WQ.z() = 1e308;
  expect_error_naming([&] { validate(c); }, "Capsule.q");
}

// Non-zero magnitudes below kMinMagnitude: the constructors and
// `transformed` store zero, validate() refuses them naming the field.
TEST(Shapes, TinyValuesRoundToZero) {
  const Sphere s({1e-31, -1e-200, 0.5}, 1e-35);
  EXPECT_EQ(s.p_WC, Vector3d(0, 0, 0.5));
  EXPECT_EQ(s.radius, 0.0);
  EXPECT_EQ(Sphere({kMinMagnitude, 0, 0}, kMinMagnitude).radius, kMinMagnitude);  // the floor itself stays
  // A core 1e-161 m long (a witness of such a capsule was 0.18 m off it when
  // such values were kept) is a point: by hand, a capsule of radius 34 at
  // the origin and a unit sphere at x = 40 are 5 m apart along +x.
  const Capsule c({0, 0, -5e-162}, {0, 0, 5e-162}, 34.0);
  EXPECT_EQ(c.p_WP, Vector3d::Zero());
  EXPECT_EQ(c.p_WQ, Vector3d::Zero());
  const SignedDistanceResult r = signed_distance(Sphere({40, 0, 0}, 1.0), c);
  EXPECT_DOUBLE_EQ(r.distance, 5.0);
  EXPECT_EQ(r.n_AB_W, Vector3d(-1, 0, 0));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear()(0, 1) = 3.7e-33;  // a product of two rounding residues of cos(pi/2)
  X.translation() = Vector3d(1.0, -2e-40, 0.0);
  const Box b(X, {1, 1e-45, 1});
  EXPECT_EQ(b.X_WB.linear(), Eigen::Matrix3d::Identity());
  EXPECT_EQ(b.X_WB.translation(), Vector3d(1, 0, 0));
  EXPECT_EQ(b.half_extents, Vector3d(1, 0, 1));
  const Halfspace h({1e-40, 0, 1}, 1e-33);
  EXPECT_EQ(h.n_W, Vector3d(0, 0, 1));
  EXPECT_EQ(h.offset, 0.0);

  Eigen::Isometry3d nudge = Eigen::Isometry3d::Identity();
  nudge.translation() = Vector3d(1e-31, 2.0, 0.0);
  const Shape moved = transformed(nudge, Sphere({0, 0, 0}, 1.0));
  EXPECT_EQ(std::get<Sphere>(moved).p_WC, Vector3d(0, 2, 0));

  Sphere tiny_radius = s;
  tiny_radius.radius = 1e-40;
  expect_error_naming([&] { validate(tiny_radius); }, "Sphere.radius");
  Capsule tiny_end = c;
  tiny_end.p_WP.x() = -1e-35;
  expect_error_naming([&] { validate(tiny_end); }, "Capsule.p");
  Box tiny_extent = b;
  tiny_extent.half_extents.y() = 1e-31;
  expect_error_naming([&] { validate(tiny_extent); }, "Box.half_extents");
  Box tiny_entry = b;
  tiny_entry.X_WB.linear()(2, 0) = 1e-34;
  expect_error_naming([&] { validate(tiny_entry); }, "Box.pose.rotation");
  Halfspace tiny_offset = h;
  tiny_offset.offset = -1e-33;
  expect_error_naming([&] { validate(tiny_offset); }, "Halfspace.offset");
}

Eigen::Matrix3d skew(const Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return S;
}

// A skew error R(I + d[w]x) has orthonormality error d² (it is a rotation to
// that order), so the check bounds what the kernels' use of Rᵀ as inverse can
// cost: accepted at d = 1e-7 (1e-14), rejected at d = 1e-5 (1e-10). A scale
// error of 1e-11 is first order and rejected.
TEST(Shapes, RigidityToleranceBoundsTheKernelsError) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Vector3d w = Vector3d(0.3, -0.5, 0.8).normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R * (Eigen::Matrix3d::Identity() + 1e-7 * skew(w));
  EXPECT_NO_THROW(Box(X, {1, 1, 1}));
  X.linear() = R * (Eigen::Matrix3d::Identity() + 1e-5 * skew(w));
  expect_error_naming([&] { Box(X, {1, 1, 1}); }, "Box.pose");
  X.linear() = R * (1.0 + 1e-11);
  expect_error_naming([&] { Box(X, {1, 1, 1}); }, "Box.pose");
}

// What forward kinematics produce: products of many rotations in double
// (here 1000, far more than a 14-joint chain) drift at rounding level and
// must pass.
TEST(Shapes, ComposedRotationsPass) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int k = 0; k < 1000; ++k) {
    X = X * Eigen::Translation3d(0.001, 0.0, 0.0) *
        Eigen::AngleAxisd(0.1 + 0.37 * k, Vector3d(std::sin(k), std::cos(k), 0.5).normalized());
    ASSERT_NO_THROW(Box(X, {0.1, 0.2, 0.3})) << "after " << k + 1 << " rotations";
  }
}

}  // namespace
}  // namespace clearance
