#pragma once
// The four primitive shapes of clearance. All are small value types in the
// world frame W, lengths in metres. Each constructor validates its arguments
// and throws std::invalid_argument naming the offending field; `validate()`
// re-checks a shape whose public members were changed after construction.

#include <Eigen/Geometry>
#include <variant>

namespace clearance {

/// Ball of radius `radius` (m, >= 0) centred at p_WC (m, world frame).
/// A zero radius is a point.
struct Sphere {
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();
  double radius = 0.0;

  Sphere() = default;
  /// @throws std::invalid_argument if a coordinate or the radius is not finite
  ///         or the radius is negative.
  Sphere(const Eigen::Vector3d& centre, double radius);
};

/// Set of points within `radius` (m, >= 0) of the segment p_WP–p_WQ (m, world
/// frame). A zero-length segment makes the capsule a sphere.
struct Capsule {
  Eigen::Vector3d p_WP = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_WQ = Eigen::Vector3d::Zero();
  double radius = 0.0;

  Capsule() = default;
  /// @throws std::invalid_argument if an endpoint coordinate or the radius is
  ///         not finite, or the radius is negative.
  Capsule(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double radius);
};

/// Oriented box: frame B at pose X_WB (any proper rotation; translation in m)
/// holds the box {x_B : |x_B[i]| <= half_extents[i]}. Zero half extents give a
/// rectangle, a segment or a point.
struct Box {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();

  Box() = default;
  /// @throws std::invalid_argument if the pose is not finite or its rotation
  ///         is not orthonormal with determinant +1 (to 1e-9), or a half
  ///         extent is not finite or negative.
  Box(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half_extents);
};

/// Solid half-space {p_W : n_W · p_W <= offset}: n_W is its unit outward
/// normal (world frame), `offset` the signed distance (m) of its boundary
/// plane from the world origin along n_W. A floor at z = 0 is n_W = +z,
/// offset = 0.
struct Halfspace {
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();
  double offset = 0.0;

  Halfspace() = default;
  /// `normal` need not be unit: it is normalised, and `offset` is kept as a
  /// distance in metres along the unit normal.
  /// @throws std::invalid_argument if the normal is zero or not finite, or the
  ///         offset is not finite.
  Halfspace(const Eigen::Vector3d& normal, double offset);
};

/// Any of the four shapes, for code that dispatches at run time.
using Shape = std::variant<Sphere, Capsule, Box, Halfspace>;

/// Re-check a shape's invariants (the same checks as its constructor).
/// @throws std::invalid_argument naming the shape and field.
void validate(const Sphere& sphere);
void validate(const Capsule& capsule);
void validate(const Box& box);
void validate(const Halfspace& halfspace);
void validate(const Shape& shape);

/// Short lower-case name: "sphere", "capsule", "box", "halfspace".
const char* shape_name(const Shape& shape) noexcept;

/// shape_B, given in frame B, expressed in frame A: X_AB applied to every
/// point (the result's "W" reads as A). For the real-time path: no
/// validation, no allocation; X_AB must be a rigid motion.
Shape transformed(const Eigen::Isometry3d& X_AB, const Shape& shape_B) noexcept;

}  // namespace clearance
