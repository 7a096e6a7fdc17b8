#include "clearance/geometry/shapes.h"

#include <gtest/gtest.h>

#include <limits>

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

}  // namespace
}  // namespace clearance
