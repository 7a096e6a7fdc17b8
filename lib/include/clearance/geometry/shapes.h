#pragma once
// The four primitive shapes of clearance. All are small value types in the
// world frame W, lengths in metres. Each constructor validates its arguments
// and throws std::invalid_argument naming the offending field; `validate()`
// re-checks a shape whose public members were changed after construction.
// Constructor and validate() apply one rule (the constructor builds the
// members, rounding values below kMinMagnitude to zero, then calls
// validate()).
//
// Valid range (what the kernels' error bounds are stated for):
// - every size (radius, half extent) in [0, kMaxShapeSize] = [0, 1e4] m;
// - every coordinate (centre, endpoint, box translation) and a half-space's
//   offset within ±kMaxCoordinate = ±1e5 m;
// - a box rotation orthonormal with determinant +1 to kRigidityTolerance;
// - a half-space normal of unit length to kUnitNormalTolerance;
// - no non-zero magnitude below kMinMagnitude = 1e-30 (coordinates, sizes,
//   rotation entries, normal components): the constructors and
//   `transformed` round such values to zero (a change below 1e-30 m, far
//   inside every error bound) and validate() refuses them.
// Why these bounds: the kernels' rounding is a few ε (2.2e-16) times the
// query's scale (sizes plus coordinates, <= ~4e5 m here), so distances are
// good to ~1e-10 m across the range, inside the validation's 1e-9 m; the
// largest intermediate the kernels form (box–box compares squared
// products, ~scale^4 ~ 3e22) is far from overflow. With the floor every
// value is 0 or at least 2^-100 in magnitude, hence a multiple of 2^-152, so
// a non-zero difference of two coordinates is at least 1.7e-46 m, its
// square 3e-92, and the products the kernels form stay normal numbers far
// above their zero thresholds (1e-200): no normalisation sees a subnormal
// length. (Lengths of 1e-125 to 1e-161 m, accepted before the floor, gave
// normals of length 1.0008 to 1.039 and witnesses 0.18 m off a capsule.)
// Forward kinematics forms such values only as products of rounding
// residues (6e-17 squared), where zero is as right.

#include <Eigen/Geometry>
#include <cmath>
#include <variant>

namespace clearance {

/// Smallest non-zero magnitude a shape holds (see the valid range above).
inline constexpr double kMinMagnitude = 1e-30;
/// `x`, or 0 when |x| < kMinMagnitude (what the constructors store).
inline double round_tiny_to_zero(double x) noexcept { return std::abs(x) < kMinMagnitude ? 0.0 : x; }
inline Eigen::Vector3d round_tiny_to_zero(const Eigen::Vector3d& v) noexcept {
  return (v.array().abs() < kMinMagnitude).select(Eigen::Array3d::Zero(), v.array()).matrix();
}

/// Largest accepted size (radius, half extent), m.
inline constexpr double kMaxShapeSize = 1e4;
/// Largest accepted |coordinate| (centres, endpoints, box translations,
/// half-space offsets), m.
inline constexpr double kMaxCoordinate = 1e5;
/// A box rotation R is accepted when max |(RᵀR − I)_ij| and |det R − 1| are
/// at most this. The kernels use Rᵀ as R's inverse and R's columns as the
/// box's axes, so a rotation off by δ here moves their answer by at most
/// ~2δ · scale (the query's sizes plus coordinates): <= 2e-12 · scale.
/// Rotations composed in double (forward kinematics, products of hundreds of
/// rotations) are orthonormal to ~1e-15 and pass with a margin of 1000.
inline constexpr double kRigidityTolerance = 1e-12;
/// A half-space normal n_W is accepted when | |n_W| − 1 | is at most this:
/// heights n_W · p − offset are then off by at most this times |p| + |offset|.
inline constexpr double kUnitNormalTolerance = 1e-12;

/// Ball of radius `radius` (m, >= 0) centred at p_WC (m, world frame).
/// A zero radius is a point.
struct Sphere {
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();
  double radius = 0.0;

  Sphere() = default;
  /// @throws std::invalid_argument (naming the field) if a centre coordinate
  ///         is outside ±kMaxCoordinate or the radius outside [0, kMaxShapeSize]
  ///         (NaN and infinities included).
  Sphere(const Eigen::Vector3d& centre, double radius);
};

/// Set of points within `radius` (m, >= 0) of the segment p_WP–p_WQ (m, world
/// frame). A zero-length segment makes the capsule a sphere.
struct Capsule {
  Eigen::Vector3d p_WP = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_WQ = Eigen::Vector3d::Zero();
  double radius = 0.0;

  Capsule() = default;
  /// @throws std::invalid_argument (naming the field) if an endpoint
  ///         coordinate is outside ±kMaxCoordinate or the radius outside
  ///         [0, kMaxShapeSize] (NaN and infinities included).
  Capsule(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double radius);
};

/// Oriented box: frame B at pose X_WB (any proper rotation; translation in m)
/// holds the box {x_B : |x_B[i]| <= half_extents[i]}. Zero half extents give a
/// rectangle, a segment or a point.
struct Box {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();

  Box() = default;
  /// @throws std::invalid_argument (naming the field) if the pose is not
  ///         finite, its translation is outside ±kMaxCoordinate, its last row
  ///         is not (0, 0, 0, 1), its rotation is not orthonormal with
  ///         determinant +1 to kRigidityTolerance, or a half extent is
  ///         outside [0, kMaxShapeSize].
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
  /// `normal` need not be unit: it is normalised (divided by its largest
  /// |component| first, so no square overflows or underflows: any finite
  /// non-zero vector works), and `offset` is kept as a distance in metres
  /// along the unit normal.
  /// @throws std::invalid_argument (naming the field) if the normal is zero
  ///         or not finite, or the offset is outside ±kMaxCoordinate.
  Halfspace(const Eigen::Vector3d& normal, double offset);
};

/// Any of the four shapes, for code that dispatches at run time.
using Shape = std::variant<Sphere, Capsule, Box, Halfspace>;

/// Re-check a shape's invariants (the rule its constructor applies; for a
/// half-space, to the stored unit normal: |n_W| = 1 to kUnitNormalTolerance;
/// a non-zero value below kMinMagnitude, which a constructor would have
/// rounded to zero, is refused).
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
/// validation, no allocation; X_AB must be a rigid motion. Values below
/// kMinMagnitude in the result are rounded to zero, as the constructors do.
Shape transformed(const Eigen::Isometry3d& X_AB, const Shape& shape_B) noexcept;
/// The same for one type, without the variant.
Sphere transformed(const Eigen::Isometry3d& X_AB, const Sphere& sphere_B) noexcept;
Capsule transformed(const Eigen::Isometry3d& X_AB, const Capsule& capsule_B) noexcept;
Box transformed(const Eigen::Isometry3d& X_AB, const Box& box_B) noexcept;
Halfspace transformed(const Eigen::Isometry3d& X_AB, const Halfspace& halfspace_B) noexcept;

}  // namespace clearance
