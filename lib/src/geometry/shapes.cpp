#include "clearance/geometry/shapes.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace clearance {
namespace {

[[noreturn]] void fail(const char* shape, const char* field, const std::string& why) {
  std::ostringstream message;
  message << shape << "." << field << ": " << why;
  throw std::invalid_argument(message.str());
}

// The checks below run for every obstacle added or moved: each is inlined,
// and only a failure (cold, out of line) formats its message.
[[noreturn]] __attribute__((noinline, cold)) void fail_finite(const char* shape, const char* field,
                                                              const Eigen::Vector3d& v) {
  std::ostringstream why;
  why << "must be finite (got " << v.transpose() << ")";
  fail(shape, field, why.str());
}

[[noreturn]] __attribute__((noinline, cold)) void fail_coordinates(const char* shape, const char* field,
                                                                   const Eigen::Vector3d& v) {
  std::ostringstream why;
  why << "coordinates must be within +-" << kMaxCoordinate << " m (got " << v.transpose() << ")";
  fail(shape, field, why.str());
}

[[noreturn]] __attribute__((noinline, cold)) void fail_offset(const char* shape, const char* field, double value) {
  std::ostringstream why;
  why << "must be finite and within +-" << kMaxCoordinate << " m (got " << value << ")";
  fail(shape, field, why.str());
}

[[noreturn]] __attribute__((noinline, cold)) void fail_size(const char* shape, const char* field, double value) {
  std::ostringstream why;
  why << "must be finite and in [0, " << kMaxShapeSize << "] m (got " << value << ")";
  fail(shape, field, why.str());
}

[[noreturn]] __attribute__((noinline, cold)) void fail_tiny(const char* shape, const char* field, double value) {
  std::ostringstream why;
  why << "non-zero values must be at least " << kMinMagnitude << " in magnitude (got " << value
      << "; the constructors round such values to zero)";
  fail(shape, field, why.str());
}

inline void require_finite(const char* shape, const char* field, const Eigen::Vector3d& v) {
  if (!v.allFinite()) fail_finite(shape, field, v);
}

// Finite and within ±kMaxCoordinate (the valid range, shapes.h).
inline void require_coordinates(const char* shape, const char* field, const Eigen::Vector3d& v) {
  require_finite(shape, field, v);
  if (!(v.cwiseAbs().maxCoeff() <= kMaxCoordinate)) fail_coordinates(shape, field, v);
}

inline void require_offset(const char* shape, const char* field, double value) {
  if (!(std::abs(value) <= kMaxCoordinate)) fail_offset(shape, field, value);
}

// In [0, kMaxShapeSize]; NaN fails every comparison.
inline void require_size(const char* shape, const char* field, double value) {
  if (!(value >= 0.0 && value <= kMaxShapeSize)) fail_size(shape, field, value);
}

// Zero or at least kMinMagnitude (the constructors round smaller values).
inline void require_not_tiny(const char* shape, const char* field, double value) {
  if (value != 0.0 && std::abs(value) < kMinMagnitude) fail_tiny(shape, field, value);
}
template <typename Values>
void require_not_tiny(const char* shape, const char* field, const Values& values) {
  for (Eigen::Index i = 0; i < values.size(); ++i) require_not_tiny(shape, field, values(i));
}

// All 16 entries at once (the last row, 0 0 0 1, is unchanged): one vector
// compare and select, cheap enough for every element of every update.
void round_pose_tiny_to_zero(Eigen::Isometry3d* X) noexcept {
  auto m = X->matrix().array();
  m = (m.abs() < kMinMagnitude).select(0.0, m);
}

}  // namespace

Sphere::Sphere(const Eigen::Vector3d& centre, double radius_in)
    : p_WC(round_tiny_to_zero(centre)), radius(round_tiny_to_zero(radius_in)) {
  validate(*this);
}

Capsule::Capsule(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double radius_in)
    : p_WP(round_tiny_to_zero(p)), p_WQ(round_tiny_to_zero(q)), radius(round_tiny_to_zero(radius_in)) {
  validate(*this);
}

Box::Box(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half_extents_in)
    : X_WB(pose), half_extents(round_tiny_to_zero(half_extents_in)) {
  round_pose_tiny_to_zero(&X_WB);
  validate(*this);
}

Halfspace::Halfspace(const Eigen::Vector3d& normal, double offset_in) : n_W(normal), offset(offset_in) {
  require_finite("Halfspace", "normal", normal);
  // Divide by the largest |component| first: the squared norm of the result
  // is in [1, 3], so neither ~1e154 nor ~1e-160 components over- or
  // underflow (n / |n| directly would give 0 or a norm off by 5.6e-6).
  const double largest = normal.cwiseAbs().maxCoeff();
  if (!(largest > 0.0)) fail("Halfspace", "normal", "must be non-zero");
  const Eigen::Vector3d scaled = normal / largest;
  n_W = round_tiny_to_zero(Eigen::Vector3d(scaled / scaled.norm()));
  offset = round_tiny_to_zero(offset_in);
  validate(*this);
}

void validate(const Sphere& sphere) {
  require_coordinates("Sphere", "centre", sphere.p_WC);
  require_not_tiny("Sphere", "centre", sphere.p_WC.array());
  require_size("Sphere", "radius", sphere.radius);
  require_not_tiny("Sphere", "radius", sphere.radius);
}

void validate(const Capsule& capsule) {
  require_coordinates("Capsule", "p", capsule.p_WP);
  require_not_tiny("Capsule", "p", capsule.p_WP.array());
  require_coordinates("Capsule", "q", capsule.p_WQ);
  require_not_tiny("Capsule", "q", capsule.p_WQ.array());
  require_size("Capsule", "radius", capsule.radius);
  require_not_tiny("Capsule", "radius", capsule.radius);
}

void validate(const Box& box) {
  if (!box.X_WB.matrix().allFinite()) fail("Box", "pose", "must be finite");
  if (box.X_WB.matrix().row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    fail("Box", "pose", "last row must be (0, 0, 0, 1)");
  }
  const Eigen::Matrix3d R = box.X_WB.linear();
  // max |(RᵀR − I)_ij| and |det R − 1| bound the error of using Rᵀ as the
  // inverse (see kRigidityTolerance), first order in a scale or shear error.
  const double orthogonality_error = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double determinant_error = std::abs(R.determinant() - 1.0);
  if (!(orthogonality_error <= kRigidityTolerance && determinant_error <= kRigidityTolerance)) {
    std::ostringstream why;
    why << "rotation must be orthonormal with determinant +1 to " << kRigidityTolerance << " (max |R^T R - I| "
        << orthogonality_error << ", |det R - 1| " << determinant_error << ")";
    fail("Box", "pose", why.str());
  }
  require_not_tiny("Box", "pose.rotation", R.reshaped());
  require_coordinates("Box", "pose.translation", box.X_WB.translation());
  require_not_tiny("Box", "pose.translation", box.X_WB.translation().array());
  const char* fields[3] = {"half_extents.x", "half_extents.y", "half_extents.z"};
  for (int i = 0; i < 3; ++i) require_size("Box", fields[i], box.half_extents[i]);
  require_not_tiny("Box", "half_extents", box.half_extents.array());
}

void validate(const Halfspace& halfspace) {
  require_finite("Halfspace", "normal", halfspace.n_W);
  const double length_error = std::abs(halfspace.n_W.norm() - 1.0);
  if (!(length_error <= kUnitNormalTolerance)) {
    std::ostringstream why;
    why << "must be unit length to " << kUnitNormalTolerance << " (| |n| - 1 | = " << length_error << ")";
    fail("Halfspace", "normal", why.str());
  }
  require_not_tiny("Halfspace", "normal", halfspace.n_W.array());
  require_offset("Halfspace", "offset", halfspace.offset);
  require_not_tiny("Halfspace", "offset", halfspace.offset);
}

void validate(const Shape& shape) {
  std::visit([](const auto& s) { validate(s); }, shape);
}

const char* shape_name(const Shape& shape) noexcept {
  constexpr const char* names[] = {"sphere", "capsule", "box", "halfspace"};
  return names[shape.index()];
}

Sphere transformed(const Eigen::Isometry3d& X_AB, const Sphere& sphere_B) noexcept {
  Sphere moved = sphere_B;
  moved.p_WC = round_tiny_to_zero(Eigen::Vector3d(X_AB * sphere_B.p_WC));
  return moved;
}

Capsule transformed(const Eigen::Isometry3d& X_AB, const Capsule& capsule_B) noexcept {
  Capsule moved = capsule_B;
  moved.p_WP = round_tiny_to_zero(Eigen::Vector3d(X_AB * capsule_B.p_WP));
  moved.p_WQ = round_tiny_to_zero(Eigen::Vector3d(X_AB * capsule_B.p_WQ));
  return moved;
}

Box transformed(const Eigen::Isometry3d& X_AB, const Box& box_B) noexcept {
  Box moved = box_B;
  moved.X_WB = X_AB * box_B.X_WB;
  round_pose_tiny_to_zero(&moved.X_WB);
  return moved;
}

Halfspace transformed(const Eigen::Isometry3d& X_AB, const Halfspace& halfspace_B) noexcept {
  // {x_B : n_B . x_B <= c} maps to {x_A : (R n_B) . x_A <= c + (R n_B) . t}.
  Halfspace moved = halfspace_B;
  moved.n_W = round_tiny_to_zero(Eigen::Vector3d(X_AB.linear() * halfspace_B.n_W));
  moved.offset = round_tiny_to_zero(halfspace_B.offset + moved.n_W.dot(X_AB.translation()));
  return moved;
}

Shape transformed(const Eigen::Isometry3d& X_AB, const Shape& shape_B) noexcept {
  return std::visit([&X_AB](const auto& s) -> Shape { return transformed(X_AB, s); }, shape_B);
}

}  // namespace clearance
