#pragma once
// Bounding spheres, the second cheap lower bound of the monitor's broad
// phase: for elongated shapes lying diagonally their boxes are loose, their
// spheres less so, and the better of the two bounds prunes more kernels.

#include <Eigen/Core>
#include <algorithm>
#include <limits>

#include "clearance/geometry/aabb.h"
#include "clearance/geometry/shapes.h"

namespace clearance {

/// Ball holding a shape: centre (m, world frame) and radius (m); a
/// half-space's radius is +inf.
struct BoundingSphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// The centre of bounding_sphere_of(s) (m, world frame). A rigid motion
/// moves it with the shape and leaves the radius as it was, so a moving
/// shape's radius can be computed once.
inline Eigen::Vector3d bounding_sphere_centre(const Sphere& s) noexcept { return s.p_WC; }
inline Eigen::Vector3d bounding_sphere_centre(const Capsule& s) noexcept { return 0.5 * (s.p_WP + s.p_WQ); }
inline Eigen::Vector3d bounding_sphere_centre(const Box& s) noexcept { return s.X_WB.translation(); }
inline Eigen::Vector3d bounding_sphere_centre(const Halfspace&) noexcept { return Eigen::Vector3d::Zero(); }

/// A ball holding `shape` (not the least one for boxes: centre and half
/// diagonal).
BoundingSphere bounding_sphere_of(const Shape& shape) noexcept;
inline BoundingSphere bounding_sphere_of(const Sphere& s) noexcept { return {bounding_sphere_centre(s), s.radius}; }
inline BoundingSphere bounding_sphere_of(const Capsule& s) noexcept {
  return {bounding_sphere_centre(s), 0.5 * (s.p_WQ - s.p_WP).norm() + s.radius};
}
inline BoundingSphere bounding_sphere_of(const Box& s) noexcept {
  return {bounding_sphere_centre(s), s.half_extents.norm()};
}
inline BoundingSphere bounding_sphere_of(const Halfspace& s) noexcept {
  return {bounding_sphere_centre(s), std::numeric_limits<double>::infinity()};
}

/// True when two shapes inside the balls may be at a signed distance
/// strictly below `bound` (m): |c_a - c_b| - r_a - r_b < bound, in squares.
inline bool may_be_closer_than(const BoundingSphere& a, const BoundingSphere& b, double bound) noexcept {
  const double reach = bound + a.radius + b.radius;
  return reach > 0.0 && root_below((a.centre - b.centre).squaredNorm(), reach);
}

/// The same for a capsule and a ball, from the distance between the ball's
/// centre and the capsule's core segment: tighter than the capsule's own
/// ball for long capsules.
inline bool may_be_closer_than(const Capsule& a, const BoundingSphere& b, double bound) noexcept {
  const double reach = bound + a.radius + b.radius;
  if (!(reach > 0.0)) return false;
  const Eigen::Vector3d d = a.p_WQ - a.p_WP;
  const Eigen::Vector3d w = b.centre - a.p_WP;
  const double dd = d.squaredNorm();
  // Closest point of the core to the centre at P + t d, t clamped to [0, 1].
  const double t = dd > 0.0 ? std::clamp(w.dot(d) / dd, 0.0, 1.0) : 0.0;
  return root_below((w - t * d).squaredNorm(), reach);
}

}  // namespace clearance
